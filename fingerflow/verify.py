"""Numerical check of Theorem 1 (convergence, O1) and Theorem 2 (no penetration, O2).

``ẋ = f_t(x)`` is integrated with RK4 from starts sampled uniformly in ``Ω = B(x*, c)``
outside the extended hull, for the hand cage and random finger configurations between the
cage and a fraction of the way to the power grasp, the hull held fixed. A trajectory
*converges* if it ends within ``tolerance`` of ``x*``; it *penetrates* if ``Γ`` ever falls
below ``1 - 1e-3`` or a state lies inside the hull.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import asdict, dataclass

import numpy as np

from fingerflow._checks import FloatArray
from fingerflow.controller import FingerFlow
from fingerflow.extent import axis_offsets, extent_flow_batch
from fingerflow.flow import semi_tangent_flow
from fingerflow.hull import HandHull

PENETRATION_MARGIN = 1e-3


@dataclass(frozen=True)
class Trajectories:
    """Outcome of integrating many starts: final states, smallest ``Γ`` met, inside flags."""

    starts: FloatArray
    final: FloatArray
    min_gamma: FloatArray
    entered: np.ndarray

    def distance(self, attractor: FloatArray) -> FloatArray:
        result: FloatArray = np.linalg.norm(self.final - attractor, axis=1)
        return result


def integrate(
    ff: FingerFlow, q_fingers: FloatArray, starts: FloatArray, duration: float = 10.0, dt: float = 2e-3
) -> Trajectories:
    """RK4 of ``ẋ = f_t(x)`` from every row of ``starts`` for ``duration`` [s] at step ``dt`` [s].

    With ``object_extent: capsule`` the object is the capsule held at ``ᴴR_d`` (its axis
    ``ᴴR_d e_3``; the orientation regulator converges faster than the translation), the flow
    is :func:`fingerflow.extent.extent_flow_batch`'s and ``Γ`` is the smallest over the axis."""
    hull = ff.hull(q_fingers)
    p = ff.params
    flow = p.flow
    capsule = p.object_extent == "capsule"
    axes = np.tile(p.desired_rotation[:, 2], (len(starts), 1))

    def field(points: FloatArray) -> tuple[FloatArray, FloatArray]:
        out = semi_tangent_flow(hull, points, flow)
        if not capsule:
            return out.velocity, out.gamma
        velocity, axis_gamma = extent_flow_batch(
            hull, points, axes, p.object_half_length, out.velocity, p.object_radius, p.flow.barrier
        )
        return velocity, np.minimum(out.gamma, axis_gamma)

    x = np.array(starts, dtype=float)
    min_gamma = np.full(len(x), np.inf)
    entered = np.zeros(len(x), dtype=bool)
    for _ in range(round(duration / dt)):
        k1, gamma = field(x)
        min_gamma = np.minimum(min_gamma, gamma)
        entered |= gamma < 1.0
        k2 = field(x + 0.5 * dt * k1)[0]
        k3 = field(x + 0.5 * dt * k2)[0]
        k4 = field(x + dt * k3)[0]
        x = x + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    last = field(x)[1]
    return Trajectories(
        starts=np.array(starts, dtype=float),
        final=x,
        min_gamma=np.minimum(min_gamma, last),
        entered=entered | (last < 1.0),
    )


def sample_starts(
    hull: HandHull, attractor: FloatArray, count: int, radius: float, rng: np.random.Generator
) -> FloatArray:
    """``count`` points uniform in ``B(x*, radius)`` outside the extended hull.

    A tenth of them (at least one) lie on the hand axis (``x1 = x2 = 0``), drawn uniformly in
    height within the ball; the rest in the ball's volume, so both sides of the dorsal
    plane are covered in proportion to their volume.
    """
    on_axis = max(1, count // 10)
    chosen: list[FloatArray] = []
    need = count - on_axis
    while need > 0:
        batch = rng.normal(size=(4 * need + 16, 3))
        batch *= (radius * rng.random(len(batch)) ** (1.0 / 3.0) / np.linalg.norm(batch, axis=1))[:, None]
        batch += attractor
        batch = batch[hull.gamma(batch) > 1.0 + PENETRATION_MARGIN][:need]
        chosen.append(batch)
        need -= len(batch)
    axis_points: list[FloatArray] = []
    need = on_axis
    while need > 0:
        heights = attractor[2] + radius * (2.0 * rng.random(4 * need + 16) - 1.0)
        batch = np.stack([np.zeros_like(heights), np.zeros_like(heights), heights], axis=1)
        batch = batch[hull.gamma(batch) > 1.0 + PENETRATION_MARGIN][:need]
        axis_points.append(batch)
        need -= len(batch)
    return np.concatenate(chosen + axis_points)


def sample_configurations(ff: FingerFlow, count: int, reach: float, rng: np.random.Generator) -> list[FloatArray]:
    """The hand cage, then ``count - 1`` configurations with each joint drawn uniformly
    between the cage and ``reach`` of the way to the power grasp (Eq. (32))."""
    cage, power = ff.params.hand_cage, ff.params.power_grasp
    configs = [cage.copy()]
    for _ in range(count - 1):
        configs.append(cage + reach * rng.random(cage.shape) * (power - cage))
    return configs


@dataclass(frozen=True)
class SweepReport:
    """Counts of a sweep (every figure the ``verify`` command prints)."""

    configurations: int
    starts_per_configuration: int
    trajectories: int
    converged: int
    penetrated: int
    dorsal_starts: int
    axis_starts: int
    max_final_distance_m: float
    min_gamma: float
    failures: list[dict[str, object]]

    def as_dict(self) -> dict[str, object]:
        return asdict(self)


def sweep(
    ff: FingerFlow,
    configurations: int,
    starts: int,
    seed: int | None = None,
    reach: float = 0.5,
    radius: float = 0.5,
    duration: float = 10.0,
    dt: float = 2e-3,
    tolerance: float = 1e-3,
    progress: Callable[[int, int, int, int], None] | None = None,
) -> SweepReport:
    """Run the O1/O2 sweep; ``seed=None`` draws fresh entropy. ``progress(done, total,
    converged, penetrated)`` is called after each configuration."""
    rng = np.random.default_rng(seed)
    attractor = ff.attractor
    converged = penetrated = dorsal = axis = 0
    worst, lowest = 0.0, np.inf
    failures: list[dict[str, object]] = []
    configs = sample_configurations(ff, configurations, reach, rng)
    for index, q in enumerate(configs):
        hull = ff.hull(q)
        x0 = sample_starts(hull, attractor, starts, radius, rng)
        if ff.params.object_extent == "capsule":  # starts where the whole capsule is clear
            x0 = _capsule_clear(ff, hull, x0, starts, radius, rng)
        result = integrate(ff, q, x0, duration, dt)
        dist = result.distance(attractor)
        ok = dist <= tolerance
        bad = result.entered | (result.min_gamma < 1.0 - PENETRATION_MARGIN)
        converged += int(ok.sum())
        penetrated += int(bad.sum())
        dorsal += int((x0[:, 2] < 0.0).sum())
        axis += int((np.hypot(x0[:, 0], x0[:, 1]) == 0.0).sum())
        worst = max(worst, float(dist.max()))
        lowest = min(lowest, float(result.min_gamma.min()))
        for i in np.flatnonzero(~ok | bad)[:20]:
            failures.append(
                {
                    "configuration": index,
                    "start": x0[i].tolist(),
                    "final_distance_m": float(dist[i]),
                    "min_gamma": float(result.min_gamma[i]),
                }
            )
        if progress is not None:
            progress(index + 1, len(configs), converged, penetrated)
    return SweepReport(
        configurations=len(configs),
        starts_per_configuration=starts,
        trajectories=len(configs) * starts,
        converged=converged,
        penetrated=penetrated,
        dorsal_starts=dorsal,
        axis_starts=axis,
        max_final_distance_m=worst,
        min_gamma=lowest,
        failures=failures,
    )


def _capsule_clear(
    ff: FingerFlow, hull: HandHull, x0: FloatArray, count: int, radius: float, rng: np.random.Generator
) -> FloatArray:
    """``count`` starts whose capsule at ``ᴴR_d`` lies outside the hull, drawn as ``x0`` was."""
    p = ff.params
    offsets = axis_offsets(p.object_half_length, p.object_radius)
    kept: list[FloatArray] = []
    batch = x0
    for _ in range(100):
        points = batch[:, None, :] + offsets[None, :, None] * p.desired_rotation[:, 2][None, None, :]
        clear = hull.gamma(points.reshape(-1, 3)).reshape(len(batch), -1).min(axis=1, initial=np.inf) >= 1.0
        kept.extend(batch[clear])
        if len(kept) >= count:
            break
        batch = sample_starts(hull, ff.attractor, count, radius, rng)
    return np.array(kept[:count])


def _relative_jump(ff: FingerFlow, q: FloatArray, below: FloatArray, above: FloatArray) -> FloatArray:
    """``|f(a) - f(b)| / max(|f(a)|, |f(b)|)`` for paired rows of points on either side of a seam."""
    fa = ff.object_flow_batch(below, q)
    fb = ff.object_flow_batch(above, q)
    scale = np.maximum(np.linalg.norm(fa, axis=1), np.linalg.norm(fb, axis=1))
    result: FloatArray = np.linalg.norm(fa - fb, axis=1) / np.maximum(scale, 1e-300)
    return result


def _meridian(alpha: FloatArray, z1: FloatArray, z2: FloatArray) -> FloatArray:
    return np.stack([z1 * np.cos(alpha), z1 * np.sin(alpha), z2], axis=1)


def seam_jumps(
    ff: FingerFlow, q_fingers: FloatArray, samples: int, rng: np.random.Generator, step: float = 1e-9
) -> dict[str, float]:
    """Largest relative jump of ``f_t`` across each seam, from points ``±step`` [m] apart.

    Seams: the tangent line ``s_1`` (Remark 5), the borders between the regions ``R_r``,
    ``R_c``, ``R_t`` on the back of the fingers and palm (App. A.4), the knot angles ``α_k``
    (App. A.2), and the dorsal plane ``x3 = 0`` (the paper's known discontinuity, Sec. 6.5).
    Points within 1 mm of another seam, or of the hull's skin (1 mm plus ``barrier``, by
    the first-order distance ``(Γ - 1)/|∇Γ|``), are left out: at the tangent point ``p_t``
    tangency and continuity across ``s_1`` cannot both hold, and the skin keeps tangency.
    """
    hull = ff.hull(q_fingers)
    w = hull.half_width
    z_star = ff.params.flow.attractor_height
    clearance = 1e-3 + ff.params.flow.barrier

    def clear(points: FloatArray) -> np.ndarray:
        near = hull.nearest(points)
        result: np.ndarray = (near.gamma - 1.0) / np.maximum(near.slope, 1e-12) > clearance
        return result

    out: dict[str, float] = {}

    # s_1: the half-line from z* along d_1
    alpha = rng.uniform(0.0, 2.0 * np.pi, samples)
    prof = hull.profile(alpha, z_star)
    d1x, d1y = prof.d1x, prof.d1y
    s = rng.uniform(1e-3, 0.5, samples)
    zx, zy = s * d1x, z_star + s * d1y
    nx, ny = d1y, -d1x  # points into R_1
    a = _meridian(alpha, zx - step * nx, zy - step * ny)
    b = _meridian(alpha, zx + step * nx, zy + step * ny)
    keep = clear(b) & (zx > 1e-3)
    out["s1"] = float(_relative_jump(ff, q_fingers, a[keep], b[keep]).max(initial=0.0))

    # borders of R_r / R_c / R_t on the back: lines along the outward normal at each joint,
    # and the perpendicular through the tip ellipse's centre
    alpha = rng.uniform(0.0, 2.0 * np.pi, samples)
    prof = hull.profile(alpha)
    border = rng.integers(0, 7, samples)
    angles = np.concatenate([np.zeros((samples, 1)), np.arctan2(prof.uy, prof.ux)], axis=1)
    rows = np.arange(samples)
    j = np.minimum(border // 2, 2)
    # joints p_j for border 2j (before) and 2j+1 (after); border 6 is the tip centre
    theta = angles[rows, np.minimum((border + 1) // 2, 3)]
    ox = np.where(border == 6, prof.tip_x, prof.px[rows, j])
    oy = np.where(border == 6, prof.tip_y, prof.py[rows, j])
    lx, ly = np.cos(theta), np.sin(theta)
    dist = rng.uniform(1e-3, 0.3, samples) + w
    zx, zy = ox + dist * ly, oy - dist * lx
    a = _meridian(alpha, zx - step * lx, zy - step * ly)
    b = _meridian(alpha, zx + step * lx, zy + step * ly)
    seam_free = (np.abs(zy) > 1e-3) & (zx > 1e-3) & clear(a)
    field = ff.object_flow_batch(a, q_fingers)
    keep = seam_free & np.isfinite(field).all(axis=1)
    out["region_borders"] = float(_relative_jump(ff, q_fingers, a[keep], b[keep]).max(initial=0.0))

    # knot angles
    knots = hull.params.knot_alphas
    alpha = knots[rng.integers(0, len(knots), samples)]
    z1 = rng.uniform(1e-3, 0.5, samples)
    z2 = z_star + rng.uniform(-0.5, 0.5, samples)
    a = _meridian(alpha - step / z1, z1, z2)
    b = _meridian(alpha + step / z1, z1, z2)
    keep = clear(a) & (np.abs(z2) > 1e-3)
    out["knots"] = float(_relative_jump(ff, q_fingers, a[keep], b[keep]).max(initial=0.0))

    # the dorsal plane x3 = 0
    alpha = rng.uniform(0.0, 2.0 * np.pi, samples)
    z1 = rng.uniform(1e-3, 0.5, samples)
    a = _meridian(alpha, z1, np.full(samples, -step))
    b = _meridian(alpha, z1, np.full(samples, step))
    keep = clear(a)
    jumps = _relative_jump(ff, q_fingers, a[keep], b[keep])
    out["dorsal_plane_max"] = float(jumps.max(initial=0.0))
    out["dorsal_plane_median"] = float(np.median(jumps)) if jumps.size else 0.0
    return out
