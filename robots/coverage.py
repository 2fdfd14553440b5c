"""How well a hull covers its hand: surface coverage and the hull's void (App. A's design goal).

The hand's collision geometry (the palm link and its subtree, as Pinocchio loads it from the
URDF) is posed by forward kinematics and expressed in ``{H}``. Then

* **coverage** = the share of points sampled uniformly (by area) on the hand's outer
  surface that lie in the non-inflated hull (``Γ ≤ 1``, with ``r_o = 0``). Points of one
  primitive's surface that lie inside another primitive are not on the outer surface and
  are not sampled;
* **void** = the share of the hull's volume that no primitive of the hand fills (Monte
  Carlo over a box around the hull).

The paper designs its hull to cover the hand while keeping the void small (Sec. 3.1).

* **clearance** = the share of those surface points ``p`` whose offset ``p + r_o n(p)`` along
  the outward normal lies in the *extended* hull (``Γ ≤ 1`` with the object radius and the
  hull's inflation, as the controller sees it): where it does not, an object of radius ``r_o``
  whose centre the flow keeps at ``Γ = 1`` overlaps the hand there. The extended hull of
  Eq. (A.13) pads by ``r_o/2`` per side; a covering hull padded by ``r_o`` (``inflation: 1``,
  the Minkowski sum) clears every point it covers.
* **knot drift** = how far a finger leaves the meridian plane of the knot it feeds: the
  circular mean of the meridian angle ``α = atan2(x2, x1)`` of its distal link's surface
  points, minus the knot's ``α_k`` [deg]. The hull is a planar tree in each knot's plane (App.
  A.2: a finger flexes in its knot's meridian plane), so a finger that drifts out of it as it
  closes leaves the hull there whatever its segments' lengths.
* **joint excess** = how far a knot's finger joints pass the hull's joint bounds ``[q_min,
  q_max]`` [rad]: the hull's tree stops there and the finger closes on beyond it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import coal
import numpy as np
import pinocchio as pin
from fingerflow.robots.pinocchio_model import PinocchioRobot
from fingerflow.robots.spec import RobotSpec

from fingerflow._checks import FloatArray
from fingerflow.hull import HandHull
from fingerflow.hull_params import HullParams

# Γ is computed in floating point; a point on the hull's boundary (Γ = 1) is covered.
GAMMA_TOLERANCE = 1e-9


@dataclass(frozen=True)
class Primitive:
    """A sphere (size = (r,)), cylinder (size = (r, half length), axis z) or box (size =
    half sides) at ``pose`` (4×4), on the link ``link`` ("" when not a robot's)."""

    kind: str
    size: tuple[float, ...]
    pose: FloatArray
    link: str = ""

    def area(self) -> float:
        if self.kind == "sphere":
            return 4 * np.pi * self.size[0] ** 2
        if self.kind == "cylinder":
            r, h = self.size
            return 2 * np.pi * r * (2 * h) + 2 * np.pi * r**2
        a, b, c = self.size
        return 8 * (a * b + b * c + c * a)

    def sample(self, n: int, rng: np.random.Generator) -> FloatArray:
        """``n`` points uniform on the surface, in the frame the pose maps to."""
        if self.kind == "sphere":
            v = rng.normal(size=(n, 3))
            local = self.size[0] * v / np.linalg.norm(v, axis=1, keepdims=True)
        elif self.kind == "cylinder":
            r, h = self.size
            side = rng.random(n) < (2 * h) / (2 * h + r)  # side area : cap area = 2h : r
            phi = rng.uniform(0, 2 * np.pi, n)
            rho = np.where(side, r, r * np.sqrt(rng.random(n)))
            z = np.where(side, rng.uniform(-h, h, n), np.where(rng.random(n) < 0.5, -h, h))
            local = np.column_stack([rho * np.cos(phi), rho * np.sin(phi), z])
        else:
            half = np.asarray(self.size)
            areas = np.array([half[1] * half[2], half[0] * half[2], half[0] * half[1]])
            axis = rng.choice(3, size=n, p=areas / areas.sum())
            local = rng.uniform(-1, 1, (n, 3)) * half
            sign = np.where(rng.random(n) < 0.5, -1.0, 1.0)
            local[np.arange(n), axis] = sign * half[axis]
        out: FloatArray = local @ self.pose[:3, :3].T + self.pose[:3, 3]
        return out

    def signed_distance(self, points: FloatArray) -> FloatArray:
        """Signed distance [m] of points to the surface (negative inside)."""
        local = (points - self.pose[:3, 3]) @ self.pose[:3, :3]
        if self.kind == "sphere":
            out: FloatArray = np.linalg.norm(local, axis=1) - self.size[0]
            return out
        if self.kind == "cylinder":
            r, h = self.size
            d = np.column_stack([np.hypot(local[:, 0], local[:, 1]) - r, np.abs(local[:, 2]) - h])
        else:
            d = np.abs(local) - np.asarray(self.size)
        outside = np.linalg.norm(np.maximum(d, 0.0), axis=1)
        inside = np.minimum(d.max(axis=1), 0.0)
        result: FloatArray = outside + inside
        return result


def _primitive(geometry: coal.CollisionGeometry, pose: FloatArray, name: str, link: str) -> Primitive:
    if isinstance(geometry, coal.Sphere):
        return Primitive("sphere", (float(geometry.radius),), pose, link)
    if isinstance(geometry, coal.Cylinder):
        return Primitive("cylinder", (float(geometry.radius), float(geometry.halfLength)), pose, link)
    if isinstance(geometry, coal.Box):
        return Primitive("box", tuple(float(v) for v in geometry.halfSide), pose, link)
    raise ValueError(
        f"collision geometry {name!r} of the hand is a {type(geometry).__name__}; coverage needs primitives"
    )


def hand_links(robot: PinocchioRobot) -> set[str]:
    """The palm link and every link below it."""
    model = robot.full.model
    palm = robot.frame_id(robot.spec.palm_link)
    links = set()
    for i, frame in enumerate(model.frames):
        j = i
        while j != 0 and j != palm:
            j = model.frames[j].parentFrame
        if j == palm:
            links.add(frame.name)
    return links


def hand_primitives(robot: PinocchioRobot, q_full: FloatArray) -> list[Primitive]:
    """The hand's collision primitives at ``q_full``, posed in ``{H}``."""
    links = hand_links(robot)
    placements = robot.collision_placements(q_full)
    world_to_hand = np.linalg.inv(robot.pose("hand"))
    out = []
    for geom, (link, pose) in zip(robot.collision.geometryObjects, placements, strict=True):
        if link in links:
            out.append(_primitive(geom.geometry, world_to_hand @ pose, geom.name, link))
    if not out:
        raise ValueError(f"robot {robot.spec.name!r}: no collision geometry under link {robot.spec.palm_link!r}")
    return out


def knot_links(robot: PinocchioRobot) -> dict[str, str]:
    """For each hull knot fed by finger joints, its finger's distal link: the link its third
    joint carries (``{knot name: URDF link}``)."""
    spec, model = robot.spec, robot.full.model
    out = {}
    for knot in spec.finger_flow.hull.knots:
        if knot.joints is None:
            continue
        joint = model.getJointId(spec.finger_joints[knot.joints[2]])
        links = [f.name for f in model.frames if f.parentJoint == joint and f.type == pin.FrameType.BODY]
        if links:
            out[knot.name] = links[0]
    return out


def knot_drift(
    robot: PinocchioRobot, q_full: FloatArray, rng: np.random.Generator, samples: int = 500
) -> dict[str, float]:
    """The knot drift of each knot fed by finger joints at ``q_full`` (module docstring): the
    circular mean of its distal link's surface meridian angle minus ``α_k``, in [-180, 180) [deg]."""
    prims = hand_primitives(robot, q_full)
    out = {}
    alphas = {knot.name: knot.alpha for knot in robot.spec.finger_flow.hull.knots}
    for knot, link in knot_links(robot).items():
        own = [prim for prim in prims if prim.link == link]
        if not own:
            continue
        pts, _ = surface_points(own, samples, rng)
        angle = np.arctan2(pts[:, 1], pts[:, 0])
        mean = math.atan2(float(np.sin(angle).mean()), float(np.cos(angle).mean()))
        drift = math.degrees(mean - alphas[knot])
        out[knot] = (drift + 180.0) % 360.0 - 180.0
    return out


def surface_points(primitives: list[Primitive], n: int, rng: np.random.Generator) -> tuple[FloatArray, np.ndarray]:
    """``n`` points uniform by area on the outer surface of the union of primitives, and the
    index of the primitive each lies on."""
    areas = np.array([p.area() for p in primitives])
    chunks: list[FloatArray] = []
    owners: list[np.ndarray] = []
    total, draw = 0, n
    while total < n:
        kind = rng.choice(len(primitives), size=draw, p=areas / areas.sum())
        for i, prim in enumerate(primitives):
            pts = prim.sample(int((kind == i).sum()), rng)
            keep = np.ones(len(pts), dtype=bool)
            for j, other in enumerate(primitives):
                if j != i:
                    keep &= other.signed_distance(pts) >= -1e-9
            chunks.append(pts[keep])
            owners.append(np.full(int(keep.sum()), i))
            total += int(keep.sum())
    out, owner = np.concatenate(chunks), np.concatenate(owners)
    order = rng.permutation(len(out))[:n]
    return out[order], owner[order]


def outward_normals(primitives: list[Primitive], points: FloatArray, step: float = 1e-6) -> FloatArray:
    """Unit outward normals (N, 3) of the union of primitives at surface ``points``: the
    central-difference gradient of the union's signed distance (the smallest)."""

    def distance(x: FloatArray) -> FloatArray:
        out: FloatArray = np.min([prim.signed_distance(x) for prim in primitives], axis=0)
        return out

    grad = np.column_stack(
        [(distance(points + step * e) - distance(points - step * e)) / (2 * step) for e in np.eye(3)]
    )
    norms = np.linalg.norm(grad, axis=1, keepdims=True)
    result: FloatArray = grad / np.maximum(norms, 1e-12)
    return result


@dataclass(frozen=True)
class Clearance:
    clearance: float  # share of the hand's surface an object of radius r_o at Γ >= 1 cannot reach
    worst_overlap_m: float  # largest first-order depth by which such an object overlaps the hand
    object_radius: float  # r_o [m]
    by_link: dict[str, float]  # the same share of each link's surface (the links of the palm's subtree)


def clearance(
    robot: PinocchioRobot,
    q_full: FloatArray,
    rng: np.random.Generator,
    object_radius: float,
    surface_samples: int = 6000,
) -> Clearance:
    """Clearance of the robot's extended hull (its inflation, ``r_o = object_radius``) at ``q_full``."""
    robot.forward(q_full)
    prims = hand_primitives(robot, q_full)
    q_fingers = q_full[len(robot.spec.arm_joints) :]
    hull = HandHull(robot.spec.finger_flow.hull, q_fingers, object_radius=object_radius)
    pts, owner = surface_points(prims, surface_samples, rng)
    offset = pts + object_radius * outward_normals(prims, pts)
    gamma = hull.gamma(offset)
    clear = gamma <= 1.0 + GAMMA_TOLERANCE
    worst = float(np.max((np.sqrt(gamma[~clear]) - 1.0) * hull.half_width)) if np.any(~clear) else 0.0
    return Clearance(
        clearance=float(clear.mean()),
        worst_overlap_m=worst,
        object_radius=object_radius,
        by_link=_by_link(prims, owner, clear),
    )


@dataclass(frozen=True)
class Coverage:
    coverage: float  # share of the hand's surface inside the hull
    void: float  # share of the hull's volume the hand does not fill
    points: int  # surface points sampled
    worst_outside_m: float  # largest distance of an uncovered point outside the hull (first order)
    by_link: dict[str, float]  # the same share of each link's surface (the links of the palm's subtree)


def coverage(
    robot: PinocchioRobot,
    q_full: FloatArray,
    rng: np.random.Generator,
    surface_samples: int = 6000,
    volume_samples: int = 200_000,
) -> Coverage:
    """Coverage and void of the robot's hull (its Finger Flow hull, not inflated) at ``q_full``."""
    robot.forward(q_full)
    prims = hand_primitives(robot, q_full)
    q_fingers = q_full[len(robot.spec.arm_joints) :]
    hull = HandHull(robot.spec.finger_flow.hull, q_fingers, object_radius=0.0)
    pts, owner = surface_points(prims, surface_samples, rng)
    gamma = hull.gamma(pts)
    inside = gamma <= 1.0 + GAMMA_TOLERANCE
    worst = float(np.max((np.sqrt(gamma[~inside]) - 1.0) * hull.half_width)) if np.any(~inside) else 0.0
    vertices, _ = hull.mesh()
    low, high = vertices.min(axis=0), vertices.max(axis=0)
    cloud = rng.uniform(low, high, (volume_samples, 3))
    in_hull = cloud[hull.contains(cloud)]
    filled = np.zeros(len(in_hull), dtype=bool)
    for prim in prims:
        filled |= prim.signed_distance(in_hull) <= 0.0
    void = float(1.0 - filled.mean()) if len(in_hull) else 1.0
    return Coverage(
        coverage=float(inside.mean()),
        void=void,
        points=len(pts),
        worst_outside_m=worst,
        by_link=_by_link(prims, owner, inside),
    )


def _by_link(primitives: list[Primitive], owner: np.ndarray, flags: np.ndarray) -> dict[str, float]:
    """The share of ``flags`` among the surface points of each link (``owner``: each point's primitive)."""
    link = np.array([prim.link for prim in primitives])[owner]
    return {name: float(flags[link == name].mean()) for name in sorted(set(link.tolist()))}


def joint_excess(params: HullParams, q_fingers: FloatArray) -> dict[str, float]:
    """How far [rad] each finger-fed knot's joints lie beyond the hull's bounds ``[q_min, q_max]``
    (Fig. 12, Fig. 4 (d)) at ``q_fingers``: the largest of ``q + offset - q_max`` and ``q_min - q -
    offset`` over its three joints, 0 within them. Where it is positive the hull's tree stops
    short of the finger, which then leaves the hull however the knot's lengths are chosen."""
    q = np.asarray(q_fingers, dtype=float)
    out = {}
    for knot in params.knots:
        if knot.joints is None:
            continue
        raw = q[list(knot.joints)] + np.asarray(knot.offsets)
        out[knot.name] = float(max(np.max(raw - params.joint_max), np.max(params.joint_min - raw), 0.0))
    return out


def power_grasp_coverage(spec: RobotSpec, fingers: FloatArray, seed: int = 0, surface_samples: int = 6000) -> float:
    """The share of the hand's surface inside ``spec``'s hull with the fingers at ``fingers``
    (the arm at home): the paper's rule that the hull covers the fingers, at a closed grasp."""
    q = spec.home()
    q[len(spec.arm_joints) :] = fingers
    rng = np.random.default_rng(seed)
    return coverage(PinocchioRobot(spec), q, rng, surface_samples, volume_samples=1000).coverage
