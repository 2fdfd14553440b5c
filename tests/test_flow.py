from __future__ import annotations

import numpy as np
import pytest

from fingerflow import FingerFlow, Region
from fingerflow.flow import semi_tangent_flow
from fingerflow.verify import sample_configurations, seam_jumps
from tests.geometry import boundary_points


def _configs(ff: FingerFlow, rng: np.random.Generator, count: int = 4) -> list[np.ndarray]:
    return sample_configurations(ff, count, 0.5, rng)


def test_flow_is_tangent_on_the_boundary(ff: FingerFlow, rng: np.random.Generator) -> None:
    """|n·f| ≤ 1e-9 |f| on the boundary, except within 0.1 mm of the tangent point p_t, where
    with a_1 > a_3 tangency and continuity across s_1 cannot both hold (β = d_s/(d_s + d_h)
    meets 0/0 there, and the residue grows as the inverse square of the distance to p_t)."""
    checked = {Region.PALMAR: 0, Region.DORSAL: 0}
    for q in _configs(ff, rng):
        hull = ff.hull(q)
        pts = boundary_points(hull, 4000, rng)
        prof = hull.profile(np.arctan2(pts[:, 1], pts[:, 0]), ff.params.flow.attractor_height)
        rho = np.hypot(pts[:, 0], pts[:, 1])
        pts = pts[~(np.hypot(rho - prof.ptx, pts[:, 2] - prof.pty) < 1e-4)]
        field = semi_tangent_flow(hull, pts, ff.params.flow)
        normal = hull.normal(pts)
        f = field.velocity
        dot = np.einsum("ij,ij->i", normal, f)
        for region in checked:
            mask = field.region == region
            checked[region] += int(mask.sum())
            assert np.all(np.abs(dot[mask]) <= 1e-9 * np.linalg.norm(f[mask], axis=1) + 1e-15)
        # on the boundary the flow keeps the linear flow's magnitude (Sec. 4.2.1, first bullet)
        lin = np.linalg.norm(-np.array([5.0, 5.0, 3.0]) * (pts - ff.attractor), axis=1)
        palmar = field.region == Region.PALMAR
        assert np.allclose(np.linalg.norm(f[palmar], axis=1), lin[palmar], rtol=1e-12)
    assert checked[Region.PALMAR] > 1000 and checked[Region.DORSAL] > 1000


def test_flow_is_continuous_across_s1_region_borders_and_knots(ff: FingerFlow, rng: np.random.Generator) -> None:
    for q in _configs(ff, rng, 3):
        coarse = seam_jumps(ff, q, 20000, np.random.default_rng(rng.integers(2**32)), step=1e-10)
        for seam in ("s1", "region_borders", "knots"):
            assert coarse[seam] < 1e-6, (seam, coarse[seam])
        # a true jump does not shrink with the step; these scale with it (Lipschitz)
        fine = seam_jumps(ff, q, 20000, np.random.default_rng(0), step=1e-11)
        again = seam_jumps(ff, q, 20000, np.random.default_rng(0), step=1e-10)
        for seam in ("s1", "region_borders", "knots"):
            assert fine[seam] < 0.2 * again[seam] + 1e-12, seam
        # the dorsal plane x3 = 0 is the paper's known discontinuity: measured, not bounded
        print(f"x3=0 relative jump: max {coarse['dorsal_plane_max']:.3f}, median {coarse['dorsal_plane_median']:.3f}")
        assert 0.0 < coarse["dorsal_plane_max"] <= 2.0


def test_linear_flow_in_the_cone_and_zero_inside(ff: FingerFlow, rng: np.random.Generator) -> None:
    q = ff.params.hand_cage
    hull = ff.hull(q)
    pts = ff.attractor + rng.uniform(-0.5, 0.5, (20000, 3))
    field = semi_tangent_flow(hull, pts, ff.params.flow)
    a = np.array([5.0, 5.0, 3.0])
    cone = field.region == Region.CONE
    assert cone.sum() > 500
    assert np.allclose(field.velocity[cone], -a * (pts[cone] - ff.attractor))
    pts = rng.uniform(-0.15, 0.15, (20000, 3))
    field = semi_tangent_flow(hull, pts, ff.params.flow)
    inside = field.region == Region.INSIDE
    assert inside.sum() > 500
    assert np.all(hull.contains(pts[inside])) and np.all(field.velocity[inside] == 0.0)
    # D_a, the axis above the attractor (Eq. (15)): the linear flow along x3
    axis = np.array([[0.0, 0.0, h] for h in np.linspace(0.021, 0.5, 50)])
    v = ff.object_flow_batch(axis, q)
    assert np.allclose(v, -a * (axis - ff.attractor))


def test_the_slide_law_moves_an_object_inside_the_hull_along_it_never_deeper(
    ff: FingerFlow, rng: np.random.Generator
) -> None:
    """``inside="slide"``: inside the hull the flow is the boundary's law without its inward
    part, so it is non-zero almost everywhere and never points into the hull (``v · ∇Γ ≥ 0``)."""
    import dataclasses

    q = ff.params.hand_cage
    hull = ff.hull(q)
    pts = rng.uniform(-0.15, 0.15, (20000, 3))
    slide = dataclasses.replace(ff.params.flow, inside="slide")
    field = semi_tangent_flow(hull, pts, slide)
    inside = field.region == Region.INSIDE
    assert inside.sum() > 500 and np.all(hull.contains(pts[inside]))
    v, normals = field.velocity[inside], hull.normal(pts[inside])
    assert np.mean(np.linalg.norm(v, axis=1) > 1e-6) > 0.9
    assert np.all(np.einsum("ij,ij->i", v, normals) >= -1e-9 * np.linalg.norm(v, axis=1))
    outside = ~inside
    stop = semi_tangent_flow(hull, pts, ff.params.flow)
    assert np.array_equal(stop.velocity[outside], field.velocity[outside])  # the same law outside


def test_palmar_flow_stays_in_its_dynamic_plane(ff: FingerFlow, rng: np.random.Generator) -> None:
    q = ff.params.hand_cage
    pts = ff.attractor + rng.uniform(-0.5, 0.5, (5000, 3))
    pts = pts[pts[:, 2] >= 0]
    v = ff.object_flow_batch(pts, q)
    tangential = np.stack([-pts[:, 1], pts[:, 0]], axis=1) / np.hypot(pts[:, 0], pts[:, 1])[:, None]
    assert np.abs(np.einsum("ij,ij->i", tangential, v[:, :2])).max() < 1e-12  # α̇ = 0, Eq. (16)


def test_dorsal_flow_on_the_static_plane_is_eq_11(ff: FingerFlow, rng: np.random.Generator) -> None:
    q = ff.params.hand_cage
    hull = ff.hull(q)
    pts = np.stack([rng.uniform(-0.4, 0.4, 3000), np.zeros(3000), rng.uniform(-0.45, -1e-4, 3000)], axis=1)
    near = hull.nearest(pts)
    assert near.second is not None
    skin = ff.params.flow.barrier  # outside the skin of the nearest primitive and the runner-up
    pts = pts[((near.gamma - 1) / near.slope > skin) & ((near.second.gamma - 1) / near.second.slope > skin)]
    field = semi_tangent_flow(hull, pts, ff.params.flow)
    err = pts - ff.attractor
    lin = -np.array([5.0, 5.0, 3.0]) * err
    c, s = np.cos(field.angle), np.sin(field.angle)
    expected = np.stack([c * lin[:, 0] - s * lin[:, 2], np.zeros(len(pts)), s * lin[:, 0] + c * lin[:, 2]], axis=1)
    assert np.allclose(field.velocity, expected, atol=1e-14)
    # far below the palm the rotation fades (η → 0) and the flow is the linear one
    far = np.array([[0.0, 0.0, -3.0]])
    assert np.allclose(ff.object_flow_batch(far, q), -np.array([5.0, 5.0, 3.0]) * (far - ff.attractor), rtol=1e-6)


def test_batch_equals_the_scalar_path(ff: FingerFlow, rng: np.random.Generator) -> None:
    for q in _configs(ff, rng, 2):
        pts = ff.attractor + rng.uniform(-0.6, 0.6, (300, 3))
        batch = ff.object_flow_batch(pts, q)
        single = np.array([ff.object_flow(p, q) for p in pts])
        assert np.allclose(batch, single, rtol=1e-8, atol=1e-12)  # the paths round differently


@pytest.mark.parametrize("form", ["renormalised", "paper"])
def test_eta_forms(ff: FingerFlow, form: str) -> None:
    from fingerflow.transition import transition

    eta = transition(np.array([1.0, 150.0, 1e4]), 0.01, 150.0, form)
    assert eta[2] < 1e-6 and np.isclose(eta[1], 0.5 / (1.0 if form == "paper" else eta_at_one()))
    assert np.isclose(eta[0], 1.0) == (form == "renormalised")
    with pytest.raises(ValueError, match="form must be one of"):
        transition(np.array([1.0]), 0.01, 150.0, "smooth")


def eta_at_one() -> float:
    return float(0.5 * (1.0 - np.tanh(0.01 * (1.0 - 150.0))))


def _paper_tip(ff: FingerFlow, a3: float) -> FingerFlow:
    import dataclasses

    flow = dataclasses.replace(ff.params.flow, s1_continuity="virtual_ellipse", a3=a3)
    return FingerFlow(ff.params.with_changes(flow=flow))


def test_virtual_ellipse_is_the_fingertip_when_a1_equals_a3(ff: FingerFlow, rng: np.random.Generator) -> None:
    """App. B.3 case (I): with a_1 = a_3 the virtual ellipse through a point of the fingertip's
    region R_t on the boundary is the fingertip itself."""
    from fingerflow import kernel
    from fingerflow.profile import Feature

    hull = ff.hull(ff.params.hand_cage)
    pts = boundary_points(hull, 4000, rng)
    near = hull.nearest(pts)
    z_star = ff.params.flow.attractor_height
    vx, vy, in_tip = np.zeros(len(pts)), np.zeros(len(pts)), np.zeros(len(pts), dtype=bool)
    for i, (x1, x2, x3) in enumerate(pts):
        prof = kernel.profile(*hull.posed, float(np.arctan2(x2, x1)))
        d1x, d1y = kernel.cone_direction(hull.posed[3], prof, z_star)
        vx[i], vy[i], in_tip[i] = kernel.virtual_ellipse_normal(
            hull.posed[3], prof, float(np.hypot(x1, x2)), float(x3), z_star, d1x, d1y, 5.0, 5.0
        )
    tip = (near.feature == Feature.TIP) & in_tip & (pts[:, 2] >= 0)
    assert tip.sum() > 100
    assert np.allclose(vx[tip], near.nx[tip], atol=1e-9) and np.allclose(vy[tip], near.ny[tip], atol=1e-9)


def test_virtual_ellipse_keeps_out_but_is_not_tangent_when_a1_exceeds_a3(
    ff: FingerFlow, rng: np.random.Generator
) -> None:
    """The paper's own tip flow (a_1 = 5 > a_3 = 3): on the fingertip the flow never points
    into the hull, but it is not tangent either (why ``blend`` is our default)."""
    paper = _paper_tip(ff, 3.0)
    hull = paper.hull(paper.params.hand_cage)
    pts = boundary_points(hull, 6000, rng)
    field = semi_tangent_flow(hull, pts, paper.params.flow)
    palmar = field.region == Region.PALMAR
    f = field.velocity[palmar]
    rel = np.einsum("ij,ij->i", hull.normal(pts[palmar]), f) / np.linalg.norm(f, axis=1)
    print(f"virtual ellipse on the boundary: n·f/|f| from {rel.min():.2e} to {rel.max():.3f}")
    assert rel.min() > -1e-9
    assert rel.max() > 1e-3
