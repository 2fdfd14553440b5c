"""The grip, isolated: the robot's power grasp on an object held at the grasp pose (issue 13).

A trial mixes the approach with the grip; this check takes the approach away. The hand floats
(``robot.mount: floating``), a cylinder of the scenario's size is held by a soft weld (the
handover's holder) at ``x*`` with the orientation ``ᴴR_d`` in ``{H}``, the fingers go from the
hand cage ``q_{f,o}`` to the power grasp ``q_{f,d}`` in 0.5 s (Eq. (32), ``ε`` from 0 to 1)
and hold for 1 s; the weld is released; after 0.5 s the hand lifts 10 cm at 0.1 m/s and
carries the object 30 cm at 0.3 m/s (the floating hand's motion after a confirmed grasp).
Gravity takes one of four directions in the object's frame:

* ``axial``: along the object's axis (a standing bottle; the palm vertical),
* ``out_of_palm``: out of the palm (the palm faces down, the object hangs from the fingers),
* ``into_palm``: into the palm (the palm faces up, the object lies in it),
* ``across``: in the palm's plane, across the object's axis.

Reported per direction: the normal force [N] of each hand link on the object once closed, the
finger joints that feel it (``engaged``: the fewest joints that feel ``τ_ext ≥ τ_min``,
:func:`fingerflow.fingers.engaged` with the confirmation's ``torque_direction``, at any control
step of the hold's last half second, the count the grasp confirmation needs ``n_c`` of for a
second, Sec. 6), the object's displacement in ``{H}`` [m] by the closing and by the lift
and carry, and ``held`` (within 8 cm of ``x*`` at the end, a trial's ``held``).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import mujoco
import numpy as np
from fingerflow.robots.plant import Plant
from fingerflow.robots.scene import GraspObject, Scene
from fingerflow.robots.spec import RobotSpec

from fingerflow._checks import FloatArray
from fingerflow.fingers import closing_direction, engaged, finger_targets
from fingerflow.params import FingerFlowParams

GRAVITY_DIRECTIONS = ("axial", "out_of_palm", "into_palm", "across")
HELD_DISTANCE = 0.08  # [m], as a trial's ``held``
CLOSE_S, HOLD_S, SETTLE_S = 0.5, 1.0, 0.5  # closing, holding in the weld, after its release [s]
ENGAGED_S = 0.5  # [s]: the end of the hold over which the engaged joints are counted
LIFT = (0.1, 1.0)  # 10 cm up at 0.1 m/s [m/s, s]
CARRY = (0.3, 1.0)  # 30 cm sideways at 0.3 m/s


@dataclass(frozen=True)
class GripReport:
    """One gravity direction: the links' normal forces [N] once closed, the finger joints
    engaged through the hold's last half second (the fewest), the object's
    displacement in ``{H}`` [m] by the closing and by the lift and carry, and its distance
    from ``x*`` at the end [m]."""

    gravity: str
    forces: dict[str, float]
    engaged: int
    closing_shift_m: float
    carry_shift_m: float
    final_distance_m: float

    @property
    def held(self) -> bool:
        return self.final_distance_m < HELD_DISTANCE


def _frame(first: FloatArray, second: FloatArray) -> FloatArray:
    """The rotation whose first two columns are ``first`` and ``second`` (orthonormal)."""
    result: FloatArray = np.column_stack([first, second, np.cross(first, second)])
    return result


def object_rotation(params: FingerFlowParams, gravity: str) -> FloatArray:
    """The object's world rotation ``R_O`` that puts world gravity (``-z``) along ``gravity``
    in the object's frame, for the object held at ``ᴴR_d``."""
    if gravity not in GRAVITY_DIRECTIONS:
        raise ValueError(f"gravity: must be one of {', '.join(GRAVITY_DIRECTIONS)}, got {gravity!r}")
    rd = params.desired_rotation
    axis = np.array([0.0, 0.0, 1.0])  # the object's axis, in its frame
    palm = rd.T @ np.array([0.0, 0.0, 1.0])  # the palm normal x3, in the object's frame
    down = {"axial": -axis, "out_of_palm": palm, "into_palm": -palm, "across": np.cross(palm, axis)}[gravity]
    other = axis if gravity != "axial" else palm  # any direction perpendicular to ``down``
    # R_O maps the object's (down, other) onto the world's (-z, x)
    world = _frame(np.array([0.0, 0.0, -1.0]), np.array([1.0, 0.0, 0.0]))
    body = _frame(down, other)
    result: FloatArray = world @ body.T
    return result


def grip_check(
    spec: RobotSpec,
    bottle: GraspObject,
    params: FingerFlowParams,
    gravity: str,
    power_grasp: FloatArray | None = None,
    torque_min: float = 0.1,
    torque_direction: str = "closing",
) -> GripReport:
    """Close ``spec``'s fingers on ``bottle`` held at ``x*`` and ``ᴴR_d`` of ``params``, with
    world gravity along ``gravity`` in the object's frame; release, lift and carry.
    ``torque_min`` [N m] is the confirmation's threshold (the paper's 0.1) and
    ``torque_direction`` how a joint feels it (``SequenceParams.torque_direction``)."""
    floating = spec.with_plant(mount="floating")
    grasp = params.power_grasp if power_grasp is None else np.asarray(power_grasp, dtype=float)
    rotation = object_rotation(params, gravity)
    centre = np.array([0.5, -0.2, 1.2])
    held_bottle = replace(bottle, position=tuple(centre), orientation=rotation, rope_anchor=None)
    plant = Plant(floating, Scene(bottle=held_bottle, holder=True))
    hand = np.eye(4)
    hand[:3, :3] = rotation @ params.desired_rotation.T  # ᴴR_O = ᴴR_d
    attractor = np.array([0.0, 0.0, params.flow.attractor_height])
    hand[:3, 3] = centre - hand[:3, :3] @ attractor
    q = spec.home()
    q[len(spec.arm_joints) :] = params.hand_cage
    plant.reset(q, hand_pose=hand)
    steps = max(1, round(0.01 / plant.timestep))  # 10 ms per command
    dt = steps * plant.timestep

    def in_hand() -> FloatArray:
        h = plant.frame_pose("hand")
        out: FloatArray = h[:3, :3].T @ (plant.body_pose("bottle")[:3, 3] - h[:3, 3])
        return out

    n_close, n_hold = round(CLOSE_S / dt), round((CLOSE_S + HOLD_S) / dt)
    n_engaged = len(params.hand_cage)
    direction = closing_direction(params.hand_cage, grasp) if torque_direction == "closing" else None
    for k in range(n_hold):
        epsilon = min(1.0, (k + 1) / n_close)
        plant.step_hand(np.zeros(6), finger_targets(epsilon, params.hand_cage, grasp), steps)
        if k >= n_hold - round(ENGAGED_S / dt):
            felt = engaged(plant.finger_torques("bottle"), torque_min, direction)
            n_engaged = min(n_engaged, int(np.count_nonzero(felt)))
    closed = in_hand()
    forces = _normal_forces(plant)
    plant.data.eq_active[plant.model.equality("hold").id] = 0
    plant.step_hand(np.zeros(6), grasp, round(SETTLE_S / plant.timestep))
    world_to_hand = plant.frame_pose("hand")[:3, :3].T
    for direction, (speed, duration) in ((np.array([0.0, 0.0, 1.0]), LIFT), (np.array([-1.0, 0.0, 0.0]), CARRY)):
        v = world_to_hand @ direction * speed
        plant.step_hand(np.r_[v, 0.0, 0.0, 0.0], grasp, round(duration / plant.timestep))
    end = in_hand()
    return GripReport(
        gravity=gravity,
        forces=forces,
        engaged=n_engaged,
        closing_shift_m=float(np.linalg.norm(closed - attractor)),
        carry_shift_m=float(np.linalg.norm(end - closed)),
        final_distance_m=float(np.linalg.norm(end - attractor)),
    )


DEPTH_STEP, DEPTH_STEPS = 0.1, 5  # [rad]: the depth rule's step and how many it tries
CONFIRMATION_MARGIN = 2  # joints engaged beyond n_c that the depth rule asks for (see below)


@dataclass(frozen=True)
class DepthChoice:
    """The power grasp's depth rule on one object: for each depth ``δ`` [rad] added to the
    metacarpal flexion of every finger but the thumb, the fewest joints engaged over the four
    gravity directions and how many of them held (the rule stops at the chosen depth, the last
    tried) and the chosen power grasp."""

    depths: tuple[float, ...]
    engaged: tuple[int, ...]
    held: tuple[int, ...]
    power_grasp: FloatArray

    @property
    def depth(self) -> float:
        """The chosen depth [rad]."""
        return self.depths[-1]


def choose_power_grasp_depth(
    spec: RobotSpec,
    bottle: GraspObject,
    params: FingerFlowParams,
    torque_min: float = 0.1,
    joints_min: int = 6,
    margin: int = CONFIRMATION_MARGIN,
    torque_direction: str = "closing",
) -> DepthChoice:
    """The power grasp's depth rule (ours): the fingers of a power grasp close *on* the object
    with a margin for the confirmation (Sec. 6: ``n_c`` joints with ``τ_ext ≥ τ_min`` for a
    second). From ``q_{f,d}``, deepen the metacarpal flexion of the fingers but the thumb in
    steps of ``DEPTH_STEP`` to the first depth at which the fewest joints engaged over the four
    gravity directions (:func:`grip_check`) are at least ``n_c + margin`` and ``bottle`` is held
    in all four (the last tried if none is within ``DEPTH_STEPS``).

    Why a margin, and why ``2``: in closed loop the object settles 1-3 cm off ``x*`` and single
    contacts come and go, so a grasp that engages exactly ``n_c`` joints at ``x*`` is confirmed
    only by luck (the 5 cm bottle at depth 0 engages 6: Table 3's small cells timed out at
    ``x*``). Every step deeper takes the fingers further out of the hull as they close (the
    paper's rule that the hull covers the fingers; `fingerflow grip SCENARIO --choose` prints
    each depth's `hull_coverage_closed`), and the
    approach pays for it: on the 6 cm roly-poly the fitted grasp engages 8 and the floating hand
    held 99 of 100 with it, 92 with 0.1 rad more (0.13.0's margin of ``n_c``; docs/results.md).
    ``2`` is the margin of that grasp; a margin of 1 is not measured."""
    depths: list[float] = []
    engaged: list[int] = []
    held: list[int] = []
    for k in range(DEPTH_STEPS + 1):
        depth = k * DEPTH_STEP
        grasp = spec.deepened(params.power_grasp, depth)
        reports = [grip_check(spec, bottle, params, g, grasp, torque_min, torque_direction) for g in GRAVITY_DIRECTIONS]
        depths.append(depth)
        engaged.append(min(r.engaged for r in reports))
        held.append(sum(r.held for r in reports))
        if engaged[-1] >= joints_min + margin and held[-1] == len(GRAVITY_DIRECTIONS):
            break
    return DepthChoice(tuple(depths), tuple(engaged), tuple(held), spec.deepened(params.power_grasp, depths[-1]))


def _normal_forces(plant: Plant) -> dict[str, float]:
    """Each hand link's total normal force on the bottle [N]."""
    model, data = plant.model, plant.data
    bottle = model.body("bottle").id
    hand = set(plant.index.hand_bodies)
    forces: dict[str, float] = {}
    wrench = np.zeros(6)
    for i in range(data.ncon):
        contact = data.contact[i]
        a, b = int(model.geom_bodyid[contact.geom1]), int(model.geom_bodyid[contact.geom2])
        other = b if a == bottle else a if b == bottle else -1
        if other in hand:
            mujoco.mj_contactForce(model, data, i, wrench)
            name = model.body(other).name
            forces[name] = forces.get(name, 0.0) + float(wrench[0])
    return dict(sorted(forces.items()))
