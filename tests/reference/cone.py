"""Version 0.3.0's cone, vectorised (the oracle of tests/test_kernel.py)."""

from __future__ import annotations

import numpy as np

from fingerflow._checks import FloatArray
from tests.reference.profile import Profile


def cone_direction(profile: Profile, z_star: float) -> tuple[FloatArray, FloatArray]:
    """Direction ``d_1`` of the tangent line ``s_1`` from the attractor ``z* = (0, z_star)``.

    ``s_1`` is the vertical line through ``z*`` rotated clockwise until it first touches the
    hull (Sec. 4.2.1, App. B.2): the smallest clockwise angle ``β`` from ``+z2`` at which a ray
    from ``z*`` touches a joint disc or the tip ellipse (Eq. (B.7)-(B.10) for the ellipse).
    The slabs lie in the convex hull of the discs and the ellipse, so they never touch first.
    ``β`` is bounded to ``[0, π/2]`` so that the cone ``R_0`` (A.16) is convex and invariant
    (App. C.1 needs a slope ``k > 0``). Returns ``(d1x, d1y) = (sin β, cos β)``.
    """
    w = profile.half_width
    n = profile.px.shape[0]
    beta = np.full(n, np.pi)
    for j in range(3):
        vx = profile.px[:, j]
        vy = profile.py[:, j] - z_star
        dist = np.hypot(vx, vy)
        centre = np.arctan2(vx, vy)
        half = np.arcsin(np.clip(w / np.maximum(dist, 1e-300), 0.0, 1.0))
        beta = np.minimum(beta, _first_touch(centre - half, centre + half, dist <= w))

    # tip ellipse: tangent points from z* in the frame where the ellipse is the unit circle
    lx = profile.ux[:, 2]
    ly = profile.uy[:, 2]
    rx = -profile.tip_x
    ry = z_star - profile.tip_y
    ua = (rx * lx + ry * ly) / profile.tip_a
    ub = (rx * ly - ry * lx) / w
    r2 = ua * ua + ub * ub
    inside = r2 <= 1.0
    r2s = np.where(inside, 2.0, r2)
    root = np.sqrt(r2s - 1.0)
    betas = []
    for sign in (1.0, -1.0):
        ta = (ua - sign * root * ub) / r2s
        tb = (ub + sign * root * ua) / r2s
        # back to z: p_c3 + a*ta*l + w*tb*nu, nu = (ly, -lx)
        tx = profile.tip_x + profile.tip_a * ta * lx + w * tb * ly
        ty = profile.tip_y + profile.tip_a * ta * ly - w * tb * lx
        betas.append(np.arctan2(tx, ty - z_star))
    low = np.minimum(betas[0], betas[1])
    high = np.maximum(betas[0], betas[1])
    beta = np.minimum(beta, _first_touch(low, high, inside))
    beta = np.clip(beta, 0.0, 0.5 * np.pi)
    return np.sin(beta), np.cos(beta)


def _first_touch(low: FloatArray, high: FloatArray, contains: np.ndarray) -> FloatArray:
    """Clockwise angle from ``+z2`` at which a ray first meets a shape seen in ``[low, high]``."""
    straddles = (low <= 0.0) & (high >= 0.0)
    result = np.where(low > 0.0, low, np.pi)
    return np.where(contains | straddles, 0.0, result)


def tangent_point(profile: Profile, z_star: float) -> tuple[FloatArray, FloatArray, np.ndarray]:
    """The point ``p_t`` where ``s_1`` touches the hull (App. B.2, Eq. (B.11)), per row.

    ``s_1`` leaves the attractor along :func:`cone_direction`; ``p_t`` is the foot of the
    perpendicular onto it from the centre of the primitive it is tangent to (a joint disc, or
    the fingertip ellipse in coordinates where it is the unit circle), the nearest to ``z*``
    if several touch. Where ``β`` was bounded and ``s_1`` touches nothing, ``touches`` is false
    and ``p_t`` is NaN. Returns ``(p_tx, p_ty, touches)``.
    """
    w = profile.half_width
    d1x, d1y = cone_direction(profile, z_star)
    n = d1x.shape[0]
    best = np.full(n, np.inf)
    ptx = np.full(n, np.nan)
    pty = np.full(n, np.nan)
    for j in range(3):
        cx, cy = profile.px[:, j], profile.py[:, j] - z_star
        along = cx * d1x + cy * d1y
        gap = np.abs(cx * d1y - cy * d1x) - w
        hit = (np.abs(gap) < 1e-9) & (along > 0.0) & (along < best)
        best = np.where(hit, along, best)
        ptx = np.where(hit, along * d1x, ptx)
        pty = np.where(hit, z_star + along * d1y, pty)
    lx, ly = profile.ux[:, 2], profile.uy[:, 2]
    a = profile.tip_a
    sa = (-profile.tip_x * lx + (z_star - profile.tip_y) * ly) / a
    sb = (-profile.tip_x * ly - (z_star - profile.tip_y) * lx) / w
    da, db = (d1x * lx + d1y * ly) / a, (d1x * ly - d1y * lx) / w
    dd = np.hypot(da, db)
    t = -(sa * da + sb * db) / (dd * dd)  # parameter of the foot along s_1 (in z units)
    reach = np.hypot(sa + t * da, sb + t * db)
    hit = (np.abs(reach - 1.0) < 1e-9) & (t > 0.0) & (t < best)
    ptx = np.where(hit, t * d1x, ptx)
    pty = np.where(hit, z_star + t * d1y, pty)
    return ptx, pty, np.isfinite(ptx)
