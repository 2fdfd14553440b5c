"""Version 0.3.0's hull, vectorised (the oracle of tests/test_kernel.py)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import TypeVar

import numpy as np

from fingerflow._checks import FloatArray, as_array
from fingerflow.hull import Nearest
from fingerflow.hull_params import HullParams
from fingerflow.profile import Feature, inflation_factor
from tests.reference.alpha_slope import alpha_slope
from tests.reference.interpolation import interpolate, interpolate_slope
from tests.reference.nearest import nearest
from tests.reference.profile import Profile, build_profile, knot_joints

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
