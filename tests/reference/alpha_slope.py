"""Version 0.3.0's alpha slope, vectorised (the oracle of tests/test_kernel.py)."""

from __future__ import annotations

import numpy as np

from fingerflow._checks import FloatArray
from tests.reference.profile import Profile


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
