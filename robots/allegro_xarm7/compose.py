"""Compose the Allegro right hand on a UFactory xArm7 from example-robot-data's URDFs.

The meshes stay where ``example-robot-data-loaders`` installed them; the composed URDF
(written to the user cache, ``$XDG_CACHE_HOME/fingerflow``) refers to them by absolute path,
so Pinocchio, MuJoCo and yourdfpy read the same file. Added links: ``camera`` (a fixed
camera on a mast, frame ``{C}``), ``hand`` (frame ``{H}``: x1 toward the middle fingertip,
x3 out of the palm, origin on the hull's axis 5 mm above the palm) and the mount of the
hand on the arm's flange.
"""

from __future__ import annotations

import math
import os
import xml.etree.ElementTree as ET
from pathlib import Path

import example_robot_data
import numpy as np
from fingerflow.robots.urdf import rpy_of

BASE_HEIGHT = 0.80  # the arm stands on a 0.8 m pedestal [m]
CAMERA = (0.0, 0.35, 1.60)  # camera on a mast, left of the arm [m]
CAMERA_PITCH_DEG = 40.0
# {H} in Allegro's palm_link (fingers along +z, palm normal +x): x1 = +z, x3 = +x.
HAND_ORIGIN = (0.0161, 0.0, -0.040)


def _data_dir() -> Path:
    return Path(example_robot_data.getModelPath("allegro_hand_description/urdf/allegro_right_hand.urdf")).resolve()


def _cache_dir() -> Path:
    root = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache"))
    return root / "fingerflow"


def _absolute_meshes(root: ET.Element, robots: Path) -> None:
    prefix = "package://example-robot-data/robots/"
    for mesh in root.iter("mesh"):
        name = mesh.get("filename", "")
        if name.startswith(prefix):
            mesh.set("filename", str(robots / name[len(prefix) :]))


def _fixed(
    root: ET.Element, name: str, parent: str, child: str, xyz: tuple[float, ...], rpy: tuple[float, ...]
) -> None:
    joint = ET.SubElement(root, "joint", name=name, type="fixed")
    ET.SubElement(joint, "parent", link=parent)
    ET.SubElement(joint, "child", link=child)
    ET.SubElement(joint, "origin", xyz=" ".join(f"{v:.9g}" for v in xyz), rpy=" ".join(f"{v:.9g}" for v in rpy))


def _frame_link(root: ET.Element, name: str) -> None:
    link = ET.SubElement(root, "link", name=name)
    inertial = ET.SubElement(link, "inertial")
    ET.SubElement(inertial, "mass", value="0.001")
    ET.SubElement(inertial, "inertia", ixx="1e-8", ixy="0", ixz="0", iyy="1e-8", iyz="0", izz="1e-8")


def compose_text() -> str:
    """The composed URDF (deterministic for one installed example-robot-data)."""
    robots = _data_dir()
    arm = ET.parse(robots / "xarm_description/urdf/xarm7.urdf").getroot()
    hand = ET.parse(robots / "allegro_hand_description/urdf/allegro_right_hand.urdf").getroot()
    for tree in (arm, hand):
        _absolute_meshes(tree, robots)
    root = ET.Element("robot", name="allegro_xarm7")
    for element in list(arm) + list(hand):
        if element.tag in ("link", "joint", "material"):
            root.append(element)
    for joint in root.iter("joint"):
        if joint.get("name") == "world_joint":
            origin = joint.find("origin")
            if origin is not None:
                origin.set("xyz", f"0 0 {BASE_HEIGHT}")
    # The Allegro palm's base (z = -0.095 in palm_link) sits on the flange.
    _fixed(root, "hand_mount", "link_eef", "palm_link", (0.0, 0.0, 0.095), (0.0, 0.0, 0.0))
    _frame_link(root, "hand")
    rotation = [[0.0, 0.0, 1.0], [0.0, -1.0, 0.0], [1.0, 0.0, 0.0]]
    _fixed(root, "hand_joint", "palm_link", "hand", HAND_ORIGIN, rpy_of(np.array(rotation)))
    _frame_link(root, "camera")
    pitch = math.radians(CAMERA_PITCH_DEG)
    z_c = np.array([math.cos(pitch), 0.0, -math.sin(pitch)])
    x_c = np.array([0.0, -1.0, 0.0])
    _fixed(root, "camera_joint", "world", "camera", CAMERA, rpy_of(np.column_stack([x_c, np.cross(z_c, x_c), z_c])))
    ET.indent(root, space="  ")
    return '<?xml version="1.0"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def compose() -> tuple[Path, tuple[Path, ...]]:
    """Write the composed URDF to the cache (if it changed) and return its path and the
    folder its meshes live in."""
    text = compose_text()
    path = _cache_dir() / "allegro_xarm7.urdf"
    if not path.is_file() or path.read_text() != text:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(text)
        tmp.replace(path)
    return path, (_data_dir().parent,)
