"""Does the object fit the cage at ``x*``? The grasp pose's rule, as a check (ours).

The paper grasps with one fixed pose (Sec. 6.4, "a fixed grasp pose across all trials"): the
object's centre at ``x*`` and its orientation ``ᴴR_d`` (Eq. (20); Table D.9: ``R_x(π/2)``,
the object's axis along ``-x2``). Finger Flow sees the object as the circle of radius ``r_o``
about its centre in the centre's meridian plane (Assumption 1), so nothing in the method
checks that the rest of a long object fits the hand: a cylinder's ends reach into the
meridian planes of other fingers, and a grasp pose that puts an end into the thumb cannot be
reached without touching it. The rule, made checkable: the object, taken as the capsule of
radius ``r_o`` about the segment ``x* + s ᴴR_d e_3``, ``|s| ≤ L`` (``L = h/2 - r_o`` for a
cylinder of height ``h``), stays outside the hull (inflated by ``r_o``, Eq. (A.13)) posed at
every stage of the closing ``q_{f,r}(ε)`` (Eq. (32)), ``ε ∈ [0, 1]``. Its clearance

    c(R_d) = min_ε min_s Γ(x* + s R_d e_3; q_{f,r}(ε))                  (Γ of Eq. (B.15))

must be at least 1. :func:`choose_desired_rotation` applies it: the controller's own ``R_d``
if it passes, else the spin ``R_z(θ) R_d`` about the palm normal (the object stays parallel
to the palm, as in the paper's pose) with the largest clearance.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fingerflow._checks import FloatArray
from fingerflow.controller import FingerFlow
from fingerflow.fingers import finger_targets
from fingerflow.params import spun

STAGES = (0.0, 0.25, 0.5, 0.75, 1.0)  # closing stages ε at which the clearance is taken


def cylinder_half_length(height: float, radius: float) -> float:
    """``L = h/2 - r_o`` [m]: the half-length of the axis segment whose capsule of radius
    ``radius`` is as long as a cylinder of height ``height`` (0 for a squat one)."""
    return max(height / 2.0 - radius, 0.0)


def axis_points(centre: FloatArray, axis: FloatArray, half_length: float, spacing: float) -> FloatArray:
    """Points ``centre + s axis`` (N, 3) [m], ``s`` from ``-half_length`` to ``half_length``
    at most ``spacing`` [m] apart (the centre alone for ``half_length = 0``)."""
    if half_length <= 0.0:
        return np.asarray(centre, dtype=float)[None].copy()
    n = int(np.ceil(2.0 * half_length / spacing)) + 1
    s = np.linspace(-half_length, half_length, n)
    result: FloatArray = np.asarray(centre, dtype=float)[None] + s[:, None] * np.asarray(axis, dtype=float)[None]
    return result


@dataclass(frozen=True)
class CageFit:
    """The capsule's clearance at ``x*`` for one ``ᴴR_d``: ``min Γ`` over its axis at each
    closing stage, the smallest of them, and whether the rule holds (``≥ 1``)."""

    spin_deg: float
    per_stage: tuple[float, ...]

    @property
    def clearance(self) -> float:
        return min(self.per_stage)

    @property
    def passed(self) -> bool:
        return self.clearance >= 1.0


def cage_fit(ff: FingerFlow, rotation: FloatArray, half_length: float, spin_deg: float = 0.0) -> CageFit:
    """The clearance ``c(R)`` of the capsule of half-length ``half_length`` [m] held at ``x*``
    with orientation ``rotation`` (3, 3) in ``{H}``, at the closing stages :data:`STAGES`."""
    p = ff.params
    points = axis_points(ff.attractor, np.asarray(rotation)[:, 2], half_length, p.object_radius / 4.0)
    per_stage = tuple(float(ff.hull(finger_targets(e, p.hand_cage, p.power_grasp)).gamma(points).min()) for e in STAGES)
    return CageFit(spin_deg=spin_deg, per_stage=per_stage)


def choose_desired_rotation(ff: FingerFlow, half_length: float, step_deg: float = 5.0) -> tuple[FloatArray, CageFit]:
    """The rule's ``ᴴR_d``: the controller's own if its capsule fits the cage, else the spin
    about ``x3`` (in ``step_deg`` steps over a half turn: the capsule is symmetric) with the
    largest clearance. Returns the rotation and its :class:`CageFit`."""
    own = cage_fit(ff, ff.params.desired_rotation, half_length)
    if own.passed:
        return ff.params.desired_rotation, own
    fits = [
        cage_fit(ff, spun(ff.params.desired_rotation, theta), half_length, theta)
        for theta in np.arange(-90.0, 90.0, step_deg)
    ]
    best = max(fits, key=lambda fit: fit.clearance)
    return spun(ff.params.desired_rotation, best.spin_deg), best
