"""The hull's generatrix on a half-plane: a planar kinematic tree of primitive shapes.

On the half-plane at angle ``α`` the planar coordinates are ``z = (z1, z2)`` with ``z1``
the distance from the hand axis and ``z2 = x3`` (Eq. (14)). The tree (App. A.3, Fig. A.32)
is a palm segment from ``(0, h)`` to the static point ``p_0 = (r_p, h)``, then three links
at the estimated joint angles ``q̂_j`` (Eq. (A.10)):

    p_j = p_0 + Σ_{i≤j} a_i [cos θ_i, sin θ_i],   θ_i = Σ_{k≤i} q̂_k,
    a_1 = l̂_1, a_2 = l̂_2, a_3 = ½(m + 1) l̂_3                        (A.12)

thickened to the half-width ``w = ½ m l_{w,0}`` (Eq. (A.13)-(A.14)), with a sector (disc) at
each joint and the fingertip ellipse of Eq. (A.15), semi-axes ``½ m l̂_3`` and ``w``, centred at
``p_{c,3} = ½ (p_2 + p_3)`` (A.11). The solid is the union of eight primitives:

    palm slab, disc p_0, link-1 slab, disc p_1, link-2 slab, disc p_2,
    link-3 slab (p_2 to p_{c,3}), tip ellipse (beyond p_{c,3})

Each primitive ``i`` has the metric of Eq. (B.15): ``Γ_i = (d_i / w)²`` for slabs (``d_i`` the
distance to the link line) and discs (distance to the joint), ``(z - p_{c,3})ᵀ Q_t (z - p_{c,3})``
for the tip. ``Γ = min_i Γ_i`` is 1 on the boundary, below 1 inside. Every function here
is vectorised: one profile and one point per row.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum

import numpy as np

from fingerflow._checks import FloatArray
from fingerflow.hull_params import HullParams

TWO_PI = 2.0 * np.pi
# Neighbouring primitives agree on their shared perpendicular (same Γ, same normal); letting
# them overlap by a rounding error keeps points exactly on it from falling between both.
_OVERLAP = 1e-9


class Feature(IntEnum):
    """The primitive nearest to a point, by the metric Γ (diagnostics and tests)."""

    PALM = 0
    JOINT_0 = 1
    LINK_1 = 2
    JOINT_1 = 3
    LINK_2 = 4
    JOINT_2 = 5
    LINK_3 = 6
    TIP = 7


def knot_joints(params: HullParams, q_fingers: FloatArray) -> FloatArray:
    """Estimated joints at each knot, ``q̂^k = q[joints] + offsets`` (K, 3), bounded to
    ``[q_min, q_max]`` (App. A.2; the offsets are ours, zero for the paper's hand)."""
    values = np.full((len(params.knots), 3), params.joint_min)
    for k, knot in enumerate(params.knots):
        if knot.joints is not None:
            values[k] = q_fingers[list(knot.joints)] + np.asarray(knot.offsets)
    bounded: FloatArray = np.clip(values, params.joint_min, params.joint_max)
    return bounded


def _interval(alpha: FloatArray, knot_alpha: FloatArray) -> tuple[np.ndarray, np.ndarray, FloatArray, FloatArray]:
    """Knot interval of each angle: ``(k, k + 1 mod K, t, α_{k+1} - α_k)``, the last one wrapping."""
    a = np.mod(alpha, TWO_PI)
    a = np.where(a < knot_alpha[0], a + TWO_PI, a)
    ext = np.append(knot_alpha, knot_alpha[0] + TWO_PI)
    k = np.clip(np.searchsorted(ext, a, side="right") - 1, 0, len(knot_alpha) - 1)
    span = ext[k + 1] - ext[k]
    return k, (k + 1) % len(knot_alpha), (a - ext[k]) / span, span


def interpolate(alpha: FloatArray, knot_alpha: FloatArray, knot_values: FloatArray) -> FloatArray:
    """Cubic Hermite interpolation in ``α`` with zero end slopes, Eq. (A.8)-(A.9) as docs/errata.md reads them.

    ``v(α) = v_k + (v_{k+1} - v_k)(3t² - 2t³)``, ``t = (α - α_k)/(α_{k+1} - α_k)``; the last
    interval wraps to ``α_0 + 2π``. Args: ``alpha`` (N,) [rad], ``knot_alpha`` (K,),
    ``knot_values`` (K, C). Returns (N, C).
    """
    k, nxt, t, _ = _interval(alpha, knot_alpha)
    h = (t * t * (3.0 - 2.0 * t))[:, None]
    result: FloatArray = np.asarray(knot_values[k] + (knot_values[nxt] - knot_values[k]) * h, dtype=np.float64)
    return result


@dataclass(frozen=True)
class Profile:
    """Posed planar trees, one per row (all arrays (N,) unless noted).

    Attributes:
        half_width: ``w = ½ m l_{w,0}`` [m] (scalar).
        palm_radius, palm_height: ``p_0 = (palm_radius, palm_height)`` [m] (scalars).
        joints: ``q̂`` (N, 3) [rad]; lengths: ``l̂`` (N, 3) [m].
        px, py: joint positions ``p_0, p_1, p_2`` (N, 3) [m].
        ux, uy: unit directions of links 1..3 (N, 3).
        link: lengths of the link-1, link-2 and link-3 slabs (N, 3) [m].
        tip_x, tip_y: centre ``p_{c,3}`` of the tip ellipse [m]; tip_a: its semi-axis along
            link 3, ``½ m l̂_3`` [m] (the other semi-axis is ``w``).
    """

    half_width: float
    palm_radius: float
    palm_height: float
    joints: FloatArray
    lengths: FloatArray
    px: FloatArray
    py: FloatArray
    ux: FloatArray
    uy: FloatArray
    link: FloatArray
    tip_x: FloatArray
    tip_y: FloatArray
    tip_a: FloatArray


def inflation_factor(params: HullParams, object_radius: float) -> float:
    """``m`` of Eq. (A.13), generalised: ``m = (l_{w,0} + 2 κ r_o) / l_{w,0}`` (κ = ½ is the paper's)."""
    return (params.thickness + 2.0 * params.inflation * object_radius) / params.thickness


def build_profile(params: HullParams, m: float, joints: FloatArray, lengths: FloatArray) -> Profile:
    """Forward kinematics of the planar tree, Eq. (A.10)-(A.15), for (N, 3) joints and lengths."""
    theta = np.cumsum(joints, axis=1)
    ux, uy = np.cos(theta), np.sin(theta)
    a = lengths.copy()
    a[:, 2] *= 0.5 * (m + 1.0)
    px = np.empty_like(a)
    py = np.empty_like(a)
    px[:, 0] = params.palm_radius
    py[:, 0] = params.palm_height
    px[:, 1] = px[:, 0] + a[:, 0] * ux[:, 0]
    py[:, 1] = py[:, 0] + a[:, 0] * uy[:, 0]
    px[:, 2] = px[:, 1] + a[:, 1] * ux[:, 1]
    py[:, 2] = py[:, 1] + a[:, 1] * uy[:, 1]
    link = np.stack([a[:, 0], a[:, 1], 0.5 * a[:, 2]], axis=1)
    return Profile(
        half_width=0.5 * m * params.thickness,
        palm_radius=params.palm_radius,
        palm_height=params.palm_height,
        joints=joints,
        lengths=lengths,
        px=px,
        py=py,
        ux=ux,
        uy=uy,
        link=link,
        tip_x=px[:, 2] + link[:, 2] * ux[:, 2],
        tip_y=py[:, 2] + link[:, 2] * uy[:, 2],
        tip_a=0.5 * m * lengths[:, 2],
    )


@dataclass(frozen=True)
class Nearest:
    """Metric, outward normal and slope ``|∇_z Γ|`` [1/m] of the nearest primitive (arrays (N,)),
    and the same for the runner-up in ``second`` (whose own ``second`` is None)."""

    gamma: FloatArray
    nx: FloatArray
    ny: FloatArray
    slope: FloatArray
    feature: np.ndarray
    second: Nearest | None = None


def nearest(profile: Profile, zx: FloatArray, zy: FloatArray) -> Nearest:
    """``Γ(z)`` of Eq. (B.15) and the outward normal of Eq. (B.2)-(B.5) at the nearest primitive.

    The normal of a slab is ``±R(-π/2) l`` (Eq. (B.3)), of a disc the radial direction
    (Eq. (B.4), centred at the joint), of the tip ``Q_t (z - p_{c,3})`` normalised (Eq. (B.5)).
    """
    w = profile.half_width
    inv_w2 = 1.0 / (w * w)
    n = zx.shape[0]
    gam = np.empty((8, n))
    slope = np.empty((8, n))
    nx = np.empty((8, n))
    ny = np.empty((8, n))

    # palm slab from (0, h) to p_0, direction +z1: outward normal of the back is -z2
    d = profile.palm_height - zy
    gam[0] = np.where(zx <= profile.palm_radius * (1.0 + _OVERLAP), d * d * inv_w2, np.inf)
    slope[0] = 2.0 * np.abs(d) * inv_w2
    side = np.where(d >= 0.0, 1.0, -1.0)
    nx[0] = 0.0
    ny[0] = -side

    for j in range(3):
        # disc at joint p_j
        rx = zx - profile.px[:, j]
        ry = zy - profile.py[:, j]
        r2 = rx * rx + ry * ry
        r = np.sqrt(r2)
        safe = np.where(r > 0.0, r, 1.0)
        col = 2 * j + 1
        gam[col] = r2 * inv_w2
        slope[col] = 2.0 * r * inv_w2
        nx[col] = np.where(r > 0.0, rx / safe, 0.0)
        ny[col] = np.where(r > 0.0, ry / safe, -1.0)
        # slab of link j+1 from p_j; outward normal of the back R(-π/2) l = (l_y, -l_x)
        lx = profile.ux[:, j]
        ly = profile.uy[:, j]
        t = (rx * lx + ry * ly) / profile.link[:, j]
        d = rx * ly - ry * lx
        col = 2 * j + 2
        gam[col] = np.where((t >= -_OVERLAP) & (t <= 1.0 + _OVERLAP), d * d * inv_w2, np.inf)
        slope[col] = 2.0 * np.abs(d) * inv_w2
        side = np.where(d >= 0.0, 1.0, -1.0)
        nx[col] = side * ly
        ny[col] = -side * lx

    # fingertip ellipse, Eq. (A.15), beyond the perpendicular through its centre
    lx = profile.ux[:, 2]
    ly = profile.uy[:, 2]
    rx = zx - profile.tip_x
    ry = zy - profile.tip_y
    s = rx * lx + ry * ly
    h = rx * ly - ry * lx
    inv_a2 = 1.0 / (profile.tip_a * profile.tip_a)
    gam[7] = np.where(s >= -_OVERLAP * profile.tip_a, s * s * inv_a2 + h * h * inv_w2, np.inf)
    gs = s * inv_a2
    gh = h * inv_w2
    gx = gs * lx + gh * ly
    gy = gs * ly - gh * lx
    g = np.hypot(gx, gy)
    slope[7] = 2.0 * g
    safe = np.where(g > 0.0, g, 1.0)
    nx[7] = np.where(g > 0.0, gx / safe, lx)
    ny[7] = np.where(g > 0.0, gy / safe, ly)

    feature = np.argmin(gam, axis=0)
    rows = np.arange(n)
    best = gam[feature, rows]
    gam[feature, rows] = np.inf
    other = np.argmin(gam, axis=0)
    second = Nearest(
        gamma=gam[other, rows],
        nx=nx[other, rows],
        ny=ny[other, rows],
        slope=slope[other, rows],
        feature=other,
    )
    return Nearest(
        gamma=best,
        nx=nx[feature, rows],
        ny=ny[feature, rows],
        slope=slope[feature, rows],
        feature=feature,
        second=second,
    )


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


def virtual_ellipse_normal(
    profile: Profile,
    zx: FloatArray,
    zy: FloatArray,
    z_star: float,
    d1x: FloatArray,
    d1y: FloatArray,
    a1: float,
    a3: float,
) -> tuple[FloatArray, FloatArray, np.ndarray]:
    """Outward normal of the paper's virtual ellipse through ``z`` (App. B.3, Fig. B.35).

    The virtual ellipse has the fingertip's axes and axis ratio, its centre on the line
    through ``p_{c,3}`` along the tip's normal, passes through ``z``, and is tangent to a line
    of slope ``k_v = k a_3/a_1`` (the direction of the linear flow on ``s_1``) where it crosses
    ``s_1`` (case II; for ``a_1 = a_3`` it is tangent to ``s_1``, case I). In coordinates where
    the fingertip is the unit circle, the virtual ellipse is a circle centred at ``(0, μ)``; ``μ``
    solves a quadratic, and the root nearest the fingertip (``μ = 0``) is taken.

    It applies in the fingertip's region ``R_t`` only: from the back of the tip at its centre
    around the tip to the tangent point ``p_t``, where ``s_1`` touches the tip. Elsewhere (or
    where ``s_1`` touches another part of the hull) ``(0, 0)`` is returned, and the caller
    keeps the fingertip's own normal. Returns ``(n_x, n_y, in_region)``.
    """
    w = profile.half_width
    lx, ly = profile.ux[:, 2], profile.uy[:, 2]
    a = profile.tip_a

    def to_u(vx: FloatArray, vy: FloatArray) -> tuple[FloatArray, FloatArray]:
        return (vx * lx + vy * ly) / a, (vx * ly - vy * lx) / w

    pa, pb = to_u(zx - profile.tip_x, zy - profile.tip_y)
    sa, sb = to_u(-profile.tip_x, z_star - profile.tip_y)  # the attractor
    da, db = to_u(d1x, d1y)  # s_1
    va, vb = to_u(a1 * d1x, a3 * d1y)  # s_v, the linear flow's direction on s_1
    dv = da * va + db * vb
    dv = np.where(np.abs(dv) > 1e-300, dv, 1e-300)
    tau0 = -(sa * va + sb * vb) / dv
    tau1 = vb / dv
    a0a, a0b = sa + tau0 * da, sb + tau0 * db
    a1a, a1b = tau1 * da, tau1 * db - 1.0
    qa = a1a * a1a + a1b * a1b - 1.0
    qb = 2.0 * (a0a * a1a + a0b * a1b + pb)
    qc = a0a * a0a + a0b * a0b - pa * pa - pb * pb
    disc = qb * qb - 4.0 * qa * qc
    root = np.sqrt(np.maximum(disc, 0.0))
    linear = np.abs(qa) < 1e-12
    safe_qa = np.where(linear, 1.0, qa)
    first = (-qb + root) / (2.0 * safe_qa)
    second = (-qb - root) / (2.0 * safe_qa)
    mu = np.where(np.abs(first) <= np.abs(second), first, second)
    mu = np.where(linear, -qc / np.where(np.abs(qb) > 1e-300, qb, 1e-300), mu)
    ok = (disc >= 0.0) | linear
    mu = np.where(ok, mu, 0.0)
    na, nb = pa, pb - mu
    gx = na / a * lx + nb / w * ly
    gy = na / a * ly - nb / w * lx
    norm = np.hypot(gx, gy)
    norm = np.where(norm > 0.0, norm, 1.0)
    # R_t: s_1 touches the tip (its distance from the unit circle's centre is 1), and the
    # point lies between the back (u = (0, 1)) and p_t, clockwise around the tip
    dd = np.hypot(da, db)
    reach = (sa * db - sb * da) / dd
    touches = np.abs(np.abs(reach) - 1.0) < 1e-6
    ta, tb = reach * db / dd, -reach * da / dd  # the foot of the perpendicular: p_t
    clockwise_p = np.mod(0.5 * np.pi - np.arctan2(pb, pa), 2.0 * np.pi)
    clockwise_t = np.mod(0.5 * np.pi - np.arctan2(tb, ta), 2.0 * np.pi)
    region = touches & ok & (clockwise_p <= clockwise_t)
    return gx / norm, gy / norm, region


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


def interpolate_slope(alpha: FloatArray, knot_alpha: FloatArray, knot_values: FloatArray) -> FloatArray:
    """``dv/dα`` [per rad] of :func:`interpolate`: ``(v_{k+1} - v_k) 6t(1 - t) / (α_{k+1} - α_k)``."""
    k, nxt, t, span = _interval(alpha, knot_alpha)
    result: FloatArray = (knot_values[nxt] - knot_values[k]) * (6.0 * t * (1.0 - t) / span)[:, None]
    return result


def alpha_slope(
    profile: Profile,
    joints_slope: FloatArray,
    lengths_slope: FloatArray,
    m: float,
    zx: FloatArray,
    zy: FloatArray,
    feature: np.ndarray,
) -> FloatArray:
    """``∂Γ_i/∂α`` at fixed ``z`` of the given primitive per row (the profile moves with ``α``).

    Differentiates Eq. (A.10)-(A.15) through ``q̂(α)``, ``l̂(α)`` (slopes from
    :func:`interpolate_slope`): ``∂θ_j = Σ_{i≤j} ∂q̂_i``, ``∂p_j = ∂p_{j-1} + ∂a_j u_j + a_j ∂θ_j u_j^⊥``;
    a disc gives ``-2 (z - p)·∂p / w²``, a slab ``2 d (-∂p·ν + ((z - p)·u) ∂θ) / w²``, the tip
    ``2 s ∂s / a² - 2 s² ∂a / a³ + 2 h ∂h / w²``. The palm and ``p_0`` do not move: 0.
    """
    inv_w2 = 1.0 / (profile.half_width * profile.half_width)
    ux, uy = profile.ux, profile.uy
    dtheta = np.cumsum(joints_slope, axis=1)
    dl = lengths_slope
    # joint velocities in α: p_0 is static
    dpx = np.zeros_like(profile.px)
    dpy = np.zeros_like(profile.py)
    for j in range(2):
        a = profile.link[:, j]
        dpx[:, j + 1] = dpx[:, j] + dl[:, j] * ux[:, j] - a * dtheta[:, j] * uy[:, j]
        dpy[:, j + 1] = dpy[:, j] + dl[:, j] * uy[:, j] + a * dtheta[:, j] * ux[:, j]
    result = np.zeros_like(zx)
    for j in range(3):
        rx, ry = zx - profile.px[:, j], zy - profile.py[:, j]
        if j > 0:
            disc = -2.0 * (rx * dpx[:, j] + ry * dpy[:, j]) * inv_w2
            result = np.where(feature == 2 * j + 1, disc, result)
        lx, ly = ux[:, j], uy[:, j]
        d = rx * ly - ry * lx
        along = rx * lx + ry * ly
        dd = -(dpx[:, j] * ly - dpy[:, j] * lx) + along * dtheta[:, j]
        result = np.where(feature == 2 * j + 2, 2.0 * d * dd * inv_w2, result)
    lx, ly = ux[:, 2], uy[:, 2]
    half = profile.link[:, 2]
    dcx = dpx[:, 2] + 0.25 * (m + 1.0) * dl[:, 2] * lx - half * dtheta[:, 2] * ly
    dcy = dpy[:, 2] + 0.25 * (m + 1.0) * dl[:, 2] * ly + half * dtheta[:, 2] * lx
    rx, ry = zx - profile.tip_x, zy - profile.tip_y
    s = rx * lx + ry * ly
    h = rx * ly - ry * lx
    ds = -(dcx * lx + dcy * ly) - h * dtheta[:, 2]
    dh = -(dcx * ly - dcy * lx) + s * dtheta[:, 2]
    a = profile.tip_a
    da = 0.5 * m * dl[:, 2]
    tip = 2.0 * s * ds / (a * a) - 2.0 * s * s * da / (a * a * a) + 2.0 * h * dh * inv_w2
    out: FloatArray = np.where(feature == 7, tip, result)
    return out
