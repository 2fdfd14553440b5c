"""The semi-tangent flow at one point in plain Python floats: the fast path of ``FingerFlow.step``.

numpy's per-call overhead dominates when a control tick evaluates a single point, so the
same equations as :mod:`fingerflow.profile`, :mod:`fingerflow.hull` and :mod:`fingerflow.flow`
are written here once more for scalars, line for line; ``tests/test_point.py`` checks that both
give the same flow, region and diagnostics on random points, seams included. The vectorised
modules are the reference: change both together.
"""

from __future__ import annotations

import math
from bisect import bisect_right
from collections.abc import Sequence

from fingerflow.flow import FlowParams, Region
from fingerflow.hull_params import HullParams
from fingerflow.nearest import OVERLAP
from fingerflow.profile import inflation_factor

TWO_PI = 2.0 * math.pi
PackedProfile = tuple[float, ...]  # a posed profile packed in floats (see PointHull.profile)
Primitive = tuple[float, float, float, float, int]


class PointHull:
    """A hull posed at ``q_fingers`` for an object of radius ``object_radius`` [m], for
    single-point queries (the same hull as :class:`fingerflow.hull.HandHull`)."""

    def __init__(self, params: HullParams, q_fingers: Sequence[float], object_radius: float) -> None:
        lo, hi = params.joint_min, params.joint_max
        self._q = []
        for k in params.knots:
            if k.joints is None:
                self._q.append((lo, lo, lo))
            else:
                i, j, n = k.joints
                u, v, w = k.offsets
                a, b, c = q_fingers[i] + u, q_fingers[j] + v, q_fingers[n] + w
                self._q.append(
                    (
                        lo if a < lo else hi if a > hi else a,
                        lo if b < lo else hi if b > hi else b,
                        lo if c < lo else hi if c > hi else c,
                    )
                )
        self._l = [k.lengths for k in params.knots]
        self._ext = [*(k.alpha for k in params.knots), params.knots[0].alpha + TWO_PI]
        self._m = inflation_factor(params, object_radius)
        self.w = 0.5 * self._m * params.thickness
        self._r = params.palm_radius
        self._h = params.palm_height

    def _interval(self, alpha: float) -> tuple[int, int, float, float]:
        """``(k, k + 1 mod K, t, α_{k+1} - α_k)``, as :func:`fingerflow.interpolation.interval`."""
        ext = self._ext
        a = alpha % TWO_PI
        if a < ext[0]:
            a += TWO_PI
        k = min(max(bisect_right(ext, a) - 1, 0), len(self._q) - 1)
        span = ext[k + 1] - ext[k]
        return k, (k + 1) % len(self._q), (a - ext[k]) / span, span

    def profile(self, alpha: float) -> PackedProfile:
        """Joints ``p_0..p_2``, link directions, slab lengths and the tip ellipse at ``alpha``."""
        k, n, t, _ = self._interval(alpha)
        h = t * t * (3.0 - 2.0 * t)
        qk, qn, lk, ln = self._q[k], self._q[n], self._l[k], self._l[n]
        q1 = qk[0] + (qn[0] - qk[0]) * h
        q2 = qk[1] + (qn[1] - qk[1]) * h
        q3 = qk[2] + (qn[2] - qk[2]) * h
        l1 = lk[0] + (ln[0] - lk[0]) * h
        l2 = lk[1] + (ln[1] - lk[1]) * h
        l3 = lk[2] + (ln[2] - lk[2]) * h
        t1 = q1
        t2 = t1 + q2
        t3 = t2 + q3
        u1x, u1y, u2x, u2y, u3x, u3y = (
            math.cos(t1),
            math.sin(t1),
            math.cos(t2),
            math.sin(t2),
            math.cos(t3),
            math.sin(t3),
        )
        a3 = l3 * (0.5 * (self._m + 1.0))
        p0x, p0y = self._r, self._h
        p1x, p1y = p0x + l1 * u1x, p0y + l1 * u1y
        p2x, p2y = p1x + l2 * u2x, p1y + l2 * u2y
        s3 = 0.5 * a3
        return (
            p0x, p0y, p1x, p1y, p2x, p2y,
            u1x, u1y, u2x, u2y, u3x, u3y,
            l1, l2, s3,
            p2x + s3 * u3x, p2y + s3 * u3y, 0.5 * self._m * l3,
        )  # fmt: skip

    def nearest(self, prof: PackedProfile, zx: float, zy: float) -> tuple[Primitive, Primitive]:
        """The nearest primitive and the runner-up, each ``(Γ, n_x, n_y, |∇Γ|, feature)``, as
        :func:`fingerflow.nearest.nearest`."""
        w = self.w
        inv_w2 = 1.0 / (w * w)
        d = self._h - zy
        side = 1.0 if d >= 0.0 else -1.0
        palm = d * d * inv_w2 if zx <= self._r * (1.0 + OVERLAP) else math.inf
        best: Primitive = (palm, 0.0, -side, 2.0 * abs(d) * inv_w2, 0)
        second: Primitive = (math.inf, 0.0, -1.0, 0.0, -1)

        def offer(candidate: Primitive) -> None:
            nonlocal best, second
            if candidate[0] < best[0]:
                best, second = candidate, best
            elif candidate[0] < second[0]:
                second = candidate

        for j in range(3):
            px, py = prof[2 * j], prof[2 * j + 1]
            lx, ly = prof[6 + 2 * j], prof[7 + 2 * j]
            rx, ry = zx - px, zy - py
            r2 = rx * rx + ry * ry
            g = r2 * inv_w2
            if g < second[0]:
                r = math.sqrt(r2)
                offer((g, rx / r, ry / r, 2.0 * r * inv_w2, 2 * j + 1) if r > 0.0 else (g, 0.0, -1.0, 0.0, 2 * j + 1))
            t = (rx * lx + ry * ly) / prof[12 + j]
            d = rx * ly - ry * lx
            if -OVERLAP <= t <= 1.0 + OVERLAP:
                g = d * d * inv_w2
                if g < second[0]:
                    side = 1.0 if d >= 0.0 else -1.0
                    offer((g, side * ly, -side * lx, 2.0 * abs(d) * inv_w2, 2 * j + 2))
        lx, ly = prof[10], prof[11]
        tip_a = prof[17]
        rx, ry = zx - prof[15], zy - prof[16]
        s = rx * lx + ry * ly
        if s >= -OVERLAP * tip_a:
            h = rx * ly - ry * lx
            inv_a2 = 1.0 / (tip_a * tip_a)
            g = s * s * inv_a2 + h * h * inv_w2
            if g < second[0]:
                gs, gh = s * inv_a2, h * inv_w2
                gx, gy = gs * lx + gh * ly, gs * ly - gh * lx
                norm = math.hypot(gx, gy)
                offer((g, gx / norm, gy / norm, 2.0 * norm, 7) if norm > 0.0 else (g, lx, ly, 0.0, 7))
        return best, second

    def cone(self, prof: PackedProfile, z_star: float) -> tuple[float, float]:
        """``d_1``, as :func:`fingerflow.cone.cone_direction`."""
        w = self.w
        beta = math.pi
        for j in range(3):
            vx, vy = prof[2 * j], prof[2 * j + 1] - z_star
            dist = math.hypot(vx, vy)
            centre = math.atan2(vx, vy)
            half = math.asin(min(max(w / max(dist, 1e-300), 0.0), 1.0))
            beta = min(beta, _first_touch(centre - half, centre + half, dist <= w))
        lx, ly, tx, ty, ta = prof[10], prof[11], prof[15], prof[16], prof[17]
        rx, ry = -tx, z_star - ty
        ua = (rx * lx + ry * ly) / ta
        ub = (rx * ly - ry * lx) / w
        r2 = ua * ua + ub * ub
        inside = r2 <= 1.0
        r2s = 2.0 if inside else r2
        root = math.sqrt(r2s - 1.0)
        found = []
        for sign in (1.0, -1.0):
            qa = (ua - sign * root * ub) / r2s
            qb = (ub + sign * root * ua) / r2s
            px = tx + ta * qa * lx + w * qb * ly
            py = ty + ta * qa * ly - w * qb * lx
            found.append(math.atan2(px, py - z_star))
        beta = min(beta, _first_touch(min(found), max(found), inside))
        beta = min(max(beta, 0.0), 0.5 * math.pi)
        return math.sin(beta), math.cos(beta)

    def alpha_slope(self, alpha: float, prof: PackedProfile, zx: float, zy: float, feature: int) -> float:
        """As :func:`fingerflow.alpha_slope.alpha_slope` (``prof`` posed at ``alpha``)."""
        k, n, t, span = self._interval(alpha)
        rate = 6.0 * t * (1.0 - t) / span
        qk, qn, lk, ln = self._q[k], self._q[n], self._l[k], self._l[n]
        dt1 = (qn[0] - qk[0]) * rate
        dt2 = dt1 + (qn[1] - qk[1]) * rate
        dt3 = dt2 + (qn[2] - qk[2]) * rate
        dl1, dl2, dl3 = (ln[0] - lk[0]) * rate, (ln[1] - lk[1]) * rate, (ln[2] - lk[2]) * rate
        u1x, u1y, u2x, u2y, u3x, u3y = prof[6:12]
        l1, l2, half = prof[12], prof[13], prof[14]
        d1x, d1y = dl1 * u1x - l1 * dt1 * u1y, dl1 * u1y + l1 * dt1 * u1x
        d2x, d2y = d1x + dl2 * u2x - l2 * dt2 * u2y, d1y + dl2 * u2y + l2 * dt2 * u2x
        inv_w2 = 1.0 / (self.w * self.w)
        if feature == 7:
            m = self._m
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
        dpx, dpy = ((0.0, 0.0), (d1x, d1y), (d2x, d2y))[j]
        rx, ry = zx - prof[2 * j], zy - prof[2 * j + 1]
        if feature % 2:  # the disc at p_j
            return -2.0 * (rx * dpx + ry * dpy) * inv_w2
        lx, ly, dtheta = prof[6 + 2 * j], prof[7 + 2 * j], (dt1, dt2, dt3)[j]
        d = rx * ly - ry * lx
        dd = -(dpx * ly - dpy * lx) + (rx * lx + ry * ly) * dtheta
        return 2.0 * d * dd * inv_w2

    def virtual_normal(
        self, prof: PackedProfile, zx: float, zy: float, z_star: float, d1x: float, d1y: float, a1: float, a3: float
    ) -> tuple[float, float, bool]:
        """As :func:`fingerflow.virtual_ellipse.virtual_ellipse_normal`."""
        w = self.w
        lx, ly, tx, ty, a = prof[10], prof[11], prof[15], prof[16], prof[17]

        def to_u(vx: float, vy: float) -> tuple[float, float]:
            return (vx * lx + vy * ly) / a, (vx * ly - vy * lx) / w

        pa, pb = to_u(zx - tx, zy - ty)
        sa, sb = to_u(-tx, z_star - ty)
        da, db = to_u(d1x, d1y)
        va, vb = to_u(a1 * d1x, a3 * d1y)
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
        ta, tb = reach * db / dd, -reach * da / dd
        clockwise_p = (0.5 * math.pi - math.atan2(pb, pa)) % TWO_PI
        clockwise_t = (0.5 * math.pi - math.atan2(tb, ta)) % TWO_PI
        return gx / norm, gy / norm, touches and ok and clockwise_p <= clockwise_t

    def surface_normal(
        self, alpha: float, prof: PackedProfile, rho: float, x3: float, nx: float, ny: float, slope: float, feature: int
    ) -> tuple[float, float, float]:
        """``∇Γ/|∇Γ|`` in 3-D, as :meth:`fingerflow.hull.HandHull.surface_normal`."""
        azimuthal = 0.0
        if feature > 1:  # the palm and the disc at p_0 do not change with α
            azimuthal = self.alpha_slope(alpha, prof, rho, x3, feature) / max(rho, 1e-9)
        ca, sa = math.cos(alpha), math.sin(alpha)
        radial = slope * nx
        gx = radial * ca - azimuthal * sa
        gy = radial * sa + azimuthal * ca
        gz = slope * ny
        norm = math.sqrt(gx * gx + gy * gy + gz * gz)
        if norm <= 0.0:
            return nx * ca, nx * sa, ny
        return gx / norm, gy / norm, gz / norm


def _first_touch(low: float, high: float, contains: bool) -> float:
    if contains or (low <= 0.0 <= high):
        return 0.0
    return low if low > 0.0 else math.pi


def _eta(gamma: float, p: FlowParams) -> float:
    eta = 0.5 * (1.0 - math.tanh(p.sigma1 * (gamma - p.gamma0)))
    if p.eta_form == "paper":
        return eta
    return min(1.0, eta / (0.5 * (1.0 - math.tanh(p.sigma1 * (1.0 - p.gamma0)))))


def _barrier(gamma: float, slope: float, width: float) -> float:
    if width <= 0.0:
        return 1.0 if gamma <= 1.0 else 0.0
    return min(max(1.0 - (gamma - 1.0) / max(slope, 1e-12) / width, 0.0), 1.0)


def point_flow(
    hull: PointHull, x1: float, x2: float, x3: float, p: FlowParams
) -> tuple[tuple[float, float, float], Region, float, float, float]:
    """``(f_t(x), region, Γ, η, γ)`` at one point, as :func:`fingerflow.flow.semi_tangent_flow`."""
    alpha = math.atan2(x2, x1) % TWO_PI
    rho = math.hypot(x1, x2)
    prof = hull.profile(alpha)
    first, second = hull.nearest(prof, rho, x3)
    gamma, nx, ny, slope, feature = first
    eta = _eta(gamma, p)
    dz = x3 - p.attractor_height
    if x3 >= 0.0:
        fx, fy = -p.a1 * rho, -p.a3 * dz
        d1x, d1y = hull.cone(prof, p.attractor_height)
        across = d1x * dz - d1y * rho
        ca, sa = math.cos(alpha), math.sin(alpha)
        if across >= 0.0:
            return (fx * ca, fx * sa, fy), Region.CONE, gamma, eta, 0.0
        tx, ty = nx, ny
        if p.s1_continuity == "virtual_ellipse" and feature == 7:
            vx, vy, in_tip = hull.virtual_normal(prof, rho, x3, p.attractor_height, d1x, d1y, p.a1, p.a3)
            if in_tip:
                tx, ty = vx, vy
        ex, ey = -ty, tx
        gamma_0 = math.atan2(fx * ey - fy * ex, fx * ex + fy * ey)
        along = rho * d1x + dz * d1y
        d_s = abs(across) if along > 0.0 else math.hypot(rho, dz)
        d_h = hull.w * max(math.sqrt(max(gamma, 0.0)) - 1.0, 0.0)
        denominator = d_s + p.s1_blend * d_h
        beta = d_s / denominator if denominator > 0.0 else 1.0
        if p.s1_continuity == "virtual_ellipse":
            beta = 1.0
        angle = eta * beta * gamma_0
        if gamma < 1.0 and p.inside == "stop":
            return (0.0, 0.0, 0.0), Region.INSIDE, gamma, eta, angle
        c, s = math.cos(angle), math.sin(angle)
        vz1 = c * fx - s * fy
        vz2 = s * fx + c * fy
        inward = min(vz1 * nx + vz2 * ny, 0.0) * _barrier(gamma, slope, p.barrier)
        vz1 -= inward * nx
        vz2 -= inward * ny
        return (vz1 * ca, vz1 * sa, vz2), Region.PALMAR if gamma >= 1.0 else Region.INSIDE, gamma, eta, angle
    n3x, n3y, n3z = hull.surface_normal(alpha, prof, rho, x3, nx, ny, slope, feature)
    ns = math.hypot(n3x, n3z)
    esx, esz = (1.0, 0.0) if ns < 1e-12 else (-n3z / ns, n3x / ns)
    gx, gz = -p.a1 * x1, -p.a3 * dz
    angle = eta * math.atan2(gx * esz - gz * esx, gx * esx + gz * esz)
    if gamma < 1.0 and p.inside == "stop":
        return (0.0, 0.0, 0.0), Region.INSIDE, gamma, eta, angle
    c, s = math.cos(angle), math.sin(angle)
    v1 = c * gx - s * gz
    v3 = s * gx + c * gz
    v2 = -p.a1 * x2
    normal = n3y * v2 * min(1.0, 1.0 / max(gamma, 1e-12)) ** 2
    v1, v2, v3 = v1 - normal * n3x, v2 - normal * n3y, v3 - normal * n3z
    inward = min(v1 * n3x + v2 * n3y + v3 * n3z, 0.0) * _barrier(gamma, slope, p.barrier)
    v1, v2, v3 = v1 - inward * n3x, v2 - inward * n3y, v3 - inward * n3z
    g2, mx, my, slope2, feature2 = second
    weight = _barrier(g2, slope2, p.barrier)
    if weight > 0.0:
        mx, my, mz = hull.surface_normal(alpha, prof, rho, x3, mx, my, slope2, feature2)
        cos_ab = mx * n3x + my * n3y + mz * n3z
        room = 1.0 - cos_ab * cos_ab
        if room > 1e-3:  # normals ≥ 1.8° apart; else A's skin already holds B
            push = min(v1 * mx + v2 * my + v3 * mz, 0.0) * weight / room
            v1 -= push * (mx - cos_ab * n3x)
            v2 -= push * (my - cos_ab * n3y)
            v3 -= push * (mz - cos_ab * n3z)
    return (v1, v2, v3), Region.DORSAL if gamma >= 1.0 else Region.INSIDE, gamma, eta, angle
