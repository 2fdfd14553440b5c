"""The meshcat scene of a trial: the robot from its URDF, the table, the object, and in the
hand frame ``{H}`` the hand hull, the attractor ``x*``, the frame's axes, the commanded
translation, streamlines of the flow on the object's current plane and the object's trail.

Every layer lives under ``/fingerflow/<layer>`` (the hand-frame layers under
``/fingerflow/hand/<layer>``), so each can be toggled (:meth:`TrialScene.show`, or the
viewer's own scene tree). Lengths are metres, poses 4×4 homogeneous matrices in the world.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import meshcat
import meshcat.geometry as g
import numpy as np
import pinocchio as pin
from fingerflow.robots.pinocchio_model import PinocchioRobot, load_geometry
from fingerflow.robots.scene import GraspObject, Table
from fingerflow.robots.spec import RobotSpec
from pinocchio.visualize import MeshcatVisualizer

from fingerflow._checks import FloatArray
from fingerflow.controller import FingerFlow

ROOT = "fingerflow"
LAYERS = ("robot", "table", "object", "hull", "attractor", "frame", "twist", "flow", "trail")
HAND_LAYERS = ("hull", "attractor", "frame", "twist", "flow", "trail")
COLOURS = {"hull": 0x3A86FF, "object": 0xD62828, "attractor": 0xFFBE0B, "twist": 0x111111, "flow": 0x2A9D8F}
HULL_OPACITY = 0.45


def layer_path(layer: str) -> str:
    if layer not in LAYERS:
        raise ValueError(f"layer must be one of {list(LAYERS)}, got {layer!r}")
    return f"{ROOT}/hand/{layer}" if layer in HAND_LAYERS else f"{ROOT}/{layer}"


@dataclass(frozen=True)
class State:
    """What one drawn instant shows: full joint vector ``q`` [rad], the hand's and the
    object's world poses, the object's position ``x`` in ``{H}`` [m] and the commanded hand
    twist ``(v, ω)`` in ``{H}`` [m/s, rad/s] (``None``: not drawn)."""

    q: FloatArray
    hand: FloatArray
    object: FloatArray
    x: FloatArray
    twist: FloatArray | None = None


def streamlines(ff: FingerFlow, q_fingers: FloatArray, x: FloatArray, seeds: int = 24, steps: int = 30) -> FloatArray:
    """Segments (2, 3, K) of flow lines in ``{H}`` on the plane the object's flow acts in:
    the dynamic plane through the hand axis and ``x`` (palmar side, ``x3 ≥ 0``), the static
    plane ``x1 x3`` (dorsal side). Seeds on a ring of 0.1-0.3 m around ``x*``, Euler steps of
    ``0.2 / a1 / steps`` s along ``f_t``."""
    alpha = float(np.arctan2(x[1], x[0])) if x[2] >= 0.0 else 0.0
    u = np.array([np.cos(alpha), np.sin(alpha), 0.0])
    w = np.array([0.0, 0.0, 1.0])
    angles = np.linspace(0.0, 2.0 * np.pi, seeds, endpoint=False)
    radii = np.where(np.arange(seeds) % 2 == 0, 0.3, 0.15)
    start = ff.attractor + radii[:, None] * (np.cos(angles)[:, None] * u + np.sin(angles)[:, None] * w)
    hull = ff.hull(q_fingers)
    start = start[~hull.contains(start)]
    dt = 1.0 / ff.params.flow.a1 / steps
    pts, segments = start.copy(), []
    for _ in range(steps):
        v = ff.object_flow_batch(pts, q_fingers)
        nxt = pts + dt * v
        segments.append(np.stack([pts, nxt], axis=0))
        pts = nxt
    out: FloatArray = np.concatenate(segments, axis=1).transpose(0, 2, 1)
    return out


def hull_geometry(ff: FingerFlow, q_fingers: FloatArray) -> g.TriangularMeshGeometry:
    vertices, faces = ff.hull(q_fingers).mesh()
    return g.TriangularMeshGeometry(vertices, faces)


class TrialScene:
    """Draws a trial into a meshcat visualizer ``vis`` (live or recording)."""

    def __init__(
        self,
        vis: meshcat.Visualizer,
        spec: RobotSpec,
        ff: FingerFlow,
        bottle: GraspObject | None,
        table: Table | None,
        hidden: tuple[str, ...] = (),
    ) -> None:
        for layer in hidden:
            layer_path(layer)
        self.vis, self.spec, self.ff, self.bottle, self.table = vis, spec, ff, bottle, table
        self.hidden = hidden
        chain = PinocchioRobot(spec).full
        visual = load_geometry(spec, chain.model, pin.GeometryType.VISUAL)
        self._robot = MeshcatVisualizer(chain.model, None, visual)
        self._robot.initViewer(viewer=vis)
        self._robot.loadViewerModel(rootNodeName=layer_path("robot"), visual_color=[0.75, 0.75, 0.78, 1.0])
        self._to_pin = chain.to_pin  # the full joint vector as Pinocchio's configuration
        self._trail: list[FloatArray] = []

    def restart(self, ff: FingerFlow, bottle: GraspObject | None, table: Table | None) -> None:
        """Show another trial: its Finger Flow, object and table (the robot stays loaded)."""
        self.ff, self.bottle, self.table = ff, bottle, table
        self._trail = []
        for layer in ("table", "object", "hull", "flow", "twist", "trail"):
            self.vis[layer_path(layer)].delete()

    def draw_static(self) -> None:
        """The objects that do not change shape: table, object, attractor, axes of ``{H}``."""
        vis = self.vis
        vis["/Background"].set_property("top_color", [0.97, 0.97, 0.97])
        vis["/Background"].set_property("bottom_color", [0.78, 0.78, 0.8])
        if self.table is not None:
            t = self.table
            top = vis[layer_path("table")]
            top.set_object(
                g.Cylinder(0.03, t.radius), g.MeshLambertMaterial(color=0x8B5A2B)
            )  # meshcat cylinders run along y
            pose = np.eye(4)
            pose[:3, :3] = [[1, 0, 0], [0, 0, -1], [0, 1, 0]]
            pose[:3, 3] = [t.position[0], t.position[1], t.height - 0.015]
            top.set_transform(pose)
        if self.bottle is not None:
            b = self.bottle
            node = vis[layer_path("object")]["body"]
            node.set_object(g.Cylinder(b.height, b.radius), g.MeshLambertMaterial(color=COLOURS["object"]))
            turn = np.eye(4)
            turn[:3, :3] = [[1, 0, 0], [0, 0, -1], [0, 1, 0]]
            node.set_transform(turn)
        marker = vis[layer_path("attractor")]
        marker.set_object(g.Sphere(0.008), g.MeshLambertMaterial(color=COLOURS["attractor"]))
        marker.set_transform(_translation(self.ff.attractor))
        vis[layer_path("frame")].set_object(g.triad(0.08))
        for layer in self.hidden:
            vis[layer_path(layer)].set_property("visible", False)

    def look_at(self, target: FloatArray, offset: tuple[float, float, float] = (0.9, -0.8, 0.35)) -> None:
        """Frame a world point (the object at the start, so the hand and the object are in view)
        from ``offset`` [m] away. meshcat's orbit controls always aim at the world origin, so the
        scene's root is shifted by ``-target`` (every pose below it stays in world coordinates)
        and the camera placed at ``offset`` from the origin."""
        self.vis[ROOT].set_transform(_translation(-np.asarray(target, dtype=np.float64)))
        for helper in ("/Grid", "/Axes"):  # the viewer's own floor grid and world axes would sit at the target
            self.vis[helper].set_property("visible", False)
        node = self.vis["/Cameras/default"]
        node.set_transform(np.eye(4))
        x, y, z = offset  # three.js is y-up under "rotated"
        node["rotated/<object>"].set_property("position", [x, z, -y])

    def show(self, layer: str, visible: bool = True) -> None:
        self.vis[layer_path(layer)].set_property("visible", visible)

    def place(self, target: Any, state: State) -> None:
        """Set the moving poses (robot links, object, hand frame) on ``target``: the
        visualizer, or a frame of an animation (``with animation.at_frame(vis, k) as f``)."""
        robot = self._robot
        robot.viewer = target
        try:
            robot.display(self._to_pin(np.asarray(state.q)))
        finally:
            robot.viewer = self.vis
        target[layer_path("object")].set_transform(np.asarray(state.object))
        target[f"{ROOT}/hand"].set_transform(np.asarray(state.hand))

    def draw_shapes(self, state: State, node: str = "", trail: bool = True) -> None:
        """Redraw what changes shape with the fingers and the object: the hull, the flow
        lines, the commanded translation and the trail (under ``<layer>/<node>``)."""
        vis = self.vis
        q_fingers = np.asarray(state.q)[len(self.spec.arm_joints) :]

        def sub(path: str) -> Any:
            return vis[path][node] if node else vis[path]

        material = g.MeshLambertMaterial(color=COLOURS["hull"], opacity=HULL_OPACITY, transparent=True)
        sub(layer_path("hull")).set_object(hull_geometry(self.ff, q_fingers), material)
        lines = streamlines(self.ff, q_fingers, np.asarray(state.x))
        if lines.shape[2]:  # (3, 2K): start and end of each segment in turn
            pairs = np.stack([lines[0], lines[1]], axis=2).reshape(3, -1)
            sub(layer_path("flow")).set_object(
                g.LineSegments(g.PointsGeometry(pairs), g.LineBasicMaterial(color=COLOURS["flow"]))
            )
        v = np.zeros(3) if state.twist is None else np.asarray(state.twist)[:3]
        arrow = np.stack([np.zeros(3), 0.1 * v], axis=1)  # 0.1 s of the commanded translation
        sub(layer_path("twist")).set_object(
            g.Line(g.PointsGeometry(arrow), g.LineBasicMaterial(color=COLOURS["twist"], linewidth=3))
        )
        if trail:
            self.extend_trail(state.x)
            points = np.array(self._trail if len(self._trail) > 1 else self._trail * 2).T
            vis[layer_path("trail")].set_object(
                g.Line(g.PointsGeometry(points), g.LineBasicMaterial(color=COLOURS["object"]))
            )

    def extend_trail(self, x: FloatArray) -> None:
        """Add the object's position in ``{H}`` to its trail (drawn with the next shapes)."""
        self._trail.append(np.asarray(x, dtype=np.float64))


def _translation(p: FloatArray) -> FloatArray:
    out = np.eye(4)
    out[:3, 3] = p
    return out
