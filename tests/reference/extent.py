"""Version 0.3.0's extent, vectorised (the oracle of tests/test_kernel.py)."""

from __future__ import annotations

import math

import numpy as np

from fingerflow._checks import FloatArray
from fingerflow.extent import axis_offsets
from tests.reference.hull import HandHull, rows_of

# Sweeps of cyclic projection: two points in a crease settle within a few; each costs one dot
# product per point in the skin.
PROJECTION_PASSES = 8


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
        hull,
        centre[None],
        axis[None],
        half_length,
        np.asarray(flow)[None],
        skin,
        margin,
        spins=None if spin is None else np.asarray(spin, dtype=float)[None],
        compensated=compensated,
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
    spins: FloatArray | None = None,
    compensated: bool = True,
) -> tuple[FloatArray, FloatArray]:
    """:func:`extent_flow` for N objects: centres, axes, flows (N, 3); returns the corrected
    flows (N, 3) [m/s] and each object's smallest axis ``Γ`` (N,) (``inf`` without axis points).
    ``passes`` sweeps of cyclic projection over the points in the skin. ``spins`` (N, 3), the
    hand's angular velocity ``ω`` [rad/s] in ``{H}``, adds each point's drift ``d_j``
    (``-ω × (p_j - c)``, or ``-ω × p_j`` when ``v`` does not compensate the rotation)."""
    f = np.array(flows, dtype=float)
    n = len(f)
    axial = axis_offsets(half_length, hull.object_radius)
    if not axial.size:
        return f, np.full(n, math.inf)
    s = np.concatenate([[0.0], axial])  # the centre too: correcting for the ends must not push it in
    centre = np.asarray(centres, dtype=float)
    points = centre[:, None, :] + s[None, :, None] * np.asarray(axes, dtype=float)[:, None, :]
    mer, prof, near = hull.nearest(points.reshape(-1, 3))
    gammas = near.gamma.reshape(n, len(s))[:, 1:]
    distance = (near.gamma - 1.0) / np.maximum(near.slope, 1e-12)
    weight = np.clip((skin - distance) / max(skin - margin, 1e-12), 0.0, 1.0)
    active = np.flatnonzero(weight > 0.0)  # flat indices of (object, point) in the skin
    if active.size:
        row = active // len(s)
        normal = hull.surface_normal(rows_of(mer, active), rows_of(prof, active), rows_of(near, active))
        drift = np.zeros((len(active), 3))
        if spins is not None:
            lever = points.reshape(-1, 3)[active] - (centre[row] if compensated else 0.0)
            drift = -np.cross(np.asarray(spins, dtype=float)[row], lever)
        rows, group = np.unique(row, return_inverse=True)
        slot = active % len(s)  # each object's points, padded to (objects, points)
        normals = np.zeros((len(rows), len(s), 3))
        floors = np.full((len(rows), len(s)), -np.inf)
        normals[group, slot] = normal
        along = np.einsum("ij,ij->i", drift, normal)
        floors[group, slot] = (1.0 - weight[active]) * np.minimum(
            np.einsum("ij,ij->i", f[row], normal) + along, 0.0
        ) - along
        slots = np.unique(slot)

        def project(g: FloatArray, lowest: float = -np.inf) -> FloatArray:
            """Cyclic projection onto the half-spaces whose floor is above ``lowest``."""
            floor = np.where(floors > lowest, floors, -np.inf)
            for _ in range(passes):
                moved = False
                for j in slots:
                    short = np.minimum(np.einsum("ij,ij->i", g, normals[:, j]) - floor[:, j], 0.0)
                    if short.any():
                        g = g - short[:, None] * normals[:, j]
                        moved = True
                if not moved:
                    break
            return g

        speed = np.linalg.norm(f[rows], axis=1)
        g = project(f[rows].copy())
        norm = np.linalg.norm(g, axis=1)
        scale = np.where(norm > 0.0, speed / np.where(norm > 0.0, norm, 1.0), 1.0)
        # the rescaled flow back inside the half-spaces that ask for an outward motion (a
        # spin pushing a point in): there rescaling may undo the projection
        f[rows] = project(g * scale[:, None], lowest=0.0)
    return f, gammas.min(axis=1)
