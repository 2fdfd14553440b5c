"""The 3-D hand hull ``D``: a surface of revolution of the planar tree about ``x3`` (Def. 1).

A :class:`HandHull` is posed for one finger configuration and one object radius. It answers
``contains`` (inside the extended solid ``D^f``), ``gamma`` (the metric of Eq. (B.15): 1 on
the boundary ``D^b``, below 1 inside), ``normal`` (outward, unit, ``∇Γ/|∇Γ|`` in 3-D with its
azimuthal part), ``nearest`` (the nearest primitive and the runner-up), ``profile`` (the planar
trees at given angles) and ``mesh`` (triangles of the surface, for drawing). Point queries take
rows of an (N, 3) array in the hand frame ``{H}`` [m] and run :mod:`fingerflow.kernel`'s
one-point functions in a parallel loop: the same code the controller runs for its one point.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fingerflow._checks import FloatArray, as_array
from fingerflow.hull_params import HullParams
from fingerflow.kernel import PosedHull, hull_batch, nearest_batch, profile_batch
from fingerflow.profile import Profile, inflation_factor, knot_joints


@dataclass(frozen=True)
class Nearest:
    """Metric, outward normal in the meridian plane and slope ``|∇_z Γ|`` [1/m] of the nearest
    primitive (arrays (N,)), and the same for the runner-up in ``second`` (whose own ``second``
    is None)."""

    gamma: FloatArray
    nx: FloatArray
    ny: FloatArray
    slope: FloatArray
    feature: np.ndarray
    second: Nearest | None = None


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
        shape = (self.m, self.half_width, float(params.palm_radius), float(params.palm_height))
        self.posed: PosedHull = (self.knot_joints, params.knot_lengths.astype(np.float64), params.knot_ext, shape)

    @property
    def half_width(self) -> float:
        """Extended half-thickness ``w = ½ m l_{w,0}`` [m]."""
        return 0.5 * self.m * self.params.thickness

    def profile(self, alpha: FloatArray, z_star: float = 0.0) -> Profile:
        """Planar trees at the angles ``alpha`` (N,) [rad] (Eq. (A.8)-(A.15)), with the cone's
        border ``s_1`` from ``z* = (0, z_star)`` (App. B.2)."""
        angles = np.ascontiguousarray(np.atleast_1d(np.asarray(alpha, dtype=np.float64)))
        rows = profile_batch(self.posed, angles, float(z_star))
        return Profile.of_rows(rows, self.half_width, self.params.palm_radius, self.params.palm_height)

    def nearest(self, points: FloatArray) -> Nearest:
        """The nearest primitive and the runner-up (App. B.4) at (N, 3) points."""
        out = nearest_batch(self.posed, _rows(points))
        second = Nearest(out[:, 5], out[:, 6], out[:, 7], out[:, 8], out[:, 9].astype(np.int64))
        return Nearest(out[:, 0], out[:, 1], out[:, 2], out[:, 3], out[:, 4].astype(np.int64), second)

    def gamma(self, points: FloatArray) -> FloatArray:
        """``Γ`` of Eq. (B.15) at (N, 3) points: 1 on the boundary, < 1 inside."""
        result: FloatArray = hull_batch(self.posed, _rows(points), False)[:, 0]
        return result

    def contains(self, points: FloatArray) -> np.ndarray:
        """True where a point lies strictly inside the extended solid ``D^f`` (Γ < 1)."""
        return self.gamma(points) < 1.0

    def normal(self, points: FloatArray) -> FloatArray:
        """Outward unit normal (N, 3) in ``{H}``: ``∇Γ/|∇Γ|`` of the nearest primitive, with the
        part along ``ê_α`` where the profile changes with ``α`` (:func:`fingerflow.kernel.surface_normal`)."""
        result: FloatArray = hull_batch(self.posed, _rows(points), True)[:, 1:]
        return result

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


def _rows(points: FloatArray) -> FloatArray:
    """(N, 3) finite points as a contiguous float array (the kernels' input)."""
    return np.ascontiguousarray(as_array("points", points, (None, 3)))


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
