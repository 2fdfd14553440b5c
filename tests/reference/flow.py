"""Version 0.3.0's semi-tangent flow, vectorised (the oracle of tests/test_kernel.py)."""

from __future__ import annotations

import numpy as np

from fingerflow._checks import FloatArray
from fingerflow.flow import FlowField, FlowParams, Region
from fingerflow.hull import Nearest
from fingerflow.profile import Feature
from tests.reference.cone import cone_direction
from tests.reference.hull import HandHull, MeridianPoints, rows_of
from tests.reference.profile import Profile
from tests.reference.transition import transition
from tests.reference.virtual_ellipse import virtual_ellipse_normal


def _barrier_weight(gamma: FloatArray, slope: FloatArray, width: float) -> FloatArray:
    """1 on and inside the boundary, falling linearly to 0 at ``width`` [m] outside it.

    The distance to the boundary is taken to first order, ``(Γ - 1)/|∇Γ|``: Γ is no distance
    (along a short fingertip it grows fast), and a skin measured in Γ would be paper-thin there.
    """
    if width <= 0.0:
        return np.where(gamma <= 1.0, 1.0, 0.0)
    distance = (gamma - 1.0) / np.maximum(slope, 1e-12)
    result: FloatArray = np.clip(1.0 - distance / width, 0.0, 1.0)
    return result


def semi_tangent_flow(hull: HandHull, points: FloatArray, p: FlowParams) -> FlowField:
    """``f_t(x)`` of Eq. (18) at the rows of ``points`` (N, 3) [m], for a posed ``hull``."""
    n = len(points)
    velocity = np.zeros((n, 3))
    angle = np.zeros(n)
    gamma = np.empty(n)
    eta = np.empty(n)
    region = np.empty(n, dtype=np.int64)
    dorsal = points[:, 2] < 0.0
    for rows, law in ((np.flatnonzero(~dorsal), _palmar), (np.flatnonzero(dorsal), _dorsal)):
        if rows.size:
            subset = points[rows]
            mer, prof, near = hull.nearest(subset)
            e = transition(near.gamma, p.sigma1, p.gamma0, p.eta_form)
            v, a, r = law(hull, subset, mer, prof, near, e, p)
            velocity[rows], angle[rows], region[rows], gamma[rows], eta[rows] = v, a, r, near.gamma, e
    return FlowField(velocity=velocity, region=region, gamma=gamma, eta=eta, angle=angle)


Law = tuple[FloatArray, FloatArray, np.ndarray]


def _palmar(
    hull: HandHull,
    points: FloatArray,
    mer: MeridianPoints,
    prof: Profile,
    near: Nearest,
    eta: FloatArray,
    p: FlowParams,
) -> Law:
    """Eq. (5)-(8), (16)-(17) on the dynamic plane, with the blend β at ``s_1`` and the skin."""
    z1 = mer.rho
    dz = mer.x3 - p.attractor_height
    fx, fy = -p.a1 * z1, -p.a3 * dz
    d1x, d1y = cone_direction(prof, p.attractor_height)
    nx, ny = near.nx, near.ny
    if p.s1_continuity == "virtual_ellipse":
        vx, vy, in_tip = virtual_ellipse_normal(prof, z1, mer.x3, p.attractor_height, d1x, d1y, p.a1, p.a3)
        tip = (near.feature == Feature.TIP) & in_tip
        nx, ny = np.where(tip, vx, nx), np.where(tip, vy, ny)
    ex, ey = -ny, nx
    gamma_0 = np.arctan2(fx * ey - fy * ex, fx * ex + fy * ey)
    along = z1 * d1x + dz * d1y
    across = d1x * dz - d1y * z1
    in_cone = across >= 0.0
    d_s = np.where(along > 0.0, np.abs(across), np.hypot(z1, dz))
    d_h = prof.half_width * np.maximum(np.sqrt(np.maximum(near.gamma, 0.0)) - 1.0, 0.0)
    denominator = d_s + p.s1_blend * d_h
    beta = np.where(denominator > 0.0, d_s / np.where(denominator > 0.0, denominator, 1.0), 1.0)
    if p.s1_continuity == "virtual_ellipse":
        beta = np.ones_like(beta)
    angle = np.where(in_cone, 0.0, eta * beta * gamma_0)
    c, s = np.cos(angle), np.sin(angle)
    vz1 = c * fx - s * fy
    vz2 = s * fx + c * fy
    inward = (
        np.minimum(vz1 * near.nx + vz2 * near.ny, 0.0) * _barrier_weight(near.gamma, near.slope, p.barrier) * ~in_cone
    )
    vz1 = vz1 - inward * near.nx
    vz2 = vz2 - inward * near.ny
    inside = (near.gamma < 1.0) & ~in_cone  # the cone is hull-free by construction
    keep = ~inside | (p.inside == "slide")
    velocity = np.stack([vz1 * np.cos(mer.alpha) * keep, vz1 * np.sin(mer.alpha) * keep, vz2 * keep], axis=1)
    region = np.where(in_cone, Region.CONE, np.where(inside, Region.INSIDE, Region.PALMAR))
    return velocity, angle, region


def _dorsal(
    hull: HandHull,
    points: FloatArray,
    mer: MeridianPoints,
    prof: Profile,
    near: Nearest,
    eta: FloatArray,
    p: FlowParams,
) -> Law:
    """Eq. (9)-(13) on the static plane ``x1 x3``, with the hull's 3-D normal off the plane."""
    n3 = hull.surface_normal(mer, prof, near)
    n3x, n3y, n3z = n3[:, 0], n3[:, 1], n3[:, 2]
    ns = np.hypot(n3x, n3z)
    flat = ns < 1e-12
    nsafe = np.where(flat, 1.0, ns)
    esx = np.where(flat, 1.0, -n3z / nsafe)
    esz = np.where(flat, 0.0, n3x / nsafe)
    gx, gz = -p.a1 * points[:, 0], -p.a3 * (mer.x3 - p.attractor_height)
    angle = eta * np.arctan2(gx * esz - gz * esx, gx * esx + gz * esz)
    c, s = np.cos(angle), np.sin(angle)
    v1 = c * gx - s * gz
    v3 = s * gx + c * gz
    v2 = -p.a1 * points[:, 1]
    weight = np.minimum(1.0, 1.0 / np.maximum(near.gamma, 1e-12)) ** 2
    normal = n3y * v2 * weight
    v1, v2, v3 = v1 - normal * n3x, v2 - normal * n3y, v3 - normal * n3z
    # the skin of the nearest primitive A
    inward = np.minimum(v1 * n3x + v2 * n3y + v3 * n3z, 0.0) * _barrier_weight(near.gamma, near.slope, p.barrier)
    v1, v2, v3 = v1 - inward * n3x, v2 - inward * n3y, v3 - inward * n3z
    # and of the runner-up B: moving in α, the object can meet a primitive that sweeps in
    # faster than the nearest (a fingertip growing between knots). The correction runs along
    # B's normal projected onto A's tangent plane, so the flow stays tangent to A.
    assert near.second is not None
    weight_b = _barrier_weight(near.second.gamma, near.second.slope, p.barrier)
    rows = np.flatnonzero(weight_b > 0.0)
    if rows.size:
        m3 = hull.surface_normal(rows_of(mer, rows), rows_of(prof, rows), rows_of(near.second, rows))
        mx, my, mz = m3[:, 0], m3[:, 1], m3[:, 2]
        ax, ay, az = n3x[rows], n3y[rows], n3z[rows]
        b1, b2, b3 = v1[rows], v2[rows], v3[rows]
        cos_ab = mx * ax + my * ay + mz * az
        room = 1.0 - cos_ab * cos_ab
        inward = np.minimum(b1 * mx + b2 * my + b3 * mz, 0.0) * weight_b[rows]
        push = np.where(room > 1e-3, inward / np.maximum(room, 1e-3), 0.0)
        v1[rows] = b1 - push * (mx - cos_ab * ax)
        v2[rows] = b2 - push * (my - cos_ab * ay)
        v3[rows] = b3 - push * (mz - cos_ab * az)
    outside = near.gamma >= 1.0
    keep = outside | (p.inside == "slide")
    velocity = np.stack([v1 * keep, v2 * keep, v3 * keep], axis=1)
    region = np.where(outside, Region.DORSAL, Region.INSIDE)
    return velocity, angle, region
