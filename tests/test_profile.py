from __future__ import annotations

import numpy as np

from fingerflow import FingerFlow, kernel
from fingerflow.hull import Nearest
from fingerflow.profile import knot_joints
from tests.geometry import planar_nearest


def _one_knot(joints: np.ndarray, lengths: np.ndarray, m: float, ff: FingerFlow) -> kernel.PosedHull:
    """A posed hull whose every angle has the given joints and lengths (a single knot)."""
    p = ff.params.hull
    shape = (m, 0.5 * m * p.thickness, p.palm_radius, p.palm_height)
    return np.array([joints], dtype=float), np.array([lengths], dtype=float), np.array([0.0, 2 * np.pi]), shape


def test_interpolation_hits_the_knot_values_exactly(ff: FingerFlow, rng: np.random.Generator) -> None:
    p = ff.params.hull
    q = ff.params.hand_cage + rng.random(20) * (ff.params.power_grasp - ff.params.hand_cage)
    values = knot_joints(p, q)
    hull = ff.hull(q)
    for k, alpha in enumerate(p.knot_alphas):
        exact = kernel.profile(*_one_knot(values[k], p.knot_lengths[k], hull.m, ff), 0.0)
        assert kernel.profile(*hull.posed, float(alpha)) == exact
        assert kernel.profile(*hull.posed, float(alpha))[18:] == (0.0,) * 6  # flat at the knots
    # Table A.6: the middle finger's flexion joints at 0°, q_min at aux1/bottom/aux2
    assert np.array_equal(values[0], np.clip(q[[9, 10, 11]], p.joint_min, p.joint_max))
    assert np.all(values[[3, 4, 6]] == p.joint_min)


def test_interpolation_is_c1_with_flat_knots_and_wraps(ff: FingerFlow) -> None:
    p = ff.params.hull
    hull = ff.hull(ff.params.hand_cage)
    h = 1e-7
    for a in p.knot_alphas:
        left, right = kernel.profile(*hull.posed, a - h)[:18], kernel.profile(*hull.posed, a + h)[:18]
        centre = kernel.profile(*hull.posed, a)[:18]
        assert np.allclose(left, centre, atol=1e-12) and np.allclose(right, centre, atol=1e-12)
    # 360° is 0°: the index->middle interval wraps
    assert np.allclose(kernel.profile(*hull.posed, 2 * np.pi - 1e-12), kernel.profile(*hull.posed, 0.0))
    k, n, t, _ = kernel.interval(p.knot_ext, np.deg2rad(350.0))
    assert (k, n) == (7, 0) and np.isclose(t, 0.5)  # t = 1/2 -> h = 1/2: the knots' mean
    mean = _one_knot(
        0.5 * (hull.knot_joints[7] + hull.knot_joints[0]), 0.5 * (p.knot_lengths[7] + p.knot_lengths[0]), hull.m, ff
    )
    assert np.allclose(kernel.profile(*hull.posed, np.deg2rad(350.0))[:18], kernel.profile(*mean, 0.0)[:18])


def test_forward_kinematics_is_eq_a10(ff: FingerFlow) -> None:
    p = ff.params.hull
    q = np.array([0.3, 0.2, 0.4])
    m = 2.25
    prof = kernel.profile(*_one_knot(q, np.array([0.04, 0.03, 0.02]), m, ff), 1.0)
    p0 = np.array([p.palm_radius, p.palm_height])
    th = np.cumsum(q)
    p1 = p0 + 0.04 * np.array([np.cos(th[0]), np.sin(th[0])])
    p2 = p1 + 0.03 * np.array([np.cos(th[1]), np.sin(th[1])])
    p3 = p2 + 0.5 * (m + 1) * 0.02 * np.array([np.cos(th[2]), np.sin(th[2])])
    assert np.allclose(prof[2:4], p1) and np.allclose(prof[4:6], p2)
    assert np.allclose(prof[15:17], 0.5 * (p2 + p3))  # Eq. (A.11)
    assert np.isclose(prof[17], 0.5 * m * 0.02)  # Eq. (A.15)


def test_gamma_is_one_on_the_outline_and_the_normal_is_its_gradient(ff: FingerFlow, rng: np.random.Generator) -> None:
    hull = ff.hull(ff.params.hand_cage)
    finger_knots = np.deg2rad([0.0, 20.0, 40.0, 240.0, 340.0])
    for alpha in np.concatenate([rng.uniform(0, 2 * np.pi, 10), finger_knots]):
        outline = hull.outline(alpha)
        near = planar_nearest(hull, np.full(len(outline), alpha), outline[:, 0], outline[:, 1])
        # every outline point but the palmar side's concave corners (offset-line
        # intersections, the last four) is on some primitive's boundary: on the hull or inside
        assert np.all(near.gamma[:-4] <= 1.0 + 1e-9)
        if alpha in finger_knots:  # long fingertips: the outline is the boundary
            assert np.allclose(near.gamma, 1.0, atol=1e-9)
    # the normal is ∇Γ/|∇Γ| (finite differences) away from the seams
    alpha = rng.uniform(0, 2 * np.pi, 500)
    z1 = rng.uniform(1e-3, 0.3, 500)
    z2 = rng.uniform(-0.2, 0.3, 500)
    h = 1e-7

    def shifted(dz1: float, dz2: float) -> Nearest:
        return planar_nearest(hull, alpha, z1 + dz1, z2 + dz2)

    base = shifted(0.0, 0.0)
    gx = (shifted(h, 0.0).gamma - shifted(-h, 0.0).gamma) / (2 * h)
    gy = (shifted(0.0, h).gamma - shifted(0.0, -h).gamma) / (2 * h)
    same = (shifted(h, 0.0).feature == base.feature) & (shifted(-h, 0.0).feature == base.feature)
    same &= (shifted(0.0, h).feature == base.feature) & (shifted(0.0, -h).feature == base.feature)
    norm = np.hypot(gx, gy)
    ok = same & (norm > 1e-3)
    assert ok.sum() > 400
    assert np.allclose(base.nx[ok], gx[ok] / norm[ok], atol=1e-5)
    assert np.allclose(base.ny[ok], gy[ok] / norm[ok], atol=1e-5)


def test_s1_touches_the_hull_and_leaves_the_cone_free(ff: FingerFlow, rng: np.random.Generator) -> None:
    hull = ff.hull(ff.params.hand_cage + 0.4 * rng.random(20) * (ff.params.power_grasp - ff.params.hand_cage))
    z_star = ff.params.flow.attractor_height
    alpha = rng.uniform(0, 2 * np.pi, 300)
    prof = hull.profile(alpha, z_star)
    d1x, d1y = prof.d1x, prof.d1y
    s = np.linspace(0.0, 0.4, 4001)[None, :]
    # along s_1 the smallest Γ is 1: it touches (or, bounded to β ≥ 0, stays clear)
    z1 = s * d1x[:, None]
    z2 = z_star + s * d1y[:, None]
    g = planar_nearest(hull, np.repeat(alpha, s.shape[1]), z1.ravel(), z2.ravel()).gamma.reshape(z1.shape)
    assert np.all(g.min(axis=1) >= 1.0 - 1e-6)
    touching = d1x < 1.0  # not bounded at β = π/2
    assert np.all(np.abs(g.min(axis=1)[touching] - 1.0) < 1e-3)
    # the cone above s_1 holds no hull point
    rot = rng.uniform(0, 1, (300, 200))
    ang = np.arcsin(d1y)[:, None] + rot * (0.5 * np.pi - np.arcsin(d1y)[:, None])
    r = rng.uniform(0, 0.4, (300, 200))
    cz1, cz2 = r * np.cos(ang), z_star + r * np.sin(ang)
    gam = planar_nearest(hull, np.repeat(alpha, 200), cz1.ravel(), cz2.ravel()).gamma
    assert np.all(gam >= 1.0 - 1e-9)


def test_tangent_point_is_on_the_boundary_and_on_s1(ff: FingerFlow, rng: np.random.Generator) -> None:
    hull = ff.hull(ff.params.hand_cage + 0.4 * rng.random(20) * (ff.params.power_grasp - ff.params.hand_cage))
    z_star = ff.params.flow.attractor_height
    alpha = rng.uniform(0, 2 * np.pi, 2000)
    prof = hull.profile(alpha, z_star)
    ptx, pty, touches, d1x, d1y = prof.ptx, prof.pty, prof.touches, prof.d1x, prof.d1y
    assert touches.mean() > 0.5  # bounded (flat hull) elsewhere
    g = planar_nearest(hull, alpha, np.where(touches, ptx, 0.0), np.where(touches, pty, 0.0)).gamma
    assert np.allclose(g[touches], 1.0, atol=1e-6)
    cross = d1x * (pty - z_star) - d1y * ptx
    assert np.allclose(cross[touches], 0.0, atol=1e-12)
    # where s_1 touches nothing, β was bounded at π/2: s_1 is horizontal
    assert np.allclose(d1y[~touches], 0.0, atol=1e-12)


def test_alpha_slope_matches_finite_differences(ff: FingerFlow, rng: np.random.Generator) -> None:
    from tests.geometry import primitive_gamma

    q = ff.params.hand_cage + 0.5 * rng.random(20) * (ff.params.power_grasp - ff.params.hand_cage)
    hull = ff.hull(q)
    n = 4000
    alpha = rng.uniform(0, 2 * np.pi, n)
    z1 = rng.uniform(0.0, 0.3, n)
    z2 = rng.uniform(-0.2, 0.3, n)
    feature = rng.integers(2, 8, n)
    exact = np.array(
        [
            kernel.alpha_slope(hull.posed[3], kernel.profile(*hull.posed, a), x, y, int(f))
            for a, x, y, f in zip(alpha, z1, z2, feature, strict=True)
        ]
    )
    h = 1e-6
    plus = primitive_gamma(hull.profile(alpha + h), z1, z2, feature)
    minus = primitive_gamma(hull.profile(alpha - h), z1, z2, feature)
    numeric = (plus - minus) / (2 * h)
    # away from the knots (the slope of q̂ is continuous, its second derivative is not)
    knots = ff.params.hull.knot_alphas
    gap = np.min(np.abs(np.angle(np.exp(1j * (alpha[:, None] - knots[None, :])))), axis=1)
    ok = gap > 1e-4
    assert np.allclose(exact[ok], numeric[ok], rtol=1e-5, atol=1e-6 * np.abs(numeric).max())
