"""The closing rule's real fingers: their distance to a capsule, the palm left out."""

from __future__ import annotations

import numpy as np
import pytest
from fingerflow.robots.coverage import hand_primitives
from fingerflow.robots.finger_clearance import FingerClearance
from fingerflow.robots.load import load_spec

RADIUS = 0.03


@pytest.fixture(scope="module")
def clearance() -> FingerClearance:
    return FingerClearance(load_spec("neodavid"), RADIUS, 0.07)


def test_the_distance_is_the_nearest_fingers_less_the_radius(clearance: FingerClearance) -> None:
    cage = clearance.spec.finger_configuration("hand_cage")
    fingers = clearance.fingers(cage)
    ball = next(p for p in fingers if p.kind == "sphere")
    sphere = FingerClearance(clearance.spec, RADIUS)  # half-length 0: the paper's sphere
    assert sphere(ball.pose[:3, 3], np.array([0.0, 0.0, 1.0]), cage) <= -(ball.size[0] + RADIUS) + 1e-12
    # the capsule's axis passes through the ball's centre at its end, wherever its centre is
    axis = np.array([1.0, 0.0, 0.0])
    end = ball.pose[:3, 3] - 0.07 * axis
    assert clearance(end, axis, cage) == pytest.approx(sphere(ball.pose[:3, 3], axis, cage), abs=1e-12)
    far = np.array([0.0, 0.0, 1.0])
    distances = [float(p.signed_distance(far[None])[0]) for p in fingers]
    assert sphere(far, axis, cage) == pytest.approx(min(distances) - RADIUS)


def test_the_palm_is_left_out_and_closing_fingers_come_nearer(clearance: FingerClearance) -> None:
    spec = clearance.spec
    cage, power = spec.finger_configuration("hand_cage"), spec.finger_configuration("power_grasp")
    q = spec.home()
    q[len(spec.arm_joints) :] = cage
    links = {p.link for p in hand_primitives(clearance.robot, q)}
    assert spec.palm_link in links and spec.palm_link not in {p.link for p in clearance.fingers(cage)}
    # at x*, on the palm, along the grasp pose's rule for the 20 cm roly-poly (the shipped R_d)
    seated, axis = np.array([0.0, 0.0, 0.03]), spec.finger_flow.desired_rotation[:, 2]
    values = [clearance(seated, axis, cage + e * (power - cage)) for e in (0.0, 0.5, 1.0)]
    assert values[0] > 0.0 > values[2] and values[0] > values[1] > values[2]


def test_a_bad_object_is_named() -> None:
    with pytest.raises(ValueError, match="object_radius"):
        FingerClearance(load_spec("neodavid"), 0.0)
