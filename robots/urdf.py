"""Writing a URDF from primitives, shared by the robots' build scripts (neoDavid's
``build.py``, the Allegro/xArm7 ``compose.py``): number formatting, roll-pitch-yaw of a
rotation, rotations about an axis, a cylinder's inertia, and :class:`UrdfWriter`; and reading
the joints' velocity limits back (:func:`velocity_limits`, for the plant's finger servos)."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np


def num(value: float) -> str:
    text = f"{value:.9g}"
    return "0" if text == "-0" else text


def vec(values: Any) -> str:
    return " ".join(num(float(v)) for v in values)


def rpy_of(rotation: np.ndarray) -> tuple[float, float, float]:
    """URDF roll-pitch-yaw of a rotation matrix, ``R = R_z(yaw) R_y(pitch) R_x(roll)``."""
    pitch = math.asin(-max(-1.0, min(1.0, float(rotation[2, 0]))))
    if abs(math.cos(pitch)) > 1e-9:
        roll = math.atan2(float(rotation[2, 1]), float(rotation[2, 2]))
        yaw = math.atan2(float(rotation[1, 0]), float(rotation[0, 0]))
    else:  # gimbal lock: put everything in yaw
        roll, yaw = 0.0, math.atan2(-float(rotation[0, 1]), float(rotation[1, 1]))
    return roll, pitch, yaw


@dataclass(frozen=True)
class Shape:
    """A primitive in a link frame: ``kind`` sphere (radius), cylinder (radius, length along
    its axis) or box (three sizes); the cylinder's axis is the frame's z turned by ``rpy``."""

    kind: str
    size: tuple[float, ...]
    xyz: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)


def rot_z(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rot_axis(axis: np.ndarray, angle: float) -> np.ndarray:
    """Rodrigues: rotation by ``angle`` about the unit ``axis``."""
    k = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]])
    out: np.ndarray = np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * (k @ k)
    return out


def cylinder_inertia(mass: float, radius: float, length: float) -> tuple[float, float, float]:
    """Solid cylinder about its centre, axis z: ``(I_xx, I_yy, I_zz)`` [kg m^2]."""
    side = mass * (3 * radius**2 + length**2) / 12
    return side, side, mass * radius**2 / 2


@lru_cache(maxsize=16)
def velocity_limits(path: str) -> dict[str, float]:
    """Each joint's ``<limit velocity>`` [rad/s] in the URDF at ``path``, by joint name (joints
    without one are left out)."""
    out: dict[str, float] = {}
    for joint in ET.parse(path).getroot().iter("joint"):
        limit = joint.find("limit")
        velocity = None if limit is None else limit.get("velocity")
        if velocity is not None:
            out[str(joint.get("name"))] = float(velocity)
    return out


class UrdfWriter:
    def __init__(self, name: str, colours: dict[str, str]) -> None:
        """A robot ``name`` with the named materials ``colours`` (name → "r g b a")."""
        self.root = ET.Element("robot", name=name)
        for colour, rgba in colours.items():
            ET.SubElement(ET.SubElement(self.root, "material", name=colour), "color", rgba=rgba)

    def link(
        self,
        name: str,
        mass: float,
        com: Any = (0.0, 0.0, 0.0),
        inertia: Any = (1e-6, 1e-6, 1e-6),
        inertia_rpy: Any = (0.0, 0.0, 0.0),
        shapes: tuple[Shape, ...] = (),
        colour: str = "body",
    ) -> None:
        link = ET.SubElement(self.root, "link", name=name)
        inertial = ET.SubElement(link, "inertial")
        ET.SubElement(inertial, "origin", xyz=vec(com), rpy=vec(inertia_rpy))
        ET.SubElement(inertial, "mass", value=num(mass))
        ixx, iyy, izz = inertia
        ET.SubElement(inertial, "inertia", ixx=num(ixx), ixy="0", ixz="0", iyy=num(iyy), iyz="0", izz=num(izz))
        for tag in ("visual", "collision"):
            for i, shape in enumerate(shapes):
                element = ET.SubElement(link, tag, name=f"{name}_{i}")
                ET.SubElement(element, "origin", xyz=vec(shape.xyz), rpy=vec(shape.rpy))
                geometry = ET.SubElement(element, "geometry")
                if shape.kind == "sphere":
                    ET.SubElement(geometry, "sphere", radius=num(shape.size[0]))
                elif shape.kind == "cylinder":
                    ET.SubElement(geometry, "cylinder", radius=num(shape.size[0]), length=num(shape.size[1]))
                else:
                    ET.SubElement(geometry, "box", size=vec(shape.size))
                if tag == "visual":
                    ET.SubElement(element, "material", name=colour)

    def joint(
        self,
        name: str,
        kind: str,
        parent: str,
        child: str,
        xyz: Any = (0.0, 0.0, 0.0),
        rpy: Any = (0.0, 0.0, 0.0),
        axis: Any = None,
        limits: tuple[float, float, float, float] | None = None,
        damping: float | None = None,
    ) -> None:
        joint = ET.SubElement(self.root, "joint", name=name, type=kind)
        ET.SubElement(joint, "parent", link=parent)
        ET.SubElement(joint, "child", link=child)
        ET.SubElement(joint, "origin", xyz=vec(xyz), rpy=vec(rpy))
        if axis is not None:
            ET.SubElement(joint, "axis", xyz=vec(axis))
        if limits is not None:
            lower, upper, velocity, effort = limits
            ET.SubElement(
                joint, "limit", lower=num(lower), upper=num(upper), velocity=num(velocity), effort=num(effort)
            )
        if damping is not None:
            ET.SubElement(joint, "dynamics", damping=num(damping), friction="0")

    def text(self) -> str:
        ET.indent(self.root, space="  ")
        body = ET.tostring(self.root, encoding="unicode")
        header = (
            '<?xml version="1.0"?>\n'
            "<!-- Generated by build.py from design.yaml: edit those, then run\n"
            "     `python -m fingerflow.robots.neodavid.build`. -->\n"
        )
        return header + body + "\n"
