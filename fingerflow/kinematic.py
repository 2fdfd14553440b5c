"""A kinematic closed loop: a free-flying hand frame that follows Finger Flow exactly.

The simplest plant there is: the hand's pose integrates the body twist of each step
(``ᵂṗ_H = ᵂR_H v``, ``ᵂṘ_H = ᵂR_H [ω]×``), the object is stationary in the world, and the fingers
either stay in the hand cage or track ``finger_targets`` with a first-order lag. It checks the
method end to end without arm, IK or physics.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from fingerflow._checks import FloatArray
from fingerflow.cage import axis_points
from fingerflow.controller import FingerFlow
from fingerflow.flow import Region

FingerClearance = Callable[[FloatArray, FloatArray, FloatArray], float]
"""``(centre, axis, q_fingers) -> d`` [m]: the smallest distance between the object (its
centre and axis in ``{H}``) and the hand's fingers at ``q_fingers`` [rad], negative where they
overlap. The method knows only its hull; a robot's package gives its real geometry."""


def exp_so3(omega: FloatArray) -> FloatArray:
    """``exp([ω]×)``, Rodrigues' formula (Eq. (12)) with the rotation vector ``ω`` [rad]."""
    angle = float(np.linalg.norm(omega))
    k = np.array([[0.0, -omega[2], omega[1]], [omega[2], 0.0, -omega[0]], [-omega[1], omega[0], 0.0]])
    if angle < 1e-12:
        result: FloatArray = np.eye(3) + k
        return result
    rotation: FloatArray = np.eye(3) + np.sin(angle) / angle * k + (1.0 - np.cos(angle)) / angle**2 * (k @ k)
    return rotation


@dataclass(frozen=True)
class ReachOutcome:
    """End of one kinematic reach: the object's final pose error and the fingers' state, and
    the smallest ``Γ`` the object's centre met (on the hull posed at the fingers of each
    step) while it was still outside the cage, farther than ``caged_distance`` from ``x*``
    (``Γ < 1``: the closing fingers' hull ran into the object on its way in), and the smallest
    distance between the real fingers and the object while it was still outside the cage
    (negative: the fingers closed on it before it was caged):
    of that overlap, the most that the closing added to what the open hand (the hand cage) has
    at the same object pose, ``min(0, d(q)) - min(0, d(q_cage))``, and the most the open hand
    had itself (the hull's coverage, which no ``Q_f`` changes) [m]."""

    position_error_m: float
    rotation_error_deg: float
    finger_error_rad: float
    final_region: Region
    time_s: float
    min_gamma_uncaged: float = float("inf")
    min_finger_clearance_uncaged_m: float = float("inf")
    closing_overlap_m: float = 0.0
    open_overlap_m: float = 0.0


def reach(
    ff: FingerFlow,
    object_position: FloatArray,
    object_rotation: FloatArray,
    duration: float = 6.0,
    dt: float = 1e-3,
    close_fingers: bool = False,
    finger_time_constant: float = 0.05,
    caged_distance: float | None = None,
    half_length: float = 0.0,
    finger_clearance: FingerClearance | None = None,
) -> ReachOutcome:
    """Run the loop from an object pose given in the initial hand frame ``{H}`` (the world).

    Args:
        close_fingers: fingers track the targets of the filtered closing ratio
            (:meth:`FingerFlow.closing_filter`; lag ``finger_time_constant`` [s], ``0``:
            exactly) instead of holding the hand cage.
        caged_distance: [m] how close to ``x*`` the object counts as caged (default ``r_o``).
        half_length: [m] the object as the capsule of radius ``r_o`` about the segment of
            half-length ``half_length`` along its axis (``z``) through its centre
            (:mod:`fingerflow.cage`); ``min_gamma_uncaged`` then also takes, every 5 ms, the
            ``Γ`` of the closing fingers' hull at the segment's points that the hand cage's
            hull leaves clear: what the closing, not the open hand, runs into.
        finger_clearance: the hand's real fingers against the object; taken every 5 ms
            while the object is outside the cage.
    """
    if finger_time_constant < 0.0 or not np.isfinite(finger_time_constant):
        raise ValueError(f"finger_time_constant must be a finite number >= 0, got {finger_time_constant!r}")
    caged = ff.params.object_radius if caged_distance is None else caged_distance
    follow = 1.0 if finger_time_constant == 0.0 else min(1.0, dt / finger_time_constant)
    min_gamma = min_clearance = np.inf
    closing_overlap = open_overlap = 0.0
    p = ff.params
    hand_r = np.eye(3)
    hand_p = np.zeros(3)
    obj_p = np.asarray(object_position, dtype=float)
    obj_r = np.asarray(object_rotation, dtype=float)
    q = p.hand_cage.copy()
    region = Region.CONE
    steps = round(duration / dt)
    every = max(1, round(0.005 / dt))
    cage = ff.hull(p.hand_cage) if half_length > 0.0 else None
    closing = ff.closing_filter(dt)  # the ε the fingers follow
    for step in range(steps):
        x = hand_r.T @ (obj_p - hand_p)
        out = ff.step(x, hand_r.T @ obj_r, q)
        region = out.region
        uncaged = float(np.linalg.norm(x - ff.attractor)) > caged
        axis = hand_r.T @ obj_r[:, 2]
        if uncaged:
            min_gamma = min(min_gamma, out.gamma)
            if cage is not None and step % every == 0:
                points = axis_points(x, axis, half_length, p.object_radius / 4.0)
                clear = cage.gamma(points) >= 1.0  # what the open hand leaves clear
                if clear.any():
                    min_gamma = min(min_gamma, float(ff.hull(q).gamma(points[clear]).min()))
        if finger_clearance is not None and step % every == 0 and uncaged:
            clearance = finger_clearance(x, axis, q)
            min_clearance = min(min_clearance, clearance)
            if clearance < 0.0:
                open_hand = min(0.0, finger_clearance(x, axis, p.hand_cage))
                closing_overlap = max(closing_overlap, open_hand - clearance)
                open_overlap = max(open_overlap, -open_hand)
        v, w = out.hand_twist[:3], out.hand_twist[3:]
        hand_p = hand_p + hand_r @ v * dt
        hand_r = hand_r @ exp_so3(w * dt)
        if close_fingers:
            epsilon = closing.update(out.closing)
            targets = out.finger_targets if epsilon == out.closing else ff.finger_targets(epsilon)
            q = q + (targets - q) * follow
    x = hand_r.T @ (obj_p - hand_p)
    rel = hand_r.T @ obj_r @ p.desired_rotation.T
    cos = np.clip(0.5 * (np.trace(rel) - 1.0), -1.0, 1.0)
    return ReachOutcome(
        position_error_m=float(np.linalg.norm(x - ff.attractor)),
        rotation_error_deg=float(np.rad2deg(np.arccos(cos))),
        finger_error_rad=float(np.abs(q - p.power_grasp).max()),
        final_region=region,
        time_s=steps * dt,
        min_gamma_uncaged=float(min_gamma),
        min_finger_clearance_uncaged_m=float(min_clearance),
        closing_overlap_m=float(closing_overlap),
        open_overlap_m=float(open_overlap),
    )


def random_rotation(rng: np.random.Generator) -> FloatArray:
    """A rotation drawn uniformly on SO(3) (from a uniform unit quaternion)."""
    w, x, y, z = rng.normal(size=4)
    n = np.sqrt(w * w + x * x + y * y + z * z)
    w, x, y, z = w / n, x / n, y / n, z / n
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )
