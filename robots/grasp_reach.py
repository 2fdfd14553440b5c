"""Where the arm can hold an object at the grasp pose (ours).

Finger Flow grasps with one fixed pose (Sec. 6.4): the object's centre at ``x*`` and its
orientation ``ᴴR_d`` in ``{H}``. For a cylinder (Assumption 1) only its axis matters, so the
grasp asks the active joints ``q`` for five things: the hand point ``x*`` at the object's
centre ``c`` [m] and ``ᴴR_d e_3`` (the object's axis in ``{H}``) on the object's axis ``a``
(world, unit):

    r(q) = [ (p_H(q) + R_H(q) x* - c) / σ ;  R_H(q) ᴴR_d e_3 - a ] = 0          (σ = 0.5 mm)

On a 5-joint arm (footnote 6) these are five equations in five unknowns: the grasp posture
is isolated, and it may lie outside the joint limits, put the arm into the robot's own body
(the forearm in the torso, a bottle a hand's width in front of the chest), or not exist at all.
A start from which the arm cannot hold the object at the grasp pose within its limits and clear
of its body tests the arm, not the method; :func:`grasp_posture` says which (the scenarios'
start draw uses it; the body since 0.22.0).

Where the posture is found it may still be singular for the task: at the border of the
places where the arm can hold the object at this pose, the 5x5 task Jacobian

    T(q) = [ J_v - [x*]x J_w ;  (I - a_H a_Hᵀ) J_w ]        (a_H = ᴴR_d e_3; J in {H}, LOCAL)

(the velocity of the hand point at ``x*`` and the turn of the object's axis, its spin left
out) loses rank, and near it the arm cannot turn the object's axis while it holds ``x*``
still. :attr:`GraspPosture.conditioning` is its smallest singular value: the object's place
should keep it well above 0 as well as the limits' margin.

The pose's spin about the palm normal moves where that border lies: the cage rule
(:mod:`fingerflow.cage`) admits a range of spins for an object, and :func:`choose_grasp_spin`
takes from it the one the arm holds best over the places a scenario puts the object
(:class:`SpinReach`; ``fingerflow pose SCENARIO``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from fingerflow.robots.pinocchio_model import PinocchioRobot
from scipy.optimize import least_squares

from fingerflow._checks import FloatArray
from fingerflow.controller import FingerFlow
from fingerflow.params import spun

POSITION_SCALE = 5e-4  # σ [m]: a position residual of σ weighs as much as a unit axis error
POSITION_TOLERANCE = 2.5e-4  # [m]: x* within this of the object's centre counts as held
# the object's axis within this of ᴴR_d's counts as held [deg]. Before 0.26.0 one bound of 0.5 on
# the whole residual passed an axis up to 29° off where the exact pose lies beyond a limit and the
# bounded fit stops on it: 24-27 of the tabletop's 50 places (docs/results.md, version 0.25.0,
# "The experiments' places"; tests/robots/test_grasp_reach.py)
EXACT_AXIS_DEG = 0.4


@dataclass(frozen=True)
class GraspPosture:
    """The active joints [rad] holding the object at the grasp pose, their smallest distance
    to a position limit [rad], the task's conditioning there and the angle [deg] between the
    object's axis and ``ᴴR_d``'s at that posture (at most the tolerance it was found with)."""

    q: FloatArray
    margin: float
    conditioning: float  # the smallest singular value of T(q) (module docstring)
    axis_error_deg: float


def solver_starts(robot: PinocchioRobot, count: int, seed: int = 0) -> list[FloatArray]:
    """Starts for :func:`grasp_posture`: home's active joints and ``count`` postures drawn
    uniformly within the limits from ``seed`` [rad]."""
    n = len(robot.spec.arm_active)
    lim = robot.limits()
    drawn = np.random.default_rng(seed).uniform(lim.lower[:n], lim.upper[:n], (count, n))
    return [robot.spec.home()[:n], *drawn]


def grasp_posture(
    robot: PinocchioRobot,
    centre: FloatArray,
    axis: FloatArray,
    attractor: FloatArray,
    desired_rotation: FloatArray,
    starts: list[FloatArray],
    min_margin: float = 0.0,
    axis_tolerance_deg: float = EXACT_AXIS_DEG,
) -> GraspPosture | None:
    """Of the grasp postures found from ``starts`` (active joints [rad]), the one farthest from
    the limits; ``None`` if none holds the pose (``x*`` within :data:`POSITION_TOLERANCE` of the
    centre, the axis within ``axis_tolerance_deg`` [deg] of ``ᴴR_d``'s: by default
    :data:`EXACT_AXIS_DEG`, the pose itself) at least ``min_margin`` [rad] inside every limit
    with the arm and hand clear of the robot's own body (:meth:`PinocchioRobot.body_gap` ≥ 0: a
    posture with the forearm in the torso is not one the arm can take). ``centre`` [m] and the
    unit ``axis`` are the object's in the world, ``attractor`` is ``x*`` [m] in ``{H}``,
    ``desired_rotation`` ``ᴴR_d``; ``min_margin`` is the IK's ``limit_margin`` where the arm is
    to reach the posture itself (it never commands a joint nearer its limit)."""
    spec = robot.spec
    n = len(spec.arm_active)
    lim = robot.limits()
    lower, upper = lim.lower[:n], lim.upper[:n]
    q_full = spec.home()
    c, a = np.asarray(centre, dtype=float), np.asarray(axis, dtype=float)
    x_star, axis_hand = np.asarray(attractor, dtype=float), np.asarray(desired_rotation)[:, 2]
    max_chord = 2.0 * math.sin(math.radians(axis_tolerance_deg) / 2.0)

    def residual(q: FloatArray) -> FloatArray:
        q_full[:n] = q
        hand = robot.frame_pose(q_full, "hand")
        rot = hand[:3, :3]
        return np.concatenate([(hand[:3, 3] + rot @ x_star - c) / POSITION_SCALE, rot @ axis_hand - a])

    best: GraspPosture | None = None
    for start in starts:
        fit = least_squares(residual, np.clip(start, lower, upper), bounds=(lower, upper))
        chord = float(np.linalg.norm(fit.fun[3:]))
        if float(np.linalg.norm(fit.fun[:3])) * POSITION_SCALE >= POSITION_TOLERANCE or chord > max_chord:
            continue
        margin = float(np.min(np.minimum(fit.x - lower, upper - fit.x)))
        q_full[:n] = fit.x
        if margin >= min_margin and (best is None or margin > best.margin) and robot.body_gap(q_full) >= 0.0:
            best = GraspPosture(
                q=fit.x,
                margin=margin,
                conditioning=task_conditioning(robot, q_full, x_star, axis_hand),
                axis_error_deg=math.degrees(2.0 * math.asin(chord / 2.0)),
            )
    return best


def task_conditioning(robot: PinocchioRobot, q_full: FloatArray, attractor: FloatArray, axis_hand: FloatArray) -> float:
    """The smallest singular value of :func:`task_jacobian`."""
    return float(np.linalg.svd(task_jacobian(robot, q_full, attractor, axis_hand), compute_uv=False)[-1])


def task_jacobian(
    robot: PinocchioRobot, q_full: FloatArray, attractor: FloatArray, axis_hand: FloatArray
) -> FloatArray:
    """``T(q)`` (6, n) of the module docstring (its last 3 rows have rank 2) at the full
    configuration ``q_full``, for ``x*`` = ``attractor`` [m] and the object's unit axis
    ``axis_hand`` in ``{H}``; columns the active joints, rows in ``{H}`` [m/rad, 1/rad]."""
    n = len(robot.spec.arm_active)
    jac = robot.jacobian(robot.to_reduced(q_full), "hand")[:, :n]  # LOCAL_WORLD_ALIGNED
    rot = robot.frame_pose(q_full, "hand")[:3, :3]
    j_v, j_w = rot.T @ jac[:3], rot.T @ jac[3:]  # in {H}
    x1, x2, x3 = np.asarray(attractor, dtype=float).tolist()
    skew = np.array([[0.0, -x3, x2], [x3, 0.0, -x1], [-x2, x1, 0.0]])
    a = np.asarray(axis_hand, dtype=float)
    task: FloatArray = np.vstack([j_v - skew @ j_w, j_w - np.outer(a, a @ j_w)])
    return task


def posture_placing_object(
    robot: PinocchioRobot,
    centre: FloatArray,
    x_hand: FloatArray,
    near: FloatArray,
    lower: FloatArray,
    upper: FloatArray,
) -> FloatArray | None:
    """The active joints nearest ``near`` [rad] at which the point ``centre`` [m] (world) lies
    at ``x_hand`` [m] in ``{H}``; ``None`` if none is found within :data:`POSITION_TOLERANCE`.
    Only the first ``len(lower)`` joints move, within ``[lower, upper]``; the rest keep
    ``near``'s values. A start of a trial: the object where it stands, the hand drawn
    around it. Minimises ``|(R_Hᵀ (c - p_H) - x_hand) / σ|² + |q - near|²``."""
    spec = robot.spec
    n, m = len(spec.arm_active), len(lower)
    q_full = spec.home()
    q_full[:n] = near
    c, x = np.asarray(centre, dtype=float), np.asarray(x_hand, dtype=float)
    start = np.asarray(near, dtype=float)[:m]

    def residual(q: FloatArray) -> FloatArray:
        q_full[:m] = q
        hand = robot.frame_pose(q_full, "hand")
        return np.concatenate([(hand[:3, :3].T @ (c - hand[:3, 3]) - x) / POSITION_SCALE, q - start])

    fit = least_squares(residual, np.clip(start, lower, upper), bounds=(lower, upper))
    if float(np.linalg.norm(fit.fun[:3])) * POSITION_SCALE >= POSITION_TOLERANCE:
        return None
    found: FloatArray = np.concatenate([fit.x, np.asarray(near, dtype=float)[m:]])
    return found


@dataclass(frozen=True)
class SpinReach:
    """The grasp pose turned by ``spin_deg`` about the palm normal (``R_z(θ) ᴴR_d``): the
    cage rule's clearance for the object (:func:`fingerflow.cage.cage_fit`, at least 1 to
    pass) and how the arm holds that pose over a set of object places."""

    spin_deg: float  # θ [deg], a turn of the scenario's own ᴴR_d
    cage_clearance: float
    admissible: bool  # the object fits the cage at this pose (the cage rule's CageFit.passed)
    reached: float  # the share of the places at which the arm holds the pose (grasp_posture)
    conditioning: float  # the median over the places of the task's conditioning (0 where not held)


def spin_reach(
    robot: PinocchioRobot,
    ff: FingerFlow,
    centres: list[FloatArray],
    spins_deg: list[float],
    starts: list[FloatArray],
    min_margin: float = 0.0,
) -> list[SpinReach]:
    """:class:`SpinReach` of each spin ``θ`` [deg] of ``ff``'s ``ᴴR_d`` for the upright
    object (``ff``'s ``r_o`` and half-length) at ``centres`` [m, world], the postures at least
    ``min_margin`` [rad] inside the limits; the arm's figures are taken only where the cage
    rule passes (else 0)."""
    from fingerflow.cage import cage_fit

    params = ff.params
    attractor = np.array([0.0, 0.0, params.flow.attractor_height])
    up = np.array([0.0, 0.0, 1.0])
    out = []
    for spin in spins_deg:
        rotation = spun(params.desired_rotation, spin)
        fit = cage_fit(ff, rotation, params.object_half_length, spin)
        reached, conditioning = 0.0, 0.0
        if fit.passed:
            found = [grasp_posture(robot, c, up, attractor, rotation, starts, min_margin) for c in centres]
            reached = sum(f is not None for f in found) / len(found)
            conditioning = float(np.median([0.0 if f is None else f.conditioning for f in found]))
        out.append(SpinReach(float(spin), fit.clearance, fit.passed, reached, conditioning))
    return out


def choose_grasp_spin(reaches: list[SpinReach]) -> SpinReach | None:
    """The grasp pose's reach rule: of the spins the cage rule admits, the one the arm holds
    at the most places, then best (the largest median conditioning; on a tie the smallest
    turn). ``None`` if the cage admits none."""
    admissible = [r for r in reaches if r.admissible]
    if not admissible:
        return None
    return max(admissible, key=lambda r: (round(r.reached, 6), round(r.conditioning, 6), -abs(r.spin_deg)))
