from __future__ import annotations

import numpy as np

from fingerflow.cage import STAGES, axis_points, cage_fit, choose_desired_rotation
from fingerflow.controller import FingerFlow
from fingerflow.fingers import finger_targets
from fingerflow.params import spun


def test_axis_points_span_the_segment_at_most_spacing_apart() -> None:
    centre, axis = np.array([0.0, 0.0, 0.02]), np.array([0.0, 1.0, 0.0])
    points = axis_points(centre, axis, 0.07, 0.01)
    assert np.allclose(points[0], centre - 0.07 * axis) and np.allclose(points[-1], centre + 0.07 * axis)
    assert np.linalg.norm(np.diff(points, axis=0), axis=1).max() <= 0.01 + 1e-12
    assert np.allclose(axis_points(centre, axis, 0.0, 0.01), centre[None])


def test_a_capsule_of_no_length_is_the_centre_alone() -> None:
    ff = FingerFlow.default()
    p = ff.params
    fit = cage_fit(ff, p.desired_rotation, 0.0)
    for stage, gamma in zip(STAGES, fit.per_stage, strict=True):
        hull = ff.hull(finger_targets(stage, p.hand_cage, p.power_grasp))
        assert gamma == float(hull.gamma(ff.attractor[None])[0])


def test_the_paper_pose_puts_a_20cm_bottle_into_the_thumb_and_the_rule_turns_it_clear() -> None:
    ff = FingerFlow.default()
    own = cage_fit(ff, ff.params.desired_rotation, 0.075)
    assert not own.passed  # the paper's R_x(π/2): the bottle's end overlaps the thumb's hull
    rotation, fit = choose_desired_rotation(ff, 0.075)
    assert fit.passed and fit.clearance > own.clearance
    assert np.allclose(rotation, spun(ff.params.desired_rotation, fit.spin_deg))
    assert np.isclose(rotation[2, 2], ff.params.desired_rotation[2, 2])  # still parallel to the palm
    # the chosen pose is clear at every stage it reports
    points = axis_points(ff.attractor, rotation[:, 2], 0.075, ff.params.object_radius / 4)
    hull = ff.hull(ff.params.hand_cage)
    assert hull.gamma(points).min() >= 1.0


def test_a_pose_that_fits_is_kept() -> None:
    ff = FingerFlow.default()
    rotation, fit = choose_desired_rotation(ff, 0.0)
    assert fit.passed and fit.spin_deg == 0.0 and rotation is ff.params.desired_rotation
