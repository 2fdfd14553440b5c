"""What stands around the robot in the MuJoCo plant: a round table and a bottle (Sec. 6).

The defaults are the paper's: a round table 0.8 m across whose height is 0.9, 1.0 or 1.1 m
(Exp. 1), and the ketchup bottle, a homogeneous cylinder of 500 g, 30 cm tall and 5 cm
across. A bottle is free (it stands, falls, rolls) or hung from a rope (Exp. 2).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import mujoco
import numpy as np

from fingerflow._checks import FloatArray, as_array, positive

TABLE_THICKNESS = 0.03  # [m]


@dataclass(frozen=True)
class Table:
    """A round table: its centre ``position`` (x, y) [m] in the world, ``height`` of its top
    [m] and ``radius`` [m]."""

    position: tuple[float, float] = (0.55, -0.2)
    height: float = 1.0
    radius: float = 0.4
    friction: float = 0.8

    def __post_init__(self) -> None:
        as_array("table.position", self.position, (2,))
        positive("table.height", self.height)
        positive("table.radius", self.radius)
        positive("table.friction", self.friction)


@dataclass(frozen=True)
class GraspObject:
    """The object to grasp: a cylinder (the paper's ketchup bottle), or, with ``round_base``,
    the simulation study's roly-poly (a scene's ``bottle``, the plant's body ``bottle``).

    Attributes:
        position: centre of the cylinder [m] in the world; orientation: its rotation matrix
            (the bottle's axis is its z axis), upright by default.
        radius, height [m]; mass [kg]; friction: sliding friction coefficient (against the
            table; against the hand the pads' own, see ``hand_friction``).
        hand_friction: sliding friction coefficient between this bottle and the hand's pads,
            or ``None`` for the pads' own (``plant.pads.friction`` of the robot file): the
            pads' parameters win in every hand contact, so the bottle's ``friction`` alone
            does not reach them (Table 3 varies both).
        com_offset: centre of mass along the bottle's axis from its centre [m].
        round_base: the bottom is a hemisphere of the bottle's radius instead of a flat disc;
            with the centre of mass below the hemisphere's centre (``com_offset <
            radius - height / 2``) the bottle rights itself from any tilt: the roly-poly of
            the simulation study (Sec. 6.4), which rocks instead of toppling when pushed.
        rope_anchor: world point [m] a rope hangs the bottle from (its top), or ``None`` for a
            free bottle; rope_length [m]: the rope's length (default: the initial distance).
    """

    position: tuple[float, float, float] = (0.55, -0.2, 1.15)
    orientation: FloatArray = field(default_factory=lambda: np.eye(3))
    radius: float = 0.025
    height: float = 0.30
    mass: float = 0.5
    friction: float = 0.8
    com_offset: float = 0.0
    round_base: bool = False
    hand_friction: float | None = None
    rope_anchor: tuple[float, float, float] | None = None
    rope_length: float | None = None

    def __post_init__(self) -> None:
        as_array("bottle.position", self.position, (3,))
        rotation = as_array("bottle.orientation", self.orientation, (3, 3))
        if not np.allclose(rotation.T @ rotation, np.eye(3), atol=1e-6) or np.linalg.det(rotation) < 0:
            raise ValueError(f"bottle.orientation must be a rotation matrix, got {rotation.tolist()}")
        for name in ("radius", "height", "mass", "friction"):
            positive(f"bottle.{name}", getattr(self, name))
        if not abs(self.com_offset) < self.height / 2:
            raise ValueError(
                f"bottle.com_offset must lie inside the bottle (|.| < {self.height / 2}), got {self.com_offset}"
            )
        if self.round_base and not self.height > 2 * self.radius:
            raise ValueError(
                f"bottle.round_base needs height > 2 radius, got height {self.height} and radius {self.radius}"
            )
        if self.hand_friction is not None:
            positive("bottle.hand_friction", self.hand_friction)
        if self.rope_anchor is not None:
            as_array("bottle.rope_anchor", self.rope_anchor, (3,))
        if self.rope_length is not None:
            positive("bottle.rope_length", self.rope_length)

    def sight_points(self, slices: int = 5, ring: int = 4, ring_radius: float = 0.6) -> FloatArray:
        """Points inside the bottle, in its body frame [m] (n, 3), that a camera's line of sight
        is tested against (the tracker's occlusion): the axis point and ``ring`` points at
        ``ring_radius`` of the radius around it at the middle of each of ``slices`` equal slices
        of the length. A ray to a point inside the bottle meets its near surface first unless
        something is in between, so the share of clear rays is the share of the bottle in view,
        whatever side the camera sees it from."""
        z = -self.height / 2 + self.height * (np.arange(slices) + 0.5) / slices
        angles = 2 * np.pi * np.arange(ring) / ring
        around = np.vstack([np.zeros(2), ring_radius * self.radius * np.c_[np.cos(angles), np.sin(angles)]])
        out: FloatArray = np.array([[x, y, zk] for zk in z for x, y in around], dtype=np.float64)
        return out

    def inertia(self) -> FloatArray:
        """Principal moments [kg m^2] about the centre of mass: those of the homogeneous
        cylinder about its centre, also for an offset centre of mass (an approximation: a
        ballasted bottle turns a little more easily)."""
        r, h, m = self.radius, self.height, self.mass
        side = m * (3 * r**2 + h**2) / 12
        return np.array([side, side, m * r**2 / 2])


@dataclass(frozen=True)
class Scene:
    """Table and bottle, each optional. ``holder``: a simulated human hand, a mocap body
    ``holder`` that holds the bottle through a soft weld (equality ``hold``) until released."""

    table: Table | None = None
    bottle: GraspObject | None = None
    holder: bool = False


def _quat(rotation: FloatArray) -> FloatArray:
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, np.asarray(rotation, dtype=np.float64).ravel())
    return quat


def add_scene(spec: mujoco.MjSpec, scene: Scene) -> None:
    """Add the scene's bodies to a MuJoCo spec: the ``floor`` (z = 0), ``table`` (static) and
    ``bottle`` (free body named ``bottle`` with a free joint ``bottle_free``; a hung one gets
    the tendon ``rope``)."""
    world = spec.worldbody
    world.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[5, 5, 0.1], rgba=[0.5, 0.5, 0.5, 1])
    if scene.table is not None:
        t = scene.table
        x, y = t.position
        top = world.add_body(name="table", pos=[x, y, t.height - TABLE_THICKNESS / 2])
        top.add_geom(
            name="table_top",
            type=mujoco.mjtGeom.mjGEOM_CYLINDER,
            size=[t.radius, TABLE_THICKNESS / 2, 0],
            friction=[t.friction, 0.005, 0.0001],
            rgba=[0.6, 0.45, 0.3, 1],
        )
        top.add_geom(
            name="table_leg",
            type=mujoco.mjtGeom.mjGEOM_CYLINDER,
            size=[0.04, (t.height - TABLE_THICKNESS) / 2, 0],
            pos=[0, 0, -t.height / 2],
            rgba=[0.4, 0.3, 0.2, 1],
        )
    if scene.bottle is not None:
        b = scene.bottle
        body = world.add_body(name="bottle", pos=list(b.position), quat=list(_quat(b.orientation)))
        body.add_freejoint(name="bottle_free")
        body.explicitinertial = True
        body.mass = b.mass
        body.ipos = [0, 0, b.com_offset]
        body.inertia = list(b.inertia())
        bottom = b.radius if b.round_base else 0.0  # the cylinder starts above the hemisphere
        # the body's inertia is set above: its geoms carry no mass of their own
        surface = {"friction": [b.friction, 0.005, 0.0001], "rgba": [0.8, 0.1, 0.1, 1], "mass": 0, "density": 0}
        body.add_geom(
            name="bottle",
            type=mujoco.mjtGeom.mjGEOM_CYLINDER,
            size=[b.radius, (b.height - bottom) / 2, 0],
            pos=[0, 0, bottom / 2],
            **surface,
        )
        if b.round_base:
            body.add_geom(
                name="bottle_base",
                type=mujoco.mjtGeom.mjGEOM_SPHERE,
                size=[b.radius, 0, 0],
                pos=[0, 0, -b.height / 2 + b.radius],
                **surface,
            )
        if scene.holder:
            holder = world.add_body(name="holder", mocap=True, pos=list(b.position), quat=list(_quat(b.orientation)))
            holder.add_geom(
                type=mujoco.mjtGeom.mjGEOM_SPHERE,
                size=[0.04, 0, 0],
                rgba=[0.9, 0.7, 0.6, 0.5],
                contype=0,
                conaffinity=0,
            )
            hold = spec.add_equality(name="hold", type=mujoco.mjtEq.mjEQ_WELD, objtype=mujoco.mjtObj.mjOBJ_BODY)
            hold.name1, hold.name2 = "holder", "bottle"
            # anchor 0, relative pose identity (the holder starts at the bottle's pose), torquescale 1
            hold.data = [0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 1, 0]
            hold.solref = [0.02, 1.0]  # soft: a human grip, not a rigid clamp
        if b.rope_anchor is not None:
            top = np.asarray(b.orientation) @ np.array([0, 0, b.height / 2]) + np.asarray(b.position)
            length = b.rope_length if b.rope_length is not None else float(np.linalg.norm(top - b.rope_anchor))
            world.add_site(name="rope_anchor", pos=list(b.rope_anchor), size=[0.005, 0, 0])
            body.add_site(name="rope_end", pos=[0, 0, b.height / 2], size=[0.005, 0, 0])
            rope = spec.add_tendon(name="rope", limited=True, range=[0, length], width=0.002)
            rope.wrap_site("rope_anchor")
            rope.wrap_site("rope_end")
