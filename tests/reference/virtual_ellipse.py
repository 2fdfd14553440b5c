"""Version 0.3.0's virtual ellipse, vectorised (the oracle of tests/test_kernel.py)."""

from __future__ import annotations

import numpy as np

from fingerflow._checks import FloatArray
from tests.reference.profile import Profile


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
