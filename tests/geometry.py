"""Test helpers: points on the hull's boundary found by bisection along rays."""

from __future__ import annotations

import numpy as np

from fingerflow.hull import HandHull, Nearest
from fingerflow.profile import Profile


def boundary_points(hull: HandHull, count: int, rng: np.random.Generator) -> np.ndarray:
    """Points just outside the boundary (``1 ≤ Γ ≤ 1 + 1e-12``): from a random point of the
    tree's skeleton, along a random direction in its half-plane, bisected on ``Γ = 1``."""
    alpha = rng.uniform(0.0, 2.0 * np.pi, count)
    prof = hull.profile(alpha)
    seg = rng.integers(0, 4, count)
    t = rng.random(count)
    rows = np.arange(count)
    # skeleton: palm (0,h)->p0, then p0->p1, p1->p2, p2->tip centre
    sx = np.concatenate([np.zeros((count, 1)), prof.px], axis=1)
    sy = np.concatenate([np.full((count, 1), prof.palm_height), prof.py], axis=1)
    ex = np.concatenate([prof.px, prof.tip_x[:, None]], axis=1)
    ey = np.concatenate([prof.py, prof.tip_y[:, None]], axis=1)
    ox = sx[rows, seg] + t * (ex[rows, seg] - sx[rows, seg])
    oy = sy[rows, seg] + t * (ey[rows, seg] - sy[rows, seg])
    theta = rng.uniform(0.0, 2.0 * np.pi, count)
    dx, dy = np.cos(theta), np.sin(theta)

    def gamma(s: np.ndarray) -> np.ndarray:
        z1 = ox + s * dx
        z2 = oy + s * dy
        pts = np.stack([z1 * np.cos(alpha), z1 * np.sin(alpha), z2], axis=1)
        result: np.ndarray = hull.gamma(pts)
        return result

    lo = np.zeros(count)
    hi = np.full(count, 0.3)
    ok = (gamma(lo) < 1.0) & (gamma(hi) > 1.0) & (ox + hi * dx > 0.0)
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        inside = gamma(mid) < 1.0
        lo = np.where(inside, mid, lo)
        hi = np.where(inside, hi, mid)
    z1 = ox + hi * dx
    z2 = oy + hi * dy
    ok &= z1 > 1e-6
    pts = np.stack([z1 * np.cos(alpha), z1 * np.sin(alpha), z2], axis=1)
    result: np.ndarray = pts[ok]
    return result


def primitive_gamma(profile: Profile, zx: np.ndarray, zy: np.ndarray, feature: np.ndarray) -> np.ndarray:
    """``Γ_i(z)`` of one given primitive per row (Eq. (B.15)), its validity window ignored:
    the oracle for the finite differences that check :func:`fingerflow.kernel.alpha_slope`."""
    inv_w2 = 1.0 / (profile.half_width * profile.half_width)
    d = profile.palm_height - zy
    result = d * d * inv_w2
    for j in range(3):
        rx = zx - profile.px[:, j]
        ry = zy - profile.py[:, j]
        disc = (rx * rx + ry * ry) * inv_w2
        d = rx * profile.uy[:, j] - ry * profile.ux[:, j]
        result = np.where(feature == 2 * j + 1, disc, result)
        result = np.where(feature == 2 * j + 2, d * d * inv_w2, result)
    lx, ly = profile.ux[:, 2], profile.uy[:, 2]
    rx = zx - profile.tip_x
    ry = zy - profile.tip_y
    s = rx * lx + ry * ly
    h = rx * ly - ry * lx
    tip = s * s / (profile.tip_a * profile.tip_a) + h * h * inv_w2
    out: np.ndarray = np.where(feature == 7, tip, result)
    return out


def planar_nearest(hull: HandHull, alpha: np.ndarray, z1: np.ndarray, z2: np.ndarray) -> Nearest:
    """The nearest primitive at the planar points ``(z1 ≥ 0, z2)`` of the half-planes ``alpha``."""
    return hull.nearest(np.stack([z1 * np.cos(alpha), z1 * np.sin(alpha), z2], axis=1))
