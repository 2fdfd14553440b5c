"""The field at one point, compiled: the one implementation of the hull's geometry and of the
flow's equations, which the controller runs for one point per tick and every batch query
(``fingerflow verify``, the drawings, the start draw) runs in a parallel loop over points.

Everything is in one file on purpose: numba's disk cache checks a compiled function against
its own file only, so a kernel that called a kernel of another file could run stale code
after an edit of that file.

A *posed hull* is the tuple ``(q, lens, ext, s)``: the knots' estimated joints ``q̂`` (K, 3)
[rad] and lengths ``l̂`` (K, 3) [m], the knot angles with the first repeated at ``+2π``
(K + 1,) [rad] and its *shape* ``s = (m, w, r_p, h)``: the inflation factor ``m`` of Eq.
(A.13), the half-width ``w`` [m] and the palm's static point ``p_0 = (r_p, h)`` [m]
(:attr:`fingerflow.hull.HandHull.posed`). Only :func:`profile` reads the arrays; every
function after it takes floats (a kernel that passes arrays on, in a parallel loop, makes
the threads contend for their reference counts).

A *profile* is the planar tree at one angle ``α`` (App. A.3, Fig. A.32), 24 floats:
``p_0, p_1, p_2`` (x, y each), the unit directions ``u_1, u_2, u_3``, the slab lengths
``a_1, a_2, ½ a_3``, the tip ellipse's centre ``p_{c,3}`` and its semi-axis ``½ m l̂_3``
along ``u_3`` (the other is ``w``), then the slopes in ``α`` of the interpolated joints and
lengths ``(q̂_1', q̂_2', q̂_3', l̂_1', l̂_2', l̂_3')``. A *primitive* is ``(Γ_i, n_x, n_y, |∇Γ_i|, feature)``
(:class:`fingerflow.profile.Feature`).

The flow's parameters are the tuple of :func:`flow_tuple`.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from fingerflow._checks import FloatArray
from fingerflow._jit import jit, parallel_jit, prange

TWO_PI = 2.0 * math.pi
# Neighbouring primitives agree on their shared perpendicular (same Γ, same normal); letting
# them overlap by a rounding error keeps points exactly on it from falling between both.
OVERLAP = 1e-9
# Region codes (fingerflow.flow.Region)
CONE, PALMAR, DORSAL, INSIDE = 0, 1, 2, 3
# Sweeps of cyclic projection of the capsule's correction: two points in a crease settle
# within a few; each costs one dot product per point in the skin.
PROJECTION_PASSES = 8
# An object farther than this from the hand [m] is taken at this distance in the same
# direction: far from the hull the flow is the linear flow toward x*, which the speed limit
# saturates anyway, and Γ (quadratic in the distance) stays finite for any finite input.
FAR_DISTANCE = 1.0e3
# The object's feed-forward twist is clipped to this per element [m/s, rad/s] (no tracker
# reports more), so adding it can never overflow.
MAX_OBJECT_TWIST = 1.0e6

Shape = tuple[float, float, float, float]
PosedHull = tuple[FloatArray, FloatArray, FloatArray, Shape]
FlowTuple = tuple[float, float, float, float, float, float, bool, float, float, bool]


def flow_tuple(p: Any) -> FlowTuple:
    """A :class:`fingerflow.flow.FlowParams` as the kernel takes it: ``(a_1, a_3, x3*, σ_1,
    Γ_0, η's scale, virtual ellipse at s_1, κ, barrier width, slide inside)``; η's scale is
    :func:`eta_scale` of the form, computed once per flow instead of at every point."""
    sigma1, gamma0 = float(p.sigma1), float(p.gamma0)
    return (
        float(p.a1), float(p.a3), float(p.attractor_height), sigma1, gamma0,
        eta_scale(sigma1, gamma0, p.eta_form == "renormalised"), p.s1_continuity == "virtual_ellipse",
        float(p.s1_blend), float(p.barrier), p.inside == "slide",
    )  # fmt: skip


# --- the profile at α (App. A.2-A.3) -------------------------------------------------------


@jit
def interval(ext: FloatArray, alpha: float) -> tuple[int, int, float, float]:
    """Knot interval of ``α``: ``(k, k + 1 mod K, t, α_{k+1} - α_k)``, the last one wrapping to
    ``α_0 + 2π``; ``t = (α - α_k)/(α_{k+1} - α_k)``."""
    count = ext.shape[0] - 1
    a = alpha if 0.0 <= alpha < TWO_PI else alpha % TWO_PI
    if a < ext[0]:
        a += TWO_PI
    k = -1
    for i in range(count + 1):
        if ext[i] <= a:
            k = i
        else:
            break
    k = min(max(k, 0), count - 1)
    span = ext[k + 1] - ext[k]
    return k, (k + 1) % count, (a - ext[k]) / span, span


@jit
def profile(q: FloatArray, lens: FloatArray, ext: FloatArray, shape: Shape, alpha: float) -> tuple[float, ...]:
    """The planar tree at ``α`` and its slopes: Eq. (A.8)-(A.9) (a cubic Hermite in ``α`` with
    zero end slopes between knots, ``v = v_k + (v_{k+1} - v_k)(3t² - 2t³)``, slope
    ``(v_{k+1} - v_k) 6t(1 - t) / (α_{k+1} - α_k)``), then its forward kinematics,
    Eq. (A.10)-(A.15): ``p_j = p_0 + Σ_{i≤j} a_i u_i``, ``θ_i = Σ_{k≤i} q̂_k``,
    ``a_3 = ½(m + 1) l̂_3``, the tip ellipse centred at ``½(p_2 + p_3)``."""
    m, _, r, h0 = shape
    k, n, t, span = interval(ext, alpha)
    h = t * t * (3.0 - 2.0 * t)
    rate = 6.0 * t * (1.0 - t) / span
    dq1, dq2, dq3 = q[n, 0] - q[k, 0], q[n, 1] - q[k, 1], q[n, 2] - q[k, 2]
    dl1, dl2, dl3 = lens[n, 0] - lens[k, 0], lens[n, 1] - lens[k, 1], lens[n, 2] - lens[k, 2]
    q1, q2, q3 = q[k, 0] + dq1 * h, q[k, 1] + dq2 * h, q[k, 2] + dq3 * h
    l1, l2, l3 = lens[k, 0] + dl1 * h, lens[k, 1] + dl2 * h, lens[k, 2] + dl3 * h
    t1 = q1
    t2 = t1 + q2
    t3 = t2 + q3
    u1x, u1y, u2x, u2y, u3x, u3y = math.cos(t1), math.sin(t1), math.cos(t2), math.sin(t2), math.cos(t3), math.sin(t3)
    a3 = l3 * (0.5 * (m + 1.0))
    p0x, p0y = r, h0
    p1x, p1y = p0x + l1 * u1x, p0y + l1 * u1y
    p2x, p2y = p1x + l2 * u2x, p1y + l2 * u2y
    s3 = 0.5 * a3
    return (
        p0x, p0y, p1x, p1y, p2x, p2y,
        u1x, u1y, u2x, u2y, u3x, u3y,
        l1, l2, s3,
        p2x + s3 * u3x, p2y + s3 * u3y, 0.5 * m * l3,
        dq1 * rate, dq2 * rate, dq3 * rate, dl1 * rate, dl2 * rate, dl3 * rate,
    )  # fmt: skip


# --- Γ and the nearest primitive (App. B.4) -------------------------------------------------


@jit
def nearest(
    shape: Shape, prof: tuple[float, ...], zx: float, zy: float
) -> tuple[float, float, float, float, int, float, float, float, float, int]:
    """The nearest primitive by ``Γ`` and the runner-up, ``(Γ, n_x, n_y, |∇Γ|, feature)`` each.

    Eq. (B.15): ``Γ_i = (d_i / w)²`` for the slabs (``d_i`` the distance to the link line,
    within the link) and the discs (the distance to the joint), ``(z - p_{c,3})ᵀ Q_t (z - p_{c,3})``
    for the tip beyond the perpendicular through its centre; ``Γ = min_i Γ_i`` is 1 on the
    boundary. The outward normal of a slab is ``±R(-π/2) u`` (Eq. (B.3)), of a disc the radial
    direction (Eq. (B.4)), of the tip ``Q_t (z - p_{c,3})`` normalised (Eq. (B.5)). Ties go to
    the primitive listed first (palm, disc p_0, slab 1, disc p_1, slab 2, disc p_2, slab 3, tip).
    """
    _, w, r, h = shape
    inv_w2 = 1.0 / (w * w)
    d = h - zy
    side = 1.0 if d >= 0.0 else -1.0
    g0 = d * d * inv_w2 if zx <= r * (1.0 + OVERLAP) else math.inf
    b0, bx, by, bs, bf = g0, 0.0, -side, 2.0 * abs(d) * inv_w2, 0
    s0, sx, sy, ss, sf = math.inf, 0.0, -1.0, 0.0, -1
    for j in range(3):
        px, py = prof[2 * j], prof[2 * j + 1]
        lx, ly = prof[6 + 2 * j], prof[7 + 2 * j]
        rx, ry = zx - px, zy - py
        r2 = rx * rx + ry * ry
        g = r2 * inv_w2
        if g < s0:
            rr = math.sqrt(r2)
            if rr > 0.0:
                cx, cy, cs = rx / rr, ry / rr, 2.0 * rr * inv_w2
            else:
                cx, cy, cs = 0.0, -1.0, 0.0
            if g < b0:
                s0, sx, sy, ss, sf = b0, bx, by, bs, bf
                b0, bx, by, bs, bf = g, cx, cy, cs, 2 * j + 1
            else:
                s0, sx, sy, ss, sf = g, cx, cy, cs, 2 * j + 1
        t = (rx * lx + ry * ly) / prof[12 + j]
        dd = rx * ly - ry * lx
        if -OVERLAP <= t <= 1.0 + OVERLAP:
            g = dd * dd * inv_w2
            if g < s0:
                sd = 1.0 if dd >= 0.0 else -1.0
                cx, cy, cs = sd * ly, -sd * lx, 2.0 * abs(dd) * inv_w2
                if g < b0:
                    s0, sx, sy, ss, sf = b0, bx, by, bs, bf
                    b0, bx, by, bs, bf = g, cx, cy, cs, 2 * j + 2
                else:
                    s0, sx, sy, ss, sf = g, cx, cy, cs, 2 * j + 2
    lx, ly = prof[10], prof[11]
    tip_a = prof[17]
    rx, ry = zx - prof[15], zy - prof[16]
    s = rx * lx + ry * ly
    if s >= -OVERLAP * tip_a:
        hh = rx * ly - ry * lx
        inv_a2 = 1.0 / (tip_a * tip_a)
        g = s * s * inv_a2 + hh * hh * inv_w2
        if g < s0:
            gs, gh = s * inv_a2, hh * inv_w2
            gx, gy = gs * lx + gh * ly, gs * ly - gh * lx
            norm = math.hypot(gx, gy)
            if norm > 0.0:
                cx, cy, cs = gx / norm, gy / norm, 2.0 * norm
            else:
                cx, cy, cs = lx, ly, 0.0
            if g < b0:
                s0, sx, sy, ss, sf = b0, bx, by, bs, bf
                b0, bx, by, bs, bf = g, cx, cy, cs, 7
            else:
                s0, sx, sy, ss, sf = g, cx, cy, cs, 7
    return b0, bx, by, bs, bf, s0, sx, sy, ss, sf


# --- the cone D_0 and s_1 (App. B.2) --------------------------------------------------------


@jit
def _earlier(s: float, c: float, best_s: float, best_c: float) -> bool:
    """Whether the direction ``(s, c) = (sin β, cos β)``, ``β ∈ (0, π/2]``, lies clockwise from
    ``+z2`` before ``(best_s, best_c)`` (``sin(β_best - β) > 0``; either need not be unit)."""
    return s * best_c < best_s * c


@jit
def _circle_tangent(ua: float, ub: float, root: float, r2: float, sign: float) -> tuple[float, float]:
    """A tangent point of the unit circle seen from ``(u_a, u_b)`` (``r² = u_a² + u_b² > 1``,
    ``root = √(r² - 1)``, ``sign`` ±1 for either): the tip ellipse's in its own frame (Eq. (B.7)-(B.10))."""
    return (ua - sign * root * ub) / r2, (ub + sign * root * ua) / r2


@jit
def cone_direction(shape: Shape, prof: tuple[float, ...], z_star: float) -> tuple[float, float]:
    """Direction ``d_1 = (sin β, cos β)`` of the border ``s_1`` of the cone ``D_0`` from ``z* = (0, z_star)``.

    ``s_1`` is the vertical line through ``z*`` rotated clockwise until it first touches the
    hull (Sec. 4.2.1, App. B.2): the smallest clockwise angle ``β`` from ``+z2`` at which a ray
    from ``z*`` touches a joint disc or the tip ellipse (Eq. (B.7)-(B.10), in the frame where
    the ellipse is the unit circle). The slabs lie in the convex hull of the discs and the
    ellipse, so they never touch first. ``β`` is bounded to ``[0, π/2]`` so that the cone
    ``R_0`` (A.16) is convex and invariant (App. C.1 needs a slope ``k > 0``).

    Computed on directions, not angles: a disc at ``v`` (``|v| = d > w``) is touched first
    along ``v`` turned back by its half-angle, ``(v_x k - v_y w, v_y k + v_x w)/d²`` with
    ``k = √(d² - w²)``, and ``+z2`` itself meets it where ``v_y ≥ k``; the ellipse's two
    tangents from ``z*`` are compared by their cross product. A shape seen only beyond
    ``π/2`` (or behind ``z*``) leaves the bound.
    """
    w = shape[1]
    best_s, best_c = 1.0, 0.0  # β = π/2, the bound
    for j in range(3):
        vx, vy = prof[2 * j], prof[2 * j + 1] - z_star
        d2 = vx * vx + vy * vy
        if d2 <= w * w:  # z* in the disc
            return 0.0, 1.0
        k = math.sqrt(d2 - w * w)
        if vy >= k:  # +z2 meets the disc
            return 0.0, 1.0
        s, c = (vx * k - vy * w) / d2, (vy * k + vx * w) / d2
        if s > 0.0 and c >= 0.0 and _earlier(s, c, best_s, best_c):
            best_s, best_c = s, c
    lx, ly, tx, ty, ta = prof[10], prof[11], prof[15], prof[16], prof[17]
    rx, ry = -tx, z_star - ty
    ua = (rx * lx + ry * ly) / ta
    ub = (rx * ly - ry * lx) / w
    r2 = ua * ua + ub * ub
    if r2 <= 1.0:  # z* in the ellipse
        return 0.0, 1.0
    root = math.sqrt(r2 - 1.0)
    # the directions from z* to the two tangent points, back in z
    qa, qb = _circle_tangent(ua, ub, root, r2, 1.0)
    x1, y1 = tx + ta * qa * lx + w * qb * ly, ty + ta * qa * ly - w * qb * lx - z_star
    qa, qb = _circle_tangent(ua, ub, root, r2, -1.0)
    x2, y2 = tx + ta * qa * lx + w * qb * ly, ty + ta * qa * ly - w * qb * lx - z_star
    if x1 == 0.0 or x2 == 0.0:  # a tangent along ±z2: the angles' signs as atan2 gives them
        a1, a2 = math.atan2(x1, y1), math.atan2(x2, y2)
        low, high = min(a1, a2), max(a1, a2)
        if low <= 0.0 <= high:
            return 0.0, 1.0
        if 0.0 < low <= 0.5 * math.pi:
            s, c = math.sin(low), math.cos(low)
            if _earlier(s, c, best_s, best_c):
                return s, c
        return best_s, best_c
    if (x1 > 0.0) != (x2 > 0.0):  # the ellipse is seen across +z2 (or across -z2, as before)
        return 0.0, 1.0
    if x1 < 0.0:  # seen only counter-clockwise: β = π, bounded
        return best_s, best_c
    if x2 * y1 - y2 * x1 < 0.0:  # the second tangent comes first
        x1, y1 = x2, y2
    if y1 >= 0.0:  # within π/2
        norm = math.sqrt(x1 * x1 + y1 * y1)
        if _earlier(x1, y1, best_s, best_c):
            return x1 / norm, y1 / norm
    return best_s, best_c


@jit
def tangent_point(shape: Shape, prof: tuple[float, ...], z_star: float) -> tuple[float, float, bool]:
    """The point ``p_t`` where ``s_1`` touches the hull (App. B.2, Eq. (B.11)).

    The foot of the perpendicular onto ``s_1`` from the centre of the primitive it is tangent
    to (a joint disc, or the tip ellipse in coordinates where it is the unit circle), the
    nearest to ``z*`` if several touch. Where ``β`` was bounded and ``s_1`` touches nothing,
    ``touches`` is false and ``p_t`` is NaN. Returns ``(p_tx, p_ty, touches)``.
    """
    w = shape[1]
    d1x, d1y = cone_direction(shape, prof, z_star)
    best, ptx, pty = math.inf, math.nan, math.nan
    for j in range(3):
        cx, cy = prof[2 * j], prof[2 * j + 1] - z_star
        along = cx * d1x + cy * d1y
        gap = abs(cx * d1y - cy * d1x) - w
        if abs(gap) < 1e-9 and 0.0 < along < best:
            best, ptx, pty = along, along * d1x, z_star + along * d1y
    lx, ly, a = prof[10], prof[11], prof[17]
    sa = (-prof[15] * lx + (z_star - prof[16]) * ly) / a
    sb = (-prof[15] * ly - (z_star - prof[16]) * lx) / w
    da, db = (d1x * lx + d1y * ly) / a, (d1x * ly - d1y * lx) / w
    dd = math.hypot(da, db)
    t = -(sa * da + sb * db) / (dd * dd)  # the foot's parameter along s_1 (in z units)
    reach = math.hypot(sa + t * da, sb + t * db)
    if abs(reach - 1.0) < 1e-9 and 0.0 < t < best:
        ptx, pty = t * d1x, z_star + t * d1y
    return ptx, pty, math.isfinite(ptx)


@jit
def virtual_ellipse_normal(
    shape: Shape,
    prof: tuple[float, ...],
    zx: float,
    zy: float,
    z_star: float,
    d1x: float,
    d1y: float,
    a1: float,
    a3: float,
) -> tuple[float, float, bool]:
    """Outward normal of the paper's virtual ellipse through ``z`` (App. B.3, Fig. B.35), and
    whether ``z`` lies in the fingertip's region ``R_t`` where it applies.

    The virtual ellipse has the fingertip's axes and axis ratio, its centre on the line
    through ``p_{c,3}`` along the tip's normal, passes through ``z``, and is tangent to a line
    of slope ``k_v = k a_3/a_1`` (the linear flow's direction on ``s_1``) where it crosses
    ``s_1`` (case II; for ``a_1 = a_3`` it is tangent to ``s_1``, case I). Where the fingertip is
    the unit circle the virtual ellipse is a circle centred at ``(0, μ)``; ``μ`` solves a
    quadratic, and the root nearest the fingertip (``μ = 0``) is taken. ``R_t``: ``s_1``
    touches the tip, and ``z`` lies between the back of the tip at its centre and ``p_t``,
    clockwise around the tip.
    """
    w = shape[1]
    lx, ly, tx, ty, a = prof[10], prof[11], prof[15], prof[16], prof[17]
    pa, pb = ((zx - tx) * lx + (zy - ty) * ly) / a, ((zx - tx) * ly - (zy - ty) * lx) / w
    sa, sb = (-tx * lx + (z_star - ty) * ly) / a, (-tx * ly - (z_star - ty) * lx) / w  # the attractor
    da, db = (d1x * lx + d1y * ly) / a, (d1x * ly - d1y * lx) / w  # s_1
    va, vb = (a1 * d1x * lx + a3 * d1y * ly) / a, (a1 * d1x * ly - a3 * d1y * lx) / w  # s_v
    dv = da * va + db * vb
    dv = dv if abs(dv) > 1e-300 else 1e-300
    tau0 = -(sa * va + sb * vb) / dv
    tau1 = vb / dv
    a0a, a0b = sa + tau0 * da, sb + tau0 * db
    a1a, a1b = tau1 * da, tau1 * db - 1.0
    qa = a1a * a1a + a1b * a1b - 1.0
    qb = 2.0 * (a0a * a1a + a0b * a1b + pb)
    qc = a0a * a0a + a0b * a0b - pa * pa - pb * pb
    disc = qb * qb - 4.0 * qa * qc
    ok = True
    if abs(qa) < 1e-12:
        mu = -qc / (qb if abs(qb) > 1e-300 else 1e-300)
    elif disc >= 0.0:
        root = math.sqrt(disc)
        first, second = (-qb + root) / (2.0 * qa), (-qb - root) / (2.0 * qa)
        mu = first if abs(first) <= abs(second) else second
    else:
        mu, ok = 0.0, False
    na, nb = pa, pb - mu
    gx = na / a * lx + nb / w * ly
    gy = na / a * ly - nb / w * lx
    norm = math.hypot(gx, gy)
    norm = norm if norm > 0.0 else 1.0
    dd = math.hypot(da, db)
    reach = (sa * db - sb * da) / dd
    touches = abs(abs(reach) - 1.0) < 1e-6
    ta, tb = reach * db / dd, -reach * da / dd  # the foot of the perpendicular: p_t
    clockwise_p = (0.5 * math.pi - math.atan2(pb, pa)) % TWO_PI
    clockwise_t = (0.5 * math.pi - math.atan2(tb, ta)) % TWO_PI
    return gx / norm, gy / norm, touches and ok and clockwise_p <= clockwise_t


# --- the hull's normal off the meridian plane ----------------------------------------------


@jit
def alpha_slope(shape: Shape, prof: tuple[float, ...], zx: float, zy: float, feature: int) -> float:
    """``∂Γ_i/∂α`` at fixed ``z`` of primitive ``feature`` (the profile moves with ``α``).

    Differentiates Eq. (A.10)-(A.15) through ``q̂(α)``, ``l̂(α)`` (the profile's slopes):
    ``∂θ_j = Σ_{i≤j} ∂q̂_i``, ``∂p_j = ∂p_{j-1} + ∂a_j u_j + a_j ∂θ_j u_j^⊥``; a disc gives
    ``-2 (z - p)·∂p / w²``, a slab ``2 d (-∂p·ν + ((z - p)·u) ∂θ) / w²``, the tip
    ``2 s ∂s / a² - 2 s² ∂a / a³ + 2 h ∂h / w²``. The palm and ``p_0`` do not move: 0.
    """
    if feature <= 1:
        return 0.0
    m, w = shape[0], shape[1]
    dq1, dq2, dq3, dl1, dl2, dl3 = prof[18], prof[19], prof[20], prof[21], prof[22], prof[23]
    dt1 = dq1
    dt2 = dt1 + dq2
    dt3 = dt2 + dq3
    u1x, u1y, u2x, u2y, u3x, u3y = prof[6], prof[7], prof[8], prof[9], prof[10], prof[11]
    l1, l2, half = prof[12], prof[13], prof[14]
    d1x, d1y = dl1 * u1x - l1 * dt1 * u1y, dl1 * u1y + l1 * dt1 * u1x
    d2x, d2y = d1x + dl2 * u2x - l2 * dt2 * u2y, d1y + dl2 * u2y + l2 * dt2 * u2x
    inv_w2 = 1.0 / (w * w)
    if feature == 7:
        cx = d2x + 0.25 * (m + 1.0) * dl3 * u3x - half * dt3 * u3y
        cy = d2y + 0.25 * (m + 1.0) * dl3 * u3y + half * dt3 * u3x
        rx, ry = zx - prof[15], zy - prof[16]
        s, h = rx * u3x + ry * u3y, rx * u3y - ry * u3x
        ds = -(cx * u3x + cy * u3y) - h * dt3
        dh = -(cx * u3y - cy * u3x) + s * dt3
        tip_a = prof[17]
        da = 0.5 * m * dl3
        return 2.0 * s * ds / (tip_a * tip_a) - 2.0 * s * s * da / (tip_a * tip_a * tip_a) + 2.0 * h * dh * inv_w2
    j = (feature - 1) // 2
    if j == 0:
        dpx, dpy, lx, ly, dtheta = 0.0, 0.0, u1x, u1y, dt1
    elif j == 1:
        dpx, dpy, lx, ly, dtheta = d1x, d1y, u2x, u2y, dt2
    else:
        dpx, dpy, lx, ly, dtheta = d2x, d2y, u3x, u3y, dt3
    rx, ry = zx - prof[2 * j], zy - prof[2 * j + 1]
    if feature % 2:  # the disc at p_j
        return -2.0 * (rx * dpx + ry * dpy) * inv_w2
    d = rx * ly - ry * lx
    dd = -(dpx * ly - dpy * lx) + (rx * lx + ry * ly) * dtheta
    return 2.0 * d * dd * inv_w2


@jit
def surface_normal(
    shape: Shape,
    ca: float,
    sa: float,
    prof: tuple[float, ...],
    rho: float,
    x3: float,
    nx: float,
    ny: float,
    slope: float,
    feature: int,
) -> tuple[float, float, float]:
    """``∇Γ/|∇Γ|`` in 3-D of primitive ``feature`` with planar normal ``(n_x, n_y)`` and slope
    ``|∇_z Γ|`` at the point ``(α, ρ, x3)``, ``ca, sa = cos α, sin α``:
    ``∇Γ = ∂Γ/∂ρ ê_ρ + (1/ρ) ∂Γ/∂α ê_α + ∂Γ/∂x3 ê_3``
    (the profile changes with ``α``, Eq. (A.8)-(A.9); the interpolation is C¹ in ``α``)."""
    azimuthal = alpha_slope(shape, prof, rho, x3, feature) / max(rho, 1e-9) if feature > 1 else 0.0
    radial = slope * nx
    gx = radial * ca - azimuthal * sa
    gy = radial * sa + azimuthal * ca
    gz = slope * ny
    norm = math.sqrt(gx * gx + gy * gy + gz * gz)
    if norm <= 0.0:
        return nx * ca, nx * sa, ny
    return gx / norm, gy / norm, gz / norm


@jit
def meridian(x1: float, x2: float) -> tuple[float, float, float, float]:
    """Eq. (14): ``α = mod(atan2(x2, x1), 2π)``, ``ρ = |(x1, x2)|``, and ``cos α, sin α``."""
    alpha = math.atan2(x2, x1)
    if alpha < 0.0:  # the same as Python's % 2π for atan2's range, without the float modulo
        alpha += TWO_PI
    rho = math.hypot(x1, x2)
    if rho > 0.0:
        return alpha, rho, x1 / rho, x2 / rho
    return alpha, rho, math.cos(alpha), math.sin(alpha)


@jit
def hull_point(
    q: FloatArray, lens: FloatArray, ext: FloatArray, shape: Shape, x1: float, x2: float, x3: float
) -> tuple[float, float, float, float]:
    """``(Γ, n)`` at one point of ``{H}`` [m]: Eq. (B.15) and the outward unit normal in 3-D."""
    alpha, rho, ca, sa = meridian(x1, x2)
    prof = profile(q, lens, ext, shape, alpha)
    g, nx, ny, slope, feature, _, _, _, _, _ = nearest(shape, prof, rho, x3)
    n1, n2, n3 = surface_normal(shape, ca, sa, prof, rho, x3, nx, ny, slope, feature)
    return g, n1, n2, n3


# --- the flow (Sec. 4.2-4.3, App. B) --------------------------------------------------------


@jit
def eta_scale(sigma1: float, gamma0: float, renormalised: bool) -> float:
    """``η(1)`` of Eq. (B.14), the renormalised form's divisor, or -1 for the paper's form."""
    return 0.5 * (1.0 - math.tanh(sigma1 * (1.0 - gamma0))) if renormalised else -1.0


@jit
def eta(gamma: float, sigma1: float, gamma0: float, scale: float) -> float:
    """``η(Γ) = ½ [1 - tanh(σ_1 (Γ - Γ_0))]`` (Eq. (B.14)); with ``scale`` = ``η(1)``
    (:func:`eta_scale`, renormalised) ``min(1, η(Γ)/η(1))``, which is 1 on the boundary
    (docs/errata.md); with ``scale`` -1 the paper's form."""
    value = 0.5 * (1.0 - math.tanh(sigma1 * (gamma - gamma0)))
    if scale < 0.0:
        return value
    return min(1.0, value / scale)


@jit
def barrier(gamma: float, slope: float, width: float) -> float:
    """The skin's weight: 1 on and inside the boundary, falling linearly to 0 at ``width`` [m]
    outside it, the distance taken to first order, ``(Γ - 1)/|∇Γ|``."""
    if width <= 0.0:
        return 1.0 if gamma <= 1.0 else 0.0
    return min(max(1.0 - (gamma - 1.0) / max(slope, 1e-12) / width, 0.0), 1.0)


@jit
def point_flow(
    q: FloatArray, lens: FloatArray, ext: FloatArray, shape: Shape, x1: float, x2: float, x3: float, p: FlowTuple
) -> tuple[float, float, float, int, float, float, float]:
    """``f_t(x)`` [m/s] of Eq. (18) at one point, with its region, ``Γ``, ``η`` and ``γ`` [rad]
    (the equations of :mod:`fingerflow.flow`): ``(v_1, v_2, v_3, region, Γ, η, γ)``."""
    a1, a3, z_star, sigma1, gamma0, scale, virtual, blend, width, slide = p
    alpha, rho, ca, sa = meridian(x1, x2)
    prof = profile(q, lens, ext, shape, alpha)
    gamma, nx, ny, slope, feature, g2, mx, my, slope2, feature2 = nearest(shape, prof, rho, x3)
    e = eta(gamma, sigma1, gamma0, scale)
    dz = x3 - z_star
    if x3 >= 0.0:  # palmar: Eq. (5)-(8), (16)-(17) on the dynamic plane
        fx, fy = -a1 * rho, -a3 * dz
        d1x, d1y = cone_direction(shape, prof, z_star)
        across = d1x * dz - d1y * rho
        if across >= 0.0:
            return fx * ca, fx * sa, fy, CONE, gamma, e, 0.0
        tx, ty = nx, ny
        if virtual and feature == 7:
            vx, vy, in_tip = virtual_ellipse_normal(shape, prof, rho, x3, z_star, d1x, d1y, a1, a3)
            if in_tip:
                tx, ty = vx, vy
        ex, ey = -ty, tx
        gamma_0 = math.atan2(fx * ey - fy * ex, fx * ex + fy * ey)
        along = rho * d1x + dz * d1y
        d_s = abs(across) if along > 0.0 else math.hypot(rho, dz)
        d_h = shape[1] * max(math.sqrt(max(gamma, 0.0)) - 1.0, 0.0)
        denominator = d_s + blend * d_h
        beta = d_s / denominator if denominator > 0.0 else 1.0
        if virtual:
            beta = 1.0
        angle = e * beta * gamma_0
        if gamma < 1.0 and not slide:
            return 0.0, 0.0, 0.0, INSIDE, gamma, e, angle
        c, s = math.cos(angle), math.sin(angle)
        vz1 = c * fx - s * fy
        vz2 = s * fx + c * fy
        inward = min(vz1 * nx + vz2 * ny, 0.0) * barrier(gamma, slope, width)
        vz1 -= inward * nx
        vz2 -= inward * ny
        return vz1 * ca, vz1 * sa, vz2, PALMAR if gamma >= 1.0 else INSIDE, gamma, e, angle
    # dorsal: Eq. (9)-(13) on the static plane, with the hull's 3-D normal off the plane
    n3x, n3y, n3z = surface_normal(shape, ca, sa, prof, rho, x3, nx, ny, slope, feature)
    ns = math.hypot(n3x, n3z)
    esx, esz = (1.0, 0.0) if ns < 1e-12 else (-n3z / ns, n3x / ns)
    gx, gz = -a1 * x1, -a3 * dz
    angle = e * math.atan2(gx * esz - gz * esx, gx * esx + gz * esz)
    if gamma < 1.0 and not slide:
        return 0.0, 0.0, 0.0, INSIDE, gamma, e, angle
    c, s = math.cos(angle), math.sin(angle)
    v1 = c * gx - s * gz
    v3 = s * gx + c * gz
    v2 = -a1 * x2
    normal = n3y * v2 * min(1.0, 1.0 / max(gamma, 1e-12)) ** 2
    v1, v2, v3 = v1 - normal * n3x, v2 - normal * n3y, v3 - normal * n3z
    inward = min(v1 * n3x + v2 * n3y + v3 * n3z, 0.0) * barrier(gamma, slope, width)
    v1, v2, v3 = v1 - inward * n3x, v2 - inward * n3y, v3 - inward * n3z
    # the runner-up's skin: moving in α, the object can meet a primitive that sweeps in
    # faster than the nearest; the correction runs along its normal projected onto the
    # nearest's tangent plane, so the flow stays tangent to the nearest
    weight = barrier(g2, slope2, width)
    if weight > 0.0:
        bx, by, bz = surface_normal(shape, ca, sa, prof, rho, x3, mx, my, slope2, feature2)
        cos_ab = bx * n3x + by * n3y + bz * n3z
        room = 1.0 - cos_ab * cos_ab
        if room > 1e-3:  # normals ≥ 1.8° apart; else A's skin already holds B
            push = min(v1 * bx + v2 * by + v3 * bz, 0.0) * weight / room
            v1 -= push * (bx - cos_ab * n3x)
            v2 -= push * (by - cos_ab * n3y)
            v3 -= push * (bz - cos_ab * n3z)
    return v1, v2, v3, DORSAL if gamma >= 1.0 else INSIDE, gamma, e, angle


# --- the object's extent (Sec. 7, ours: fingerflow.extent) ----------------------------------


@jit
def _project(
    f1: float, f2: float, f3: float, normals: FloatArray, floors: FloatArray, count: int, lowest: float, passes: int
) -> tuple[float, float, float]:
    """Cyclic projection of ``f`` onto the half-spaces ``n_j·f ≥ floor_j`` whose floor is above ``lowest``."""
    for _ in range(passes):
        moved = False
        for j in range(count):
            floor = floors[j]
            if floor <= lowest:
                continue
            nx, ny, nz = normals[j, 0], normals[j, 1], normals[j, 2]
            short = min(f1 * nx + f2 * ny + f3 * nz - floor, 0.0)
            if short != 0.0:
                f1, f2, f3 = f1 - short * nx, f2 - short * ny, f3 - short * nz
                moved = True
        if not moved:
            break
    return f1, f2, f3


@jit
def extent_flow(
    q: FloatArray,
    lens: FloatArray,
    ext: FloatArray,
    shape: Shape,
    c: FloatArray,
    a: FloatArray,
    offsets: FloatArray,
    f: FloatArray,
    skin: float,
    margin: float,
    spin: FloatArray,
    compensated: bool,
    passes: int,
) -> tuple[float, float, float, float]:
    """The centre's flow ``f`` (3,) [m/s] corrected at the capsule's axis points ``c + s a``
    (``s`` in ``offsets``) that lie in the skin ``b`` (margin ``δ``) [m], the hand turning at
    ``spin`` (3,) [rad/s]; returns the corrected flow and the axis' smallest ``Γ`` (``inf``
    without axis points). The equations are :mod:`fingerflow.extent`'s."""
    count = offsets.shape[0] + 1  # the centre too: correcting for the ends must not push it in
    normals = np.zeros((count, 3))
    floors = np.full(count, -math.inf)
    lowest_gamma = math.inf
    f1, f2, f3 = f[0], f[1], f[2]
    any_active = False
    for j in range(count):
        s = 0.0 if j == 0 else offsets[j - 1]
        x1, x2, x3 = c[0] + s * a[0], c[1] + s * a[1], c[2] + s * a[2]
        alpha, rho, ca, sa = meridian(x1, x2)
        prof = profile(q, lens, ext, shape, alpha)
        g, nx, ny, slope, feature, _, _, _, _, _ = nearest(shape, prof, rho, x3)
        if j > 0:
            lowest_gamma = min(lowest_gamma, g)
        distance = (g - 1.0) / max(slope, 1e-12)
        weight = min(max((skin - distance) / max(skin - margin, 1e-12), 0.0), 1.0)
        if weight <= 0.0:
            continue
        any_active = True
        n1, n2, n3 = surface_normal(shape, ca, sa, prof, rho, x3, nx, ny, slope, feature)
        l1, l2, l3 = (x1 - c[0], x2 - c[1], x3 - c[2]) if compensated else (x1, x2, x3)
        # the point's drift -ω × lever
        e1 = -(spin[1] * l3 - spin[2] * l2)
        e2 = -(spin[2] * l1 - spin[0] * l3)
        e3 = -(spin[0] * l2 - spin[1] * l1)
        along = e1 * n1 + e2 * n2 + e3 * n3
        normals[j, 0], normals[j, 1], normals[j, 2] = n1, n2, n3
        floors[j] = (1.0 - weight) * min(f1 * n1 + f2 * n2 + f3 * n3 + along, 0.0) - along
    if count == 1 or not any_active:
        return f1, f2, f3, lowest_gamma
    speed = math.sqrt(f1 * f1 + f2 * f2 + f3 * f3)
    g1, g2, g3 = _project(f1, f2, f3, normals, floors, count, -math.inf, passes)
    norm = math.sqrt(g1 * g1 + g2 * g2 + g3 * g3)
    scale = speed / norm if norm > 0.0 else 1.0
    # the rescaled flow back inside the half-spaces that ask for an outward motion (a spin
    # pushing a point in): there rescaling may undo the projection
    g1, g2, g3 = _project(g1 * scale, g2 * scale, g3 * scale, normals, floors, count, 0.0, passes)
    return g1, g2, g3, lowest_gamma


# --- batches: a parallel loop over the one-point kernels ------------------------------------


@parallel_jit
def hull_batch(hull: PosedHull, points: FloatArray, normals: bool) -> FloatArray:
    """``Γ`` and (if ``normals``) the outward normal at the rows of ``points`` (N, 3):
    an (N, 4) array ``[Γ, n]``."""
    q, lens, ext, shape = hull
    n = points.shape[0]
    out = np.zeros((n, 4))
    for i in prange(n):
        x1, x2, x3 = points[i, 0], points[i, 1], points[i, 2]
        if normals:
            g, n1, n2, n3 = hull_point(q, lens, ext, shape, x1, x2, x3)
            out[i, 0], out[i, 1], out[i, 2], out[i, 3] = g, n1, n2, n3
        else:
            alpha, rho, _, _ = meridian(x1, x2)
            out[i, 0] = nearest(shape, profile(q, lens, ext, shape, alpha), rho, x3)[0]
    return out


@parallel_jit
def nearest_batch(hull: PosedHull, points: FloatArray) -> FloatArray:
    """The nearest primitive and the runner-up at the rows of ``points`` (N, 3): (N, 10)
    ``[Γ, n_x, n_y, |∇Γ|, feature]`` twice, in the meridian plane."""
    q, lens, ext, shape = hull
    n = points.shape[0]
    out = np.zeros((n, 10))
    for i in prange(n):
        alpha, rho, _, _ = meridian(points[i, 0], points[i, 1])
        g, nx, ny, slope, feature, g2, nx2, ny2, slope2, feature2 = nearest(
            shape, profile(q, lens, ext, shape, alpha), rho, points[i, 2]
        )
        out[i, 0], out[i, 1], out[i, 2], out[i, 3], out[i, 4] = g, nx, ny, slope, feature
        out[i, 5], out[i, 6], out[i, 7], out[i, 8], out[i, 9] = g2, nx2, ny2, slope2, feature2
    return out


@parallel_jit
def flow_batch(hull: PosedHull, points: FloatArray, p: FlowTuple) -> tuple[FloatArray, FloatArray, np.ndarray]:
    """:func:`point_flow` at the rows of ``points`` (N, 3): velocities (N, 3) [m/s],
    ``[Γ, η, γ]`` (N, 3) and regions (N,)."""
    q, lens, ext, shape = hull
    n = points.shape[0]
    velocity = np.zeros((n, 3))
    values = np.zeros((n, 3))
    region = np.zeros(n, dtype=np.int64)
    for i in prange(n):
        v1, v2, v3, r, g, e, angle = point_flow(q, lens, ext, shape, points[i, 0], points[i, 1], points[i, 2], p)
        velocity[i, 0], velocity[i, 1], velocity[i, 2] = v1, v2, v3
        values[i, 0], values[i, 1], values[i, 2] = g, e, angle
        region[i] = r
    return velocity, values, region


@parallel_jit
def extent_batch(
    hull: PosedHull,
    centres: FloatArray,
    axes: FloatArray,
    offsets: FloatArray,
    flows: FloatArray,
    skin: float,
    margin: float,
    spins: FloatArray,
    compensated: bool,
    passes: int,
) -> tuple[FloatArray, FloatArray]:
    """:func:`extent_flow` for the rows of ``centres``, ``axes``, ``flows``, ``spins`` (N, 3)."""
    q, lens, ext, shape = hull
    n = centres.shape[0]
    out = np.zeros((n, 3))
    lowest = np.zeros(n)
    for i in prange(n):
        g1, g2, g3, g = extent_flow(
            q, lens, ext, shape, centres[i], axes[i], offsets, flows[i], skin, margin, spins[i], compensated, passes
        )
        out[i, 0], out[i, 1], out[i, 2], lowest[i] = g1, g2, g3, g
    return out, lowest


# --- the controller's tick (Algorithm 1) ----------------------------------------------------


@jit
def nearest_desired_rotation(rotation: FloatArray, desired: FloatArray) -> FloatArray:
    """``ᴴR_d R_z(φ*)``: of the desired orientations of an object symmetric about its own ``z``
    axis (a cylinder, Assumption 1), the one nearest to ``ᴴR_O``.

    With ``M = ᴴR_dᵀ ᴴR_O`` the error angle of ``ᴴR_O (ᴴR_d R_z(φ))ᵀ`` is smallest where
    ``tr(M R_z(-φ)) = (M₀₀ + M₁₁) cos φ + (M₁₀ - M₀₁) sin φ + M₂₂`` is largest, at
    ``φ* = atan2(M₁₀ - M₀₁, M₀₀ + M₁₁)``. The regulator of Eq. (20) toward it then only tilts
    the object's axis onto the desired one and never turns the hand about that axis (ours).
    """
    m = desired.T @ rotation
    phi = math.atan2(m[1, 0] - m[0, 1], m[0, 0] + m[1, 1])
    c, s = math.cos(phi), math.sin(phi)
    spin = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    result: FloatArray = desired @ spin
    return result


@jit
def angular_velocity(
    rotation: FloatArray, desired: FloatArray, g: FloatArray, symmetric: bool
) -> tuple[float, float, float]:
    """``ω_r = vee(asym(ᴴR_O ᴴR_dᵀ G))`` [rad/s] in ``{H}`` (Eq. (20)), ``G = ½ tr(K) I - K``,
    ``asym(M) = ½ (M - Mᵀ)``; with ``symmetric`` toward :func:`nearest_desired_rotation`."""
    rd = nearest_desired_rotation(rotation, desired) if symmetric else desired
    e = rotation @ (rd.T @ g)
    return 0.5 * (e[2, 1] - e[1, 2]), 0.5 * (e[0, 2] - e[2, 0]), 0.5 * (e[1, 0] - e[0, 1])


@jit
def closing_ratio(e1: float, e2: float, e3: float, gain: FloatArray) -> float:
    """``ε = exp(-x̃ᵀ Q_f x̃)`` of Eq. (33), ``x̃ = x - x*`` [m], ``Q_f = diag(gain)`` [1/m²]."""
    return math.exp(-(gain[0] * e1 * e1 + gain[1] * e2 * e2 + gain[2] * e3 * e3))


@jit
def closing_batch(errors: FloatArray, gain: FloatArray) -> FloatArray:
    """:func:`closing_ratio` at the rows of ``errors`` (N, 3)."""
    out = np.empty(errors.shape[0])
    for i in range(errors.shape[0]):
        out[i] = closing_ratio(errors[i, 0], errors[i, 1], errors[i, 2], gain)
    return out


@jit
def finger_targets(epsilon: float, hand_cage: FloatArray, power_grasp: FloatArray) -> FloatArray:
    """``q_{f,r} = ε q_{f,d} + (1 - ε) q_{f,o}`` [rad], Eq. (32)."""
    result: FloatArray = epsilon * power_grasp + (1.0 - epsilon) * hand_cage
    return result


@jit
def references(
    x: FloatArray,
    flow: FloatArray,
    w: tuple[float, float, float],
    object_twist: FloatArray,
    compensate: bool,
    max_linear: float,
    max_angular: float,
    z_star: float,
    gain: FloatArray,
    hand_cage: FloatArray,
    power_grasp: FloatArray,
) -> tuple[FloatArray, bool, float, FloatArray]:
    """Hand and finger references for the object flow ``f`` (Eq. (19)-(21), (32)-(33)):
    ``χ_r = [v; ω] + χ_o`` with ``v = -f`` (``- ω × x`` with ``compensate``), ``χ_o`` clipped to
    ``MAX_OBJECT_TWIST`` per element, scaled as a whole into the speed bounds;
    ``(twist, saturated, ε, q_{f,r})``."""
    x1, x2, x3 = x[0], x[1], x[2]
    w1, w2, w3 = w
    v1, v2, v3 = -flow[0], -flow[1], -flow[2]
    if compensate:  # v - ω × x
        v1 -= w2 * x3 - w3 * x2
        v2 -= w3 * x1 - w1 * x3
        v3 -= w1 * x2 - w2 * x1
    twist = np.empty(6)
    twist[0], twist[1], twist[2], twist[3], twist[4], twist[5] = v1, v2, v3, w1, w2, w3
    for i in range(6):
        twist[i] += min(max(object_twist[i], -MAX_OBJECT_TWIST), MAX_OBJECT_TWIST)
    # one factor for the whole twist keeps the object's relative motion along f_t
    linear = math.sqrt(twist[0] * twist[0] + twist[1] * twist[1] + twist[2] * twist[2])
    angular = math.sqrt(twist[3] * twist[3] + twist[4] * twist[4] + twist[5] * twist[5])
    scale = min(1.0, max_linear / max(linear, 1e-300), max_angular / max(angular, 1e-300))
    saturated = scale < 1.0
    if saturated:
        twist *= scale
    epsilon = closing_ratio(x1, x2, x3 - z_star, gain)
    return twist, saturated, epsilon, finger_targets(epsilon, hand_cage, power_grasp)


@jit
def posed_joints(index: np.ndarray, offsets: FloatArray, q: FloatArray, low: float, high: float) -> FloatArray:
    """The knots' estimated joints ``q̂^k = clip(q[index_k] + offsets_k, q_min, q_max)`` (K, 3)
    [rad] (App. A.2); a knot whose ``index`` row is -1 has no finger (``q̂ = q_min``)."""
    out = np.full(offsets.shape, low)
    for k in range(index.shape[0]):
        if index[k, 0] < 0:
            continue
        for i in range(3):
            out[k, i] = min(max(q[index[k, i]] + offsets[k, i], low), high)
    return out


@jit
def _finite(values: FloatArray) -> bool:
    for v in values.flat:
        if not math.isfinite(v):
            return False
    return True


def step_constants(
    params: Any, m: float, w: float, g: FloatArray, axis_offsets: FloatArray
) -> tuple[np.ndarray, FloatArray, tuple[int, int, int, bool, bool]]:
    """What :func:`step` takes of a :class:`fingerflow.params.FingerFlowParams` that never
    changes between ticks, packed: the knots' finger indices (K, 3), one float array
    ``[m, w, r_p, h, q_min, q_max | ᴴR_d | G | Q_f | r_o, v_max, ω_max | knot angles (K + 1) |
    offsets (K, 3) | lengths (K, 3) | axis offsets (A) | q_{f,o} | q_{f,d}]`` and the sizes and
    flags ``(K, n_fingers, A, symmetric, compensate)``."""
    h = params.hull
    floats = np.concatenate(
        [
            [m, w, h.palm_radius, h.palm_height, h.joint_min, h.joint_max],
            np.ravel(params.desired_rotation), np.ravel(g), params.finger_gain,
            [params.object_radius, params.max_linear_speed, params.max_angular_speed],
            h.knot_ext, np.ravel(h.knot_offsets), np.ravel(h.knot_lengths), axis_offsets,
            params.hand_cage, params.power_grasp,
        ]
    ).astype(np.float64)  # fmt: skip
    sizes = (
        len(h.knots),
        h.n_finger_joints,
        len(axis_offsets),
        params.object_symmetry == "axis",
        bool(params.compensate_rotation),
    )
    return h.knot_index, floats, sizes


@jit
def step(
    index: np.ndarray,
    floats: FloatArray,
    sizes: tuple[int, int, int, bool, bool],
    p: FlowTuple,
    q: FloatArray,
    position: FloatArray,
    rotation: FloatArray,
    object_twist: FloatArray,
) -> tuple[int, int, FloatArray]:
    """One tick of :meth:`fingerflow.controller.FingerFlow.step` (constants packed by
    :func:`step_constants`): the hull posed at ``q``, the flow at the object's ``position``, the
    capsule's correction (none for the paper's object, ``A = 0``), Eq. (20) and the references.

    Returns ``(status, region, result)``, ``result`` = ``[twist (6) | q_{f,r} (n) | f (3) |
    object axis (3) | Γ, η, γ, ε, saturated]``; ``status`` 1: an input is not finite, 2:
    ``rotation`` is not a rotation (to 1e-9), and nothing is computed. An object farther than
    ``FAR_DISTANCE`` is taken at that distance in its direction; the object's twist is
    clipped to ``MAX_OBJECT_TWIST``.
    """
    count, fingers, axial, symmetric, compensate = sizes
    form = floats[0:6]
    desired = floats[6:15].reshape(3, 3)
    g = floats[15:24].reshape(3, 3)
    gain = floats[24:27]
    skin, max_linear, max_angular = floats[27], floats[28], floats[29]
    at = 30
    ext = floats[at : at + count + 1]
    at += count + 1
    offsets = floats[at : at + 3 * count].reshape(count, 3)
    at += 3 * count
    lengths = floats[at : at + 3 * count].reshape(count, 3)
    at += 3 * count
    axis_offsets = floats[at : at + axial]
    at += axial
    hand_cage = floats[at : at + fingers]
    power_grasp = floats[at + fingers : at + 2 * fingers]
    passes = PROJECTION_PASSES
    empty = np.zeros(0)
    if not (_finite(q) and _finite(position) and _finite(rotation) and _finite(object_twist)):
        return 1, 0, empty
    size = 0.0
    for v in rotation.flat:
        size = max(size, abs(v))
    if size > 2.0:  # not a rotation: checked without overflow
        return 2, 0, empty
    error = 0.0
    for i in range(3):
        for j in range(3):
            dot = rotation[0, i] * rotation[0, j] + rotation[1, i] * rotation[1, j] + rotation[2, i] * rotation[2, j]
            error = max(error, abs(dot - (1.0 if i == j else 0.0)))
    if error > 1e-9:
        return 2, 0, empty
    x = position.copy()
    largest = max(abs(x[0]), abs(x[1]), abs(x[2]))
    if largest > FAR_DISTANCE:  # same direction, at FAR_DISTANCE (computed without overflow)
        u1, u2, u3 = x[0] / largest, x[1] / largest, x[2] / largest
        scale = FAR_DISTANCE / math.sqrt(u1 * u1 + u2 * u2 + u3 * u3)
        x[0], x[1], x[2] = u1 * scale, u2 * scale, u3 * scale
    joints = posed_joints(index, offsets, q, form[4], form[5])
    shape = (form[0], form[1], form[2], form[3])
    v1, v2, v3, region, gamma, e, angle = point_flow(joints, lengths, ext, shape, x[0], x[1], x[2], p)
    w = angular_velocity(rotation, desired, g, symmetric)
    flow = np.empty(3)
    flow[0], flow[1], flow[2] = v1, v2, v3
    axis = rotation[:, 2].copy()
    if axis_offsets.shape[0]:
        spin = np.empty(3)
        spin[0], spin[1], spin[2] = w
        f1, f2, f3, _ = extent_flow(
            joints, lengths, ext, shape, x, axis, axis_offsets, flow, skin, p[8], spin, compensate, passes
        )
        flow[0], flow[1], flow[2] = f1, f2, f3
    twist, saturated, epsilon, targets = references(
        x, flow, w, object_twist, compensate, max_linear, max_angular, p[2], gain, hand_cage, power_grasp
    )
    result = np.empty(6 + fingers + 11)
    result[0:6] = twist
    result[6 : 6 + fingers] = targets
    at = 6 + fingers
    result[at : at + 3] = flow
    result[at + 3 : at + 6] = axis
    result[at + 6], result[at + 7], result[at + 8] = gamma, e, angle
    result[at + 9], result[at + 10] = epsilon, 1.0 if saturated else 0.0
    return 0, region, result


@parallel_jit
def profile_batch(hull: PosedHull, alphas: FloatArray, z_star: float) -> FloatArray:
    """:func:`profile` at each of ``alphas`` (N,), with :func:`cone_direction` for ``z* = (0,
    z_star)`` and :func:`tangent_point` appended: (N, 23), the profile's 18 floats, ``d_1``,
    ``p_t`` and whether ``s_1`` touches the hull (1 or 0)."""
    q, lens, ext, shape = hull
    n = alphas.shape[0]
    out = np.zeros((n, 23))
    for i in prange(n):
        prof = profile(q, lens, ext, shape, alphas[i])
        for k in range(18):
            out[i, k] = prof[k]
        out[i, 18], out[i, 19] = cone_direction(shape, prof, z_star)
        ptx, pty, touches = tangent_point(shape, prof, z_star)
        out[i, 20], out[i, 21], out[i, 22] = ptx, pty, 1.0 if touches else 0.0
    return out
