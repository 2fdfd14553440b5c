"""The object's extent along its axis: a capsule instead of the centre's circle (Sec. 7, ours;
computed by :func:`fingerflow.kernel.extent_flow`).

Finger Flow sees the object as the circle of radius ``r_o`` about its centre in the centre's
meridian plane (Assumption 1); a long cylinder's body reaches into the meridian planes of
other fingers, which the flow never looks at. The paper's outlook takes "the plane through the
object's point closest to the hull" instead. Ours, for a cylinder or capsule of radius ``r_o``
about the segment ``c + s a``, ``|s| ≤ L`` (``a`` the object's axis in ``{H}``):

1. the axis points ``p_j`` (at most ``r_o / 2`` apart) farther than ``r_o`` from the centre
   (the centre's own circle is the paper's flow's) and their ``Γ_j`` on the hull inflated by
   ``r_o`` (Eq. (A.13)); to first order each lies ``d_j = (Γ_j - 1)/|∇Γ_j|`` outside the boundary;
2. every point within a skin of width ``b`` (``r_o``) of the boundary, the centre ``p_0 = c``
   among them (the correction for the ends must not push it in), keeps the inward part
   of its velocity ``u_j = f + e_j`` along the hull's outward normal ``n_j`` at ``p_j`` only
   in proportion ``1 - w_j``, ``w_j = clip((b - d_j) / (b - δ), 0, 1)``, none of it within the
   margin ``δ`` (the flow's ``barrier``, 1 mm) of the boundary:

       f = argmin |f - f_t(c)|  subject to  n_j·(f + e_j) ≥ (1 - w_j) min(0, n_j·(f_t(c) + e_j))

   for every ``j``, solved by cyclic projection onto the half-spaces (exact for one active
   point without spin, where it is ``f_t - w min(0, f_t·n) n``); ``f`` is then rescaled to the
   speed of ``f_t(c)``, so the object slides along the hull instead of slowing down, and
   projected once more onto the half-spaces with a floor above 0 (a spin pushing a point in,
   which the rescaling could undo). On the boundary (``Γ_j = 1``) no
   point of the axis moves into the hull (O2 for the capsule, checked by ``fingerflow
   verify`` with ``object_extent: capsule``). All points at once, not only the one of
   smallest ``Γ``: where two neighbours lie in a crease of the hull, holding one out alone
   lets the flow push the other in (a sweep start of the capsule cell went to ``Γ = 0.0004``
   so, the two points taking turns as the critical one every 6 ms).

The object moves rigidly in ``{H}``: its centre by ``f`` (the hand's ``v = -f - ω × x``,
Eq. (19) with the rotation compensated), an axis point by ``f + e_j``, ``e_j = -ω × (p_j - c)``
with the hand's ``ω`` of Eq. (20) (``e_j = 0`` where no spin is given, as in ``verify``, which
holds the object at ``ᴴR_d``). The rotation swings the ends: in closed loop a bottle's end
10 cm out moved 8 cm/s at the first touch while the centre came in at 10-40 cm/s. Where the
centre is the closest point, or the axis is far from the hull, the flow is the paper's.
"""

from __future__ import annotations

import math

import numpy as np

from fingerflow import kernel
from fingerflow._checks import FloatArray
from fingerflow.hull import HandHull
from fingerflow.kernel import PROJECTION_PASSES


def axis_offsets(half_length: float, radius: float) -> FloatArray:
    """Offsets ``s`` [m] along the axis of the points farther than ``radius`` from the centre,
    at most ``radius / 2`` apart, on both sides; none if ``half_length <= radius``."""
    if half_length <= radius or radius <= 0.0:
        return np.zeros(0)
    n = math.ceil((half_length - radius) / (radius / 2.0))
    s = np.linspace(radius, half_length, n + 1)
    result: FloatArray = np.concatenate([-s[::-1], s])
    return result


def extent_flow(
    hull: HandHull,
    centre: FloatArray,
    axis: FloatArray,
    half_length: float,
    flow: FloatArray,
    skin: float,
    margin: float,
    spin: FloatArray | None = None,
    compensated: bool = True,
) -> tuple[FloatArray, float]:
    """The centre's flow ``flow`` (3,) [m/s] corrected at the capsule's axis points in the skin
    ``b`` (margin ``δ``) [m], the hand turning at ``spin`` (3,) [rad/s]; returns it and the
    axis' smallest ``Γ`` (``inf`` without axis points)."""
    corrected, gamma = extent_flow_batch(
        hull, np.asarray(centre)[None], np.asarray(axis)[None], half_length, np.asarray(flow)[None], skin, margin,
        spins=None if spin is None else np.asarray(spin, dtype=float)[None], compensated=compensated,
    )  # fmt: skip
    return corrected[0], float(gamma[0])


def extent_flow_batch(
    hull: HandHull,
    centres: FloatArray,
    axes: FloatArray,
    half_length: float,
    flows: FloatArray,
    skin: float,
    margin: float,
    passes: int = PROJECTION_PASSES,
    spins: FloatArray | None = None,
    compensated: bool = True,
) -> tuple[FloatArray, FloatArray]:
    """:func:`extent_flow` for N objects: centres, axes, flows (N, 3); returns the corrected
    flows (N, 3) [m/s] and each object's smallest axis ``Γ`` (N,) (``inf`` without axis points).
    ``passes`` sweeps of cyclic projection over the points in the skin. ``spins`` (N, 3), the
    hand's angular velocity ``ω`` [rad/s] in ``{H}``, adds each point's drift ``d_j``
    (``-ω × (p_j - c)``, or ``-ω × p_j`` when ``v`` does not compensate the rotation)."""
    c = np.ascontiguousarray(centres, dtype=np.float64)
    rows = len(c)
    spin = np.zeros((rows, 3)) if spins is None else np.ascontiguousarray(spins, dtype=np.float64)
    return kernel.extent_batch(
        hull.posed, c, np.ascontiguousarray(axes, dtype=np.float64), axis_offsets(half_length, hull.object_radius),
        np.ascontiguousarray(flows, dtype=np.float64), float(skin), float(margin), spin, bool(compensated), int(passes),
    )  # fmt: skip
