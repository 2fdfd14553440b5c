"""The 3-D hand hull ``D``: a surface of revolution of the planar tree about ``x3`` (Def. 1).

A :class:`HandHull` is posed for one finger configuration and one object radius. It answers
``contains`` (inside the extended solid ``D^f``), ``gamma`` (the metric of Eq. (B.15): 1 on
the boundary ``D^b``, below 1 inside), ``normal`` (outward, unit) and ``mesh`` (triangles of
the surface, for drawing). All point queries are vectorised over rows of an (N, 3) array
given in the hand frame ``{H}`` [m].
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import TypeVar

import numpy as np

from fingerflow._checks import FloatArray, as_array
from fingerflow.alpha_slope import alpha_slope
from fingerflow.hull_params import HullParams
from fingerflow.interpolation import interpolate, interpolate_slope
from fingerflow.nearest import Nearest, nearest
from fingerflow.profile import Feature, Profile, build_profile, inflation_factor, knot_joints

_T = TypeVar("_T")


def rows_of(value: _T, rows: np.ndarray) -> _T:
    """Some rows of a dataclass of per-point arrays (nested dataclasses dropped)."""
    fields = {f.name: getattr(value, f.name) for f in dataclasses.fields(value)}  # type: ignore[arg-type]
    taken = {
        k: (v[rows] if isinstance(v, np.ndarray) else None if dataclasses.is_dataclass(v) else v)
        for k, v in fields.items()
    }
    return type(value)(**taken)


@dataclass(frozen=True)
class MeridianPoints:
    """Points in cylindrical coordinates: ``α`` [rad], ``ρ`` [m] from the axis, ``x3`` [m]."""

    alpha: FloatArray
    rho: FloatArray
    x3: FloatArray

    @staticmethod
    def of(points: FloatArray) -> MeridianPoints:
        """Eq. (14): ``α = mod(atan2(x2, x1), 2π)``, ``z = (ρ, x3)``."""
        return MeridianPoints(
            alpha=np.mod(np.arctan2(points[:, 1], points[:, 0]), 2.0 * np.pi),
            rho=np.hypot(points[:, 0], points[:, 1]),
            x3=points[:, 2],
        )


class HandHull:
    """The hand hull posed at finger joints ``q_fingers`` for an object of radius ``r_o``.

    Args:
        params: the hull's parameters.
        q_fingers: finger-joint vector (``params.n_finger_joints``,) [rad].
        object_radius: ``r_o`` [m]; 0 gives the non-inflated hull (``m = 1``).
    """

    def __init__(self, params: HullParams, q_fingers: FloatArray, object_radius: float) -> None:
        q = as_array("q_fingers", q_fingers, (params.n_finger_joints,))
        if not (np.isfinite(object_radius) and object_radius >= 0.0):
            raise ValueError(f"object_radius must be finite and >= 0, got {object_radius!r}")
        self.params = params
        self.object_radius = float(object_radius)
        self.m = inflation_factor(params, self.object_radius)
        self.knot_joints = knot_joints(params, q)
        self._knot_alpha = params.knot_alphas
        self._knot_table = np.concatenate([self.knot_joints, params.knot_lengths], axis=1)

    @property
    def half_width(self) -> float:
        """Extended half-thickness ``w = ½ m l_{w,0}`` [m]."""
        return 0.5 * self.m * self.params.thickness

    def profile(self, alpha: FloatArray) -> Profile:
        """Planar trees at the angles ``alpha`` (N,) [rad] (Eq. (A.8)-(A.15))."""
        table = interpolate(alpha, self._knot_alpha, self._knot_table)
        return build_profile(self.params, self.m, table[:, :3], table[:, 3:])

    def nearest(self, points: FloatArray) -> tuple[MeridianPoints, Profile, Nearest]:
        """Cylindrical coordinates, planar trees and nearest primitives of (N, 3) points."""
        mer = MeridianPoints.of(points)
        prof = self.profile(mer.alpha)
        return mer, prof, nearest(prof, mer.rho, mer.x3)

    def gamma(self, points: FloatArray) -> FloatArray:
        """``Γ`` of Eq. (B.15) at (N, 3) points: 1 on the boundary, < 1 inside."""
        pts = as_array("points", points, (None, 3))
        return self.nearest(pts)[2].gamma

    def contains(self, points: FloatArray) -> np.ndarray:
        """True where a point lies strictly inside the extended solid ``D^f`` (Γ < 1)."""
        return self.gamma(points) < 1.0

    def normal(self, points: FloatArray) -> FloatArray:
        """Outward unit normal (N, 3) in ``{H}``: ``∇Γ/|∇Γ|`` of the nearest primitive."""
        pts = as_array("points", points, (None, 3))
        mer, prof, near = self.nearest(pts)
        return self.surface_normal(mer, prof, near)

    def surface_normal(self, mer: MeridianPoints, prof: Profile, near: Nearest) -> FloatArray:
        """``∇Γ/|∇Γ|`` (N, 3) in 3-D: the planar gradient plus its azimuthal part.

        ``∇Γ = ∂Γ/∂ρ ê_ρ + (1/ρ) ∂Γ/∂α ê_α + ∂Γ/∂x3 ê_3``; the profile changes with ``α``
        (Eq. (A.8)-(A.9)), so a point that moves in ``α`` sees the hull's slope in ``α``. The
        ``α``-derivative is that of the nearest primitive's ``Γ_i`` at fixed ``(ρ, x3)``
        (:func:`fingerflow.alpha_slope.alpha_slope`; the interpolation is C¹ in ``α``).
        """
        azimuthal = np.zeros_like(mer.rho)
        rows = np.flatnonzero(near.feature > Feature.JOINT_0)
        if rows.size:
            slope = interpolate_slope(mer.alpha[rows], self._knot_alpha, self._knot_table)
            posed = rows_of(prof, rows)
            gamma_slope = alpha_slope(
                posed, slope[:, :3], slope[:, 3:], self.m, mer.rho[rows], mer.x3[rows], near.feature[rows]
            )
            azimuthal[rows] = gamma_slope / np.maximum(mer.rho[rows], 1e-9)
        ca, sa = np.cos(mer.alpha), np.sin(mer.alpha)
        radial = near.slope * near.nx
        gx = radial * ca - azimuthal * sa
        gy = radial * sa + azimuthal * ca
        gz = near.slope * near.ny
        norm = np.sqrt(gx * gx + gy * gy + gz * gz)
        flat = norm <= 0.0
        norm = np.where(flat, 1.0, norm)
        nx = np.where(flat, near.nx * ca, gx / norm)
        ny = np.where(flat, near.nx * sa, gy / norm)
        nz = np.where(flat, near.ny, gz / norm)
        return np.stack([nx, ny, nz], axis=1)

    def outline(self, alpha: float, samples: int = 12) -> FloatArray:
        """Closed boundary polyline (M, 2) of the planar hull at ``alpha``, as ``(ρ, x3)``.

        Traced around the tree: the palm's back from the axis, the arc of each joint disc
        and each link's back, the tip ellipse, then the palmar side back to the axis with
        the links' offset lines meeting at the concave corners.
        """
        p = self.profile(np.array([float(alpha)]))
        w = p.half_width
        px, py, ux, uy = p.px[0], p.py[0], p.ux[0], p.uy[0]
        angles = np.concatenate([[0.0], np.arctan2(uy, ux)])
        # directions of the back (outward) normals: angle - π/2
        back: list[tuple[float, float]] = [(0.0, p.palm_height - w)]
        for j in range(3):
            a0, a1 = angles[j] - 0.5 * np.pi, angles[j + 1] - 0.5 * np.pi
            for a in np.linspace(a0, a1, samples):
                back.append((px[j] + w * np.cos(a), py[j] + w * np.sin(a)))
        tx, ty, ta = p.tip_x[0], p.tip_y[0], p.tip_a[0]
        lx, ly = ux[2], uy[2]
        for phi in np.linspace(0.0, np.pi, 2 * samples + 1):
            s, h = ta * np.sin(phi), w * np.cos(phi)
            back.append((tx + s * lx + h * ly, ty + s * ly - h * lx))
        # palmar side: offset lines of link 3 (to the tip centre), 2, 1 and the palm
        front: list[tuple[float, float]] = []
        offsets = [(px[j] - w * uy[j], py[j] + w * ux[j], ux[j], uy[j]) for j in range(3)]
        palm = (0.0, p.palm_height + w, 1.0, 0.0)
        lines = [palm, *offsets]
        for j in range(3, 0, -1):
            front.append(_intersect(lines[j], lines[j - 1]))
        front.append((0.0, p.palm_height + w))
        return np.array(back + front)

    def mesh(self, n_alpha: int = 72, samples: int = 12) -> tuple[FloatArray, np.ndarray]:
        """Triangulated surface of revolution: vertices (V, 3) [m] in ``{H}``, triangles (T, 3)."""
        alphas = np.linspace(0.0, 2.0 * np.pi, n_alpha, endpoint=False)
        rings = [self.outline(a, samples) for a in alphas]
        m = rings[0].shape[0]
        vertices = np.concatenate(
            [
                np.stack([r[:, 0] * np.cos(a), r[:, 0] * np.sin(a), r[:, 1]], axis=1)
                for a, r in zip(alphas, rings, strict=True)
            ]
        )
        i = np.arange(n_alpha)[:, None]
        k = np.arange(m - 1)[None, :]
        a = i * m + k
        b = ((i + 1) % n_alpha) * m + k
        tri = np.concatenate(
            [np.stack([a, b, a + 1], axis=-1).reshape(-1, 3), np.stack([a + 1, b, b + 1], axis=-1).reshape(-1, 3)]
        )
        return vertices, tri


def _intersect(
    first: tuple[float, float, float, float], second: tuple[float, float, float, float]
) -> tuple[float, float]:
    """Intersection of two lines given as (point x, point y, direction x, direction y)."""
    ax, ay, dx, dy = first
    bx, by, ex, ey = second
    det = dx * ey - dy * ex
    if abs(det) < 1e-12:
        return (ax, ay)
    t = ((bx - ax) * ey - (by - ay) * ex) / det
    return (ax + t * dx, ay + t * dy)
