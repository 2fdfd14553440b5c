"""Replay a saved trial (``trajectories/trial_NNNNN.npz`` of ``fingerflow run``) in meshcat:
an animation of the robot, the object and the hand frame over the trial's timeline, with the
hull, the flow lines and the commanded translation at key frames (shown in turn), and the
object's whole trail in ``{H}``. ``--html`` writes it as a self-contained page instead of
serving it live."""

from __future__ import annotations

import zipfile
from dataclasses import dataclass
from pathlib import Path

import meshcat
import numpy as np
from fingerflow.robots.load import load_spec
from fingerflow.robots.scene import GraspObject, Table
from fingerflow.robots.spec import RobotSpec
from fingerflow.viz import html
from fingerflow.viz.scene import State, TrialScene, layer_path
from fingerflow.viz.window import recorder
from meshcat.animation import Animation

from fingerflow._checks import FloatArray
from fingerflow.controller import FingerFlow

REQUIRED = ("t", "q", "object", "hand", "x", "twist", "joint_names", "robot", "object_size", "attractor", "table")
FPS = 25.0  # animation frames per trial second
KEY_FRAMES = 8  # hull and flow drawn at this many instants


@dataclass(frozen=True)
class Trajectory:
    """A saved trial: times ``t`` (N,) [s], full joints ``q`` (N, n), world poses of the object
    and the hand (N, 4, 4), ``x`` (N, 3) and ``twist`` (N, 6) in ``{H}``, and its set-up."""

    path: Path
    t: FloatArray
    q: FloatArray
    object: FloatArray
    hand: FloatArray
    x: FloatArray
    twist: FloatArray
    spec: RobotSpec
    bottle: GraspObject
    table: Table | None
    attractor: FloatArray

    def state(self, i: int) -> State:
        return State(self.q[i], self.hand[i], self.object[i], self.x[i], self.twist[i])


def load(path: str | Path) -> Trajectory:
    """Read and check a trial file; every problem is a ``ValueError`` naming the file."""
    file = Path(path)
    if file.is_dir():
        raise ValueError(f"trial file {str(file)!r} is a folder; give one of its trajectories/trial_NNNNN.npz")
    if not file.is_file():
        raise ValueError(f"trial file {str(file)!r} does not exist")
    with file.open("rb") as head:
        if head.read(4) != b"PK\x03\x04":
            raise ValueError(
                f"trial file {str(file)!r} is not a trial file (.npz, a zip archive): give a "
                "trajectories/trial_NNNNN.npz that `fingerflow run` wrote"
            )
    try:
        with np.load(file, allow_pickle=False) as data:
            arrays = {k: data[k] for k in data.files}
    except (OSError, ValueError, zipfile.BadZipFile, EOFError) as error:
        raise ValueError(f"trial file {str(file)!r} is not a readable trial file (.npz): {error}") from error
    missing = [k for k in REQUIRED if k not in arrays]
    if missing:
        raise ValueError(f"trial file {str(file)!r} lacks {missing}: not written by `fingerflow run`, or too old")
    n = len(arrays["t"])
    shapes = {
        "q": (n, len(arrays["joint_names"])),
        "object": (n, 4, 4),
        "hand": (n, 4, 4),
        "x": (n, 3),
        "twist": (n, 6),
    }
    for key, shape in shapes.items():
        if arrays[key].shape != shape:
            raise ValueError(f"trial file {str(file)!r}: {key} has shape {arrays[key].shape}, expected {shape}")
    if n < 2 or not np.all(np.isfinite(arrays["q"])) or not np.all(np.diff(arrays["t"]) > 0):
        raise ValueError(f"trial file {str(file)!r}: needs at least 2 samples, finite joints and increasing times")
    spec = load_spec(str(arrays["robot"]))
    if tuple(str(n) for n in arrays["joint_names"]) != spec.full_joints:
        raise ValueError(f"trial file {str(file)!r}: its joints are not robot {spec.name!r}'s")
    radius, height = (float(v) for v in arrays["object_size"])
    table = arrays["table"]
    return Trajectory(
        path=file,
        t=arrays["t"],
        q=arrays["q"],
        object=arrays["object"],
        hand=arrays["hand"],
        x=arrays["x"],
        twist=arrays["twist"],
        spec=spec,
        bottle=GraspObject(radius=radius, height=height),
        table=None
        if table.size == 0
        else Table(position=(float(table[0]), float(table[1])), height=float(table[2]), radius=float(table[3])),
        attractor=arrays["attractor"],
    )


def finger_flow(trajectory: Trajectory) -> FingerFlow:
    """The robot's Finger Flow with the trial's object radius and attractor."""
    overrides = {"object_radius": trajectory.bottle.radius, "attractor": [float(v) for v in trajectory.attractor]}
    return FingerFlow(trajectory.spec.finger_flow_with(overrides))


def build(vis: meshcat.Visualizer, trajectory: Trajectory, hidden: tuple[str, ...] = ()) -> TrialScene:
    """Draw the trial into ``vis`` with its animation (clip time = trial time)."""
    scene = TrialScene(vis, trajectory.spec, finger_flow(trajectory), trajectory.bottle, trajectory.table, hidden)
    scene.draw_static()
    scene.look_at(trajectory.object[0][:3, 3])
    t = trajectory.t
    frames = np.arange(0.0, t[-1] + 1e-9, 1.0 / FPS)
    index = np.clip(np.searchsorted(t, frames), 0, len(t) - 1)
    keys = np.unique(np.linspace(0, len(frames) - 1, KEY_FRAMES).round().astype(int))
    for k, frame in enumerate(keys):
        scene.draw_shapes(trajectory.state(int(index[frame])), node=f"k{k}", trail=False)
    # the whole trail in {H}, once
    for i in range(0, len(t), max(1, len(t) // 400)):
        scene.extend_trail(trajectory.x[i])
    scene.draw_shapes(trajectory.state(int(index[0])), node="k0", trail=True)
    animation = Animation(default_framerate=FPS)
    for f, i in enumerate(index):
        with animation.at_frame(vis, f) as target:
            scene.place(target, trajectory.state(int(i)))
            shown = int(np.searchsorted(keys, f, side="right")) - 1
            for k in range(len(keys)):
                for layer in ("hull", "flow", "twist"):
                    target[layer_path(layer)][f"k{k}"].set_property("visible", "boolean", k == shown)
    scene.place(vis, trajectory.state(0))
    vis.set_animation(animation, play=False)
    return scene


def write_html(trajectory: Trajectory, out: str | Path, hidden: tuple[str, ...] = ()) -> Path:
    vis, window = recorder()
    build(vis, trajectory, hidden)
    return html.write(Path(out), window.commands, title=f"fingerflow: {trajectory.path.name}")
