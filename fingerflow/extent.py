"""The object's extent along its axis: a capsule instead of the centre's circle (Sec. 7, ours).

Finger Flow sees the object as the circle of radius ``r_o`` about its centre in the centre's
meridian plane (Assumption 1); a long cylinder's body reaches into the meridian planes of
other fingers, which the flow never looks at. The paper's outlook takes "the plane through the
object's point closest to the hull" instead. Ours, for a cylinder or capsule of radius ``r_o``
about the segment ``c + s a``, ``|s| ≤ L`` (``a`` the object's axis in ``{H}``):

1. the axis points ``p_j`` (at most ``r_o / 2`` apart) and their ``Γ_j`` on the hull inflated
   by ``r_o`` (Eq. (A.13)); the critical point ``k`` is the one of smallest ``Γ`` among those
   farther than ``r_o`` from the centre (the centre's own circle is the paper's flow's);
2. within a skin of width ``b`` (``r_o``) outside the hull at ``p_k`` (its distance to the
   boundary, to first order ``d_k = (Γ_k - 1)/|∇Γ|``), the inward part of the centre's flow
   ``f_t(c)`` along the hull's outward normal ``n_k`` at ``p_k`` is removed, fully within the
   margin ``δ`` (the flow's ``barrier``, 1 mm) of the boundary:

       f = f_t(c) - w_k min(0, f_t(c)·n_k) n_k,   w_k = clip((b - d_k) / (b - δ), 0, 1)

   and ``f`` is rescaled to the speed of ``f_t(c)``, so the object slides along the hull at
   ``p_k`` instead of slowing down. On the boundary (``Γ_k = 1``) the critical point does not
   move into the hull: no point of the axis penetrates (O2 for the capsule, checked by
   ``fingerflow verify --object-half-length``).

The object translates rigidly in ``{H}`` under the flow, so the velocity of ``p_k`` is the
centre's. Where the centre is the closest point, or the axis is far from the hull, the flow
is the paper's.
"""

from __future__ import annotations

import math

import numpy as np

from fingerflow._checks import FloatArray
from fingerflow.hull import HandHull, rows_of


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
) -> tuple[FloatArray, float]:
    """The centre's flow ``flow`` (3,) [m/s] corrected at the capsule's critical point (skin
    ``b`` and margin ``δ`` [m]); returns it and that point's ``Γ`` (``inf`` without axis points)."""
    corrected, gamma = extent_flow_batch(
        hull, centre[None], axis[None], half_length, np.asarray(flow)[None], skin, margin
    )
    return corrected[0], float(gamma[0])


def extent_flow_batch(
    hull: HandHull,
    centres: FloatArray,
    axes: FloatArray,
    half_length: float,
    flows: FloatArray,
    skin: float,
    margin: float,
) -> tuple[FloatArray, FloatArray]:
    """:func:`extent_flow` for N objects: centres, axes, flows (N, 3); returns the corrected
    flows (N, 3) [m/s] and each critical point's ``Γ`` (N,) (``inf`` without axis points)."""
    f = np.array(flows, dtype=float)
    n = len(f)
    s = axis_offsets(half_length, hull.object_radius)
    if not s.size:
        return f, np.full(n, math.inf)
    points = np.asarray(centres, dtype=float)[:, None, :] + s[None, :, None] * np.asarray(axes, dtype=float)[:, None, :]
    mer, prof, near = hull.nearest(points.reshape(-1, 3))
    gammas = near.gamma.reshape(n, len(s))
    k = np.argmin(gammas, axis=1)
    flat = np.arange(n) * len(s) + k
    gamma = gammas[np.arange(n), k]
    distance = (gamma - 1.0) / np.maximum(near.slope[flat], 1e-12)
    width = max(skin - margin, 1e-12)
    weight = np.clip((skin - distance) / width, 0.0, 1.0)
    rows = np.flatnonzero(weight > 0.0)
    if rows.size:
        chosen = flat[rows]
        normal = hull.surface_normal(rows_of(mer, chosen), rows_of(prof, chosen), rows_of(near, chosen))
        g = f[rows]
        speed = np.linalg.norm(g, axis=1)
        inward = np.minimum(np.einsum("ij,ij->i", g, normal), 0.0)
        corrected = g - (weight[rows] * inward)[:, None] * normal
        norm = np.linalg.norm(corrected, axis=1)
        scale = np.where(norm > 0.0, speed / np.where(norm > 0.0, norm, 1.0), 1.0)
        f[rows] = corrected * scale[:, None]
    return f, gamma
