"""Version 0.3.0's nearest, vectorised (the oracle of tests/test_kernel.py)."""

from __future__ import annotations

import numpy as np

from fingerflow._checks import FloatArray
from fingerflow.hull import Nearest
from tests.reference.profile import Profile

# Neighbouring primitives agree on their shared perpendicular (same Γ, same normal); letting
# them overlap by a rounding error keeps points exactly on it from falling between both.
OVERLAP = 1e-9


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
    gam[0] = np.where(zx <= profile.palm_radius * (1.0 + OVERLAP), d * d * inv_w2, np.inf)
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
        gam[col] = np.where((t >= -OVERLAP) & (t <= 1.0 + OVERLAP), d * d * inv_w2, np.inf)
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
    gam[7] = np.where(s >= -OVERLAP * profile.tip_a, s * s * inv_a2 + h * h * inv_w2, np.inf)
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
