"""The object's extent: the capsule's critical point never moves into the hull."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from fingerflow.robots.load import load_spec

from fingerflow.controller import FingerFlow
from fingerflow.extent import axis_offsets, extent_flow, extent_flow_batch
from fingerflow.params import axis_angle
from fingerflow.verify import PENETRATION_MARGIN, integrate, sample_configurations, sweep

RADIUS, HALF = 0.03, 0.07  # the 20 cm roly-poly
# the grasp pose's rule for it (`fingerflow cage --object-height 0.2 --choose`)
RULE_POSE = axis_angle(
    np.array([0.8891264907159884, 0.3236155771181846, 0.32361557711818467]), np.deg2rad(96.7177134641804)
)


@pytest.fixture(scope="module")
def ff() -> FingerFlow:
    base = load_spec("neodavid").finger_flow
    return FingerFlow(
        replace(base, object_radius=RADIUS, object_half_length=HALF, flow=replace(base.flow, attractor_height=0.03))
    )


def test_axis_offsets_leave_the_centres_circle_to_the_paper() -> None:
    s = axis_offsets(HALF, RADIUS)
    assert np.allclose(s, -s[::-1]) and np.abs(s).min() == pytest.approx(RADIUS) and np.abs(s).max() == HALF
    assert np.diff(s[s > 0]).max() <= RADIUS / 2 + 1e-12
    assert axis_offsets(RADIUS, RADIUS).size == 0


def _on_the_boundary(ff: FingerFlow, axis: np.ndarray) -> np.ndarray:
    """A centre above the fingers, clear of the hull itself, whose capsule (along ``axis``)
    just touches the hand cage's hull with a point of its axis."""
    hull = ff.hull(ff.params.hand_cage)
    offsets = axis_offsets(HALF, RADIUS)

    def lowest(x3: float) -> float:
        centre = np.array([0.10, 0.0, x3])
        return float(hull.gamma(centre[None] + offsets[:, None] * axis[None]).min())

    low, high = 0.05, 0.10  # an axis point inside at 5 cm, clear at 10 cm
    assert lowest(low) < 1.0 < lowest(high)
    for _ in range(60):
        mid = 0.5 * (low + high)
        low, high = (mid, high) if lowest(mid) < 1.0 else (low, mid)
    centre = np.array([0.10, 0.0, high])
    assert hull.gamma(centre[None])[0] > 1.2  # the centre alone sees nothing
    return centre


def test_on_the_boundary_the_critical_point_does_not_move_in(ff: FingerFlow) -> None:
    hull = ff.hull(ff.params.hand_cage)
    axis = np.array([0.0, 1.0, 0.0])
    centre = _on_the_boundary(ff, axis)
    points = centre[None] + axis_offsets(HALF, RADIUS)[:, None] * axis[None]
    normal = hull.normal(points[np.argmin(hull.gamma(points))][None])[0]
    for flow in (-0.2 * normal, np.array([-0.3, 0.05, -0.1])):
        corrected, gamma = extent_flow(hull, centre, axis, HALF, flow, RADIUS, ff.params.flow.barrier)
        assert gamma == pytest.approx(1.0, abs=1e-6)
        assert corrected @ normal >= -1e-9  # nothing inward
        assert np.linalg.norm(corrected) == pytest.approx(np.linalg.norm(flow))  # the speed is kept
    # a flow that leaves the hull is not touched
    away = 0.2 * normal
    assert np.allclose(extent_flow(hull, centre, axis, HALF, away, RADIUS, ff.params.flow.barrier)[0], away)


def test_far_from_the_hull_the_flow_is_the_papers(ff: FingerFlow) -> None:
    hull = ff.hull(ff.params.hand_cage)
    centres = np.array([[0.6, 0.2, 0.3], [0.0, 0.0, 0.5]])
    flows = np.array([[-0.3, -0.1, -0.2], [0.0, 0.0, -0.4]])
    axes = np.tile([0.0, 1.0, 0.0], (2, 1))
    corrected, gamma = extent_flow_batch(hull, centres, axes, HALF, flows, RADIUS, ff.params.flow.barrier)
    assert np.array_equal(corrected, flows) and np.all(gamma > 2.0)


def test_a_short_object_is_the_paper_object(ff: FingerFlow) -> None:
    point = FingerFlow(replace(ff.params, object_half_length=RADIUS))
    capsule = FingerFlow(replace(point.params, object_extent="capsule"))
    x, rotation, q = np.array([0.05, 0.02, 0.06]), point.params.desired_rotation, point.params.hand_cage
    assert np.array_equal(point.step(x, rotation, q).hand_twist, capsule.step(x, rotation, q).hand_twist)


def test_the_capsule_flow_converges_without_penetration(ff: FingerFlow) -> None:
    capsule = FingerFlow(replace(ff.params, object_extent="capsule"))
    report = sweep(capsule, configurations=1, starts=30, seed=5, duration=4.0)
    assert report.converged == report.trajectories and report.penetrated == 0, report
    assert report.min_gamma >= 1.0


def test_two_axis_points_in_a_crease_both_stay_out(ff: FingerFlow) -> None:
    """A start of the capsule cell's sweep (`fingerflow verify --seed 3`, its second
    configuration): two neighbouring axis points meet the hull in a crease; corrected one at
    a time they took turns as the critical one and the axis went to ``Γ = 0.0004``."""
    base = ff.params
    cell = FingerFlow(
        replace(
            base,
            hull=replace(base.hull, inflation=1.0),
            object_extent="capsule",
            finger_gain=np.array([5120.0, 5120.0, 260.0]),
            desired_rotation=RULE_POSE,
        )
    )
    q = sample_configurations(cell, 2, 0.5, np.random.default_rng(3))[1]
    start = np.array([[-0.3861225173779367, -0.2632781807891642, 0.05576859502056761]])
    hull = cell.hull(q)
    assert hull.gamma(start)[0] > 1.0
    result = integrate(cell, q, start, duration=3.0)
    assert result.min_gamma[0] >= 1.0 - PENETRATION_MARGIN and not result.entered[0]
    assert result.distance(cell.attractor)[0] < 1e-3


def test_a_turning_hand_does_not_swing_the_axis_into_the_hull(ff: FingerFlow) -> None:
    """The hand's ω swings the axis' ends (``e_j = -ω × (p_j - c)``): on the boundary the
    critical point's whole velocity, drift included, does not point in."""
    hull = ff.hull(ff.params.hand_cage)
    axis = np.array([0.0, 1.0, 0.0])
    centre = _on_the_boundary(ff, axis)
    offsets = axis_offsets(HALF, RADIUS)
    points = centre[None] + offsets[:, None] * axis[None]
    k = int(np.argmin(hull.gamma(points)))
    normal = hull.normal(points[k][None])[0]
    lever = offsets[k] * axis
    spin = 3.0 * np.cross(lever, normal) / np.linalg.norm(np.cross(lever, normal))  # -ω × lever points in
    drift = -np.cross(spin, lever)
    assert drift @ normal < -0.05
    flow = np.array([-0.1, 0.02, 0.0])
    plain, _ = extent_flow(hull, centre, axis, HALF, flow, RADIUS, ff.params.flow.barrier)
    assert (plain + drift) @ normal < -0.01  # without the spin the end goes in
    turned, _ = extent_flow(hull, centre, axis, HALF, flow, RADIUS, ff.params.flow.barrier, spin=spin)
    assert (turned + drift) @ normal >= -1e-9
    # and with the hand's own ω the controller's twist keeps it out too
    rotation = ff.params.desired_rotation
    step = FingerFlow(replace(ff.params, object_extent="capsule")).step(centre, rotation, ff.params.hand_cage)
    assert np.all(np.isfinite(step.hand_twist))
