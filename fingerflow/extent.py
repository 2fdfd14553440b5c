"""The object's extent along its axis: a capsule instead of the centre's circle (Sec. 7, ours).

Finger Flow sees the object as the circle of radius ``r_o`` about its centre in the centre's
meridian plane (Assumption 1); a long cylinder's body reaches into the meridian planes of
other fingers, which the flow never looks at. The paper's outlook takes "the plane through the
object's point closest to the hull" instead. Ours, for a cylinder or capsule of radius ``r_o``
about the segment ``c + s a``, ``|s| ≤ L`` (``a`` the object's axis in ``{H}``):

1. the axis points ``p_j`` (at most ``r_o / 2`` apart) farther than ``r_o`` from the centre
   (the centre's own circle is the paper's flow's) and their ``Γ_j`` on the hull inflated by
   ``r_o`` (Eq. (A.13)); to first order each lies ``d_j = (Γ_j - 1)/|∇Γ_j|`` outside the boundary;
2. every point within a skin of width ``b`` (``r_o``) of the boundary keeps the inward part
   of the flow along the hull's outward normal ``n_j`` at ``p_j`` only in proportion
   ``1 - w_j``, ``w_j = clip((b - d_j) / (b - δ), 0, 1)``, none of it within the margin ``δ``
   (the flow's ``barrier``, 1 mm) of the boundary:

       f = argmin |f - f_t(c)|  subject to  n_j·f ≥ (1 - w_j) min(0, f_t(c)·n_j)  for every j,

   solved by cyclic projection onto the half-spaces (exact for one active point, where it is
   ``f_t - w min(0, f_t·n) n``); ``f`` is then rescaled to the speed of ``f_t(c)``, so the
   object slides along the hull instead of slowing down. On the boundary (``Γ_j = 1``) no
   point of the axis moves into the hull (O2 for the capsule, checked by ``fingerflow
   verify`` with ``object_extent: capsule``). All points at once, not only the one of
   smallest ``Γ``: where two neighbours lie in a crease of the hull, holding one out alone
   lets the flow push the other in (a sweep start of the capsule cell went to ``Γ = 0.0004``
   so, the two points taking turns as the critical one every 6 ms).

The object translates rigidly in ``{H}`` under the flow, so the velocity of ``p_k`` is the
centre's. Where the centre is the closest point, or the axis is far from the hull, the flow
is the paper's.
"""

from __future__ import annotations

import math

import numpy as np

from fingerflow._checks import FloatArray
from fingerflow.hull import HandHull, rows_of

# Sweeps of cyclic projection: two points in a crease settle within a few; each costs one dot
# product per point in the skin.
PROJECTION_PASSES = 8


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
    """The centre's flow ``flow`` (3,) [m/s] corrected at the capsule's axis points in the skin
    ``b`` (margin ``δ``) [m]; returns it and the axis' smallest ``Γ`` (``inf`` without axis points)."""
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
    passes: int = PROJECTION_PASSES,
) -> tuple[FloatArray, FloatArray]:
    """:func:`extent_flow` for N objects: centres, axes, flows (N, 3); returns the corrected
    flows (N, 3) [m/s] and each object's smallest axis ``Γ`` (N,) (``inf`` without axis points).
    ``passes`` sweeps of cyclic projection over the points in the skin."""
    f = np.array(flows, dtype=float)
    n = len(f)
    s = axis_offsets(half_length, hull.object_radius)
    if not s.size:
        return f, np.full(n, math.inf)
    points = np.asarray(centres, dtype=float)[:, None, :] + s[None, :, None] * np.asarray(axes, dtype=float)[:, None, :]
    mer, prof, near = hull.nearest(points.reshape(-1, 3))
    gammas = near.gamma.reshape(n, len(s))
    distance = (near.gamma - 1.0) / np.maximum(near.slope, 1e-12)
    weight = np.clip((skin - distance) / max(skin - margin, 1e-12), 0.0, 1.0)
    active = np.flatnonzero(weight > 0.0)  # flat indices of (object, point) in the skin
    if active.size:
        row = active // len(s)
        normal = hull.surface_normal(rows_of(mer, active), rows_of(prof, active), rows_of(near, active))
        rows, group = np.unique(row, return_inverse=True)
        slot = active % len(s)  # each object's points, padded to (objects, points)
        normals = np.zeros((len(rows), len(s), 3))
        floors = np.full((len(rows), len(s)), -np.inf)
        normals[group, slot] = normal
        floors[group, slot] = (1.0 - weight[active]) * np.minimum(np.einsum("ij,ij->i", f[row], normal), 0.0)
        g = f[rows]
        speed = np.linalg.norm(g, axis=1)
        for _ in range(passes):
            moved = False
            for j in np.unique(slot):
                short = np.minimum(np.einsum("ij,ij->i", g, normals[:, j]) - floors[:, j], 0.0)
                if short.any():
                    g -= short[:, None] * normals[:, j]
                    moved = True
            if not moved:
                break
        norm = np.linalg.norm(g, axis=1)
        scale = np.where(norm > 0.0, speed / np.where(norm > 0.0, norm, 1.0), 1.0)
        f[rows] = g * scale[:, None]
    return f, gammas.min(axis=1)
