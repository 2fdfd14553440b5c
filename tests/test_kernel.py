"""The compiled kernel reproduces the field as version 0.3.0's numpy batch path computed it
(``tests/reference``): the flow, Γ and the normal, and the capsule's correction, for every
option of the flow and both robots' hulls; and the controller's tick is the batch path's."""

from __future__ import annotations

import dataclasses
import itertools

import numpy as np
import pytest

import tests.reference.extent as reference_extent
import tests.reference.flow as reference_flow
import tests.reference.hull as reference_hull
from fingerflow import FingerFlow, FingerFlowParams
from fingerflow.extent import extent_flow_batch
from fingerflow.flow import semi_tangent_flow
from fingerflow.kinematic import random_rotation
from fingerflow.verify import sample_configurations
from tests.geometry import boundary_points

ROBOTS = ("neodavid", "allegro_xarm7")
OPTIONS = list(itertools.product(("blend", "virtual_ellipse"), ("stop", "slide"), ("renormalised", "paper")))
RTOL = 1e-9
ATOL = 1e-12  # [m/s]: where the slide law cancels to zero, both paths leave ~1e-17 of rounding


def _robot(name: str) -> FingerFlow:
    return FingerFlow(FingerFlowParams.from_yaml(f"robots/{name}/finger_flow.yaml"))


def _points(ff: FingerFlow, q: np.ndarray, n: int, rng: np.random.Generator) -> np.ndarray:
    """Random points around ``x*``, on the axis, on the dorsal plane, in and around the hull,
    just outside the boundary, either side of ``s_1`` by 1e-9 m, on the knots' half-planes and
    either side of the seam α = 0 = 2π."""
    hull, z_star = ff.hull(q), ff.params.flow.attractor_height
    pts = ff.attractor + rng.uniform(-0.5, 0.5, (n, 3))
    pts[: n // 8, :2] = 0.0  # the axis
    pts[n // 8 : n // 4, 2] = 0.0  # the dorsal plane
    pts[n // 4 : n // 2] = rng.uniform(-0.12, 0.12, (n - n // 2 - n // 4, 3))  # in and around the hull
    near = boundary_points(hull, n // 10, rng)
    near += 1e-9 * hull.normal(near)  # Γ ≈ 1 + 1e-7: clear of rounding at Γ = 1
    m = n // 10
    alpha = rng.uniform(0, 2 * np.pi, m)
    prof = hull.profile(alpha, z_star)
    s, side = rng.uniform(0, 0.4, m), np.where(rng.random(m) < 0.5, 1e-9, -1e-9)
    z1, z2 = s * prof.d1x + side * prof.d1y, z_star + s * prof.d1y - side * prof.d1x
    on_s1 = np.stack([z1 * np.cos(alpha), z1 * np.sin(alpha), z2], axis=1)
    knots = ff.params.hull.knot_alphas[rng.integers(0, len(ff.params.hull.knot_alphas), m)]
    knots = np.concatenate([knots, np.where(rng.random(m) < 0.5, 1e-12, -1e-12)])  # the seam at 0
    r = rng.uniform(0.0, 0.3, 2 * m)
    on_knots = np.stack([r * np.cos(knots), r * np.sin(knots), rng.uniform(-0.3, 0.3, 2 * m)], axis=1)
    return np.concatenate([pts, near, on_s1, on_knots])


def _close(got: np.ndarray, want: np.ndarray) -> np.ndarray:
    """Rows within ``RTOL`` of ``want``'s norm (plus ``ATOL``)."""
    gap = np.linalg.norm(got - want, axis=1)
    result: np.ndarray = gap <= RTOL * np.linalg.norm(want, axis=1) + ATOL
    return result


@pytest.mark.parametrize("robot", ROBOTS)
def test_the_kernel_is_the_previous_batch_path(robot: str) -> None:
    """≥ 10⁵ points per option and robot: same region, flow to 1e-9 relative, Γ, η, γ."""
    base = _robot(robot)
    rng = np.random.default_rng(7)
    for continuity, inside, form in OPTIONS:
        flow = dataclasses.replace(base.params.flow, s1_continuity=continuity, inside=inside, eta_form=form)
        ff = FingerFlow(base.params.with_changes(flow=flow))
        p = ff.params
        count = 0
        for q in sample_configurations(ff, 2, 0.6, rng):
            pts = _points(ff, q, 40_000, rng)
            got = semi_tangent_flow(ff.hull(q), pts, p.flow)
            want = reference_flow.semi_tangent_flow(reference_hull.HandHull(p.hull, q, p.object_radius), pts, p.flow)
            where = (robot, continuity, inside, form)
            assert np.array_equal(got.region, want.region), where
            ok = _close(got.velocity, want.velocity)
            assert ok.all(), (where, pts[~ok][:3], got.velocity[~ok][:3], want.velocity[~ok][:3])
            assert np.allclose(got.gamma, want.gamma, rtol=1e-12, atol=0.0), where
            assert np.allclose(got.eta, want.eta, rtol=1e-12, atol=1e-12), where  # 1 - tanh cancels far out
            assert np.allclose(got.angle, want.angle, rtol=1e-9, atol=1e-9), (
                where
            )  # rad: 1e-9 m from s_1 β divides distances of 1e-9
            count += len(pts)
        assert count >= 100_000


@pytest.mark.parametrize("robot", ROBOTS)
def test_gamma_and_the_normal_are_the_previous_batch_path(robot: str) -> None:
    ff = _robot(robot)
    rng = np.random.default_rng(8)
    for q in sample_configurations(ff, 2, 0.6, rng):
        pts = _points(ff, q, 50_000, rng)
        hull, ref = ff.hull(q), reference_hull.HandHull(ff.params.hull, q, ff.params.object_radius)
        assert np.allclose(hull.gamma(pts), ref.gamma(pts), rtol=1e-12, atol=0.0)
        assert np.allclose(hull.normal(pts), ref.normal(pts), rtol=0.0, atol=1e-9)


@pytest.mark.parametrize("robot", ROBOTS)
def test_the_capsule_correction_is_the_previous_batch_path(robot: str) -> None:
    """Objects near the hull with random axes, flows and spins, both lever conventions."""
    ff = _robot(robot)
    p = ff.params
    radius, half = p.object_radius, max(p.object_half_length, 0.075)
    rng = np.random.default_rng(9)
    for q in sample_configurations(ff, 2, 0.6, rng):
        hull, ref = ff.hull(q), reference_hull.HandHull(p.hull, q, radius)
        n = 20_000
        centres = ff.attractor + rng.uniform(-0.2, 0.2, (n, 3))
        axes = np.array([random_rotation(rng)[:, 2] for _ in range(n)])
        flows = semi_tangent_flow(hull, centres, p.flow).velocity
        spins = rng.normal(size=(n, 3)) * 3.0
        for compensated in (True, False):
            got, low = extent_flow_batch(
                hull, centres, axes, half, flows, radius, p.flow.barrier, spins=spins, compensated=compensated
            )
            want, want_low = reference_extent.extent_flow_batch(
                ref,
                centres,
                axes,
                half,
                flows,
                radius,
                p.flow.barrier,
                spins=spins,
                compensated=compensated,
            )
            assert np.array_equal(low, want_low) or np.allclose(low, want_low, rtol=1e-12)
            moved = np.linalg.norm(want - flows, axis=1) > 0.0
            assert moved.sum() > 500  # the correction acted on many
            assert _close(got, want).all()


def test_the_controllers_tick_is_the_batch_path(rng: np.random.Generator) -> None:
    """``FingerFlow.step``'s object velocity is the batch flow, corrected for the capsule with
    the tick's own ``ω``, at random states."""
    ff = _robot("neodavid")
    p = ff.params
    assert p.object_extent == "capsule"
    for q in sample_configurations(ff, 3, 0.6, rng):
        hull = ff.hull(q)
        for _ in range(100):
            x = ff.attractor + rng.uniform(-0.15, 0.15, 3)
            rotation = random_rotation(rng)
            out = ff.step(x, rotation, q)
            flow = semi_tangent_flow(hull, x[None], p.flow).velocity
            spin = np.array(ff.angular_velocity(rotation))[None]
            want, _ = extent_flow_batch(
                hull, x[None], rotation[:, 2][None], p.object_half_length, flow, p.object_radius, p.flow.barrier,
                spins=spin, compensated=p.compensate_rotation,
            )  # fmt: skip
            assert np.array_equal(out.object_velocity, want[0])
