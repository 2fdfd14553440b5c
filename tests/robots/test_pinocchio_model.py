from __future__ import annotations

import numpy as np
import pytest
from fingerflow.robots.pinocchio_model import PinocchioRobot
from fingerflow.robots.spec import RobotSpec


def test_reduced_model_locks_the_wrist(neodavid: RobotSpec) -> None:
    robot = PinocchioRobot(neodavid)
    assert robot.full.model.nq == 27 and robot.reduced.model.nq == 25
    q = neodavid.home()
    q_red = robot.to_reduced(q)
    assert np.array_equal(robot.to_full(q_red), q)
    # the reduced model puts every frame where the full one does (wrist at its locked value)
    for frame in neodavid.frames:
        assert np.allclose(robot.frame_pose(q_red, frame, reduced=True), robot.frame_pose(q, frame), atol=1e-12)


def test_mapping_round_trips_and_keeps_locked_values(pin_robot: PinocchioRobot, rng: np.random.Generator) -> None:
    lim = pin_robot.limits()
    q = rng.uniform(lim.lower, lim.upper)
    n_active = len(pin_robot.spec.arm_active)
    q_back = pin_robot.to_full(pin_robot.to_reduced(q))
    locked = slice(n_active, len(pin_robot.spec.arm_joints))
    assert np.array_equal(np.delete(q_back, np.r_[locked]), np.delete(q, np.r_[locked]))
    assert np.array_equal(q_back[locked], list(pin_robot.spec.arm_locked.values()))


def test_jacobian_matches_finite_differences(pin_robot: PinocchioRobot, rng: np.random.Generator) -> None:
    """Linear rows: d p / d q; angular rows: the rotation's log over a small step."""
    lim = pin_robot.limits(reduced=True)
    q = rng.uniform(lim.lower + 0.1, lim.upper - 0.1)
    jac = pin_robot.jacobian(q, "hand")
    eps = 1e-6
    pose = pin_robot.frame_pose(q, "hand", reduced=True)
    for i in range(len(q)):
        dq = np.zeros(len(q))
        dq[i] = eps
        other = pin_robot.frame_pose(q + dq, "hand", reduced=True)
        linear = (other[:3, 3] - pose[:3, 3]) / eps
        skew = (other[:3, :3] @ pose[:3, :3].T - np.eye(3)) / eps
        angular = np.array([skew[2, 1], skew[0, 2], skew[1, 0]])
        assert np.allclose(jac[:3, i], linear, atol=1e-5)
        assert np.allclose(jac[3:, i], angular, atol=1e-5)


def test_hand_frame_follows_the_paper(neodavid: RobotSpec) -> None:
    """{H}: x3 out of the palm (the palm lies below x3 = 0), x1 toward the middle fingertip."""
    robot = PinocchioRobot(neodavid)
    q = neodavid.home()
    q[7:] = 0.0  # fingers straight
    hand = robot.frame_pose(q, "hand")
    tip = np.linalg.inv(hand) @ robot.pose("middle_tip")
    assert tip[0, 3] > 0.15 and abs(tip[1, 3]) < 1e-12
    assert abs(tip[2, 3] - neodavid.finger_flow.hull.palm_height) < 1e-12
    # the paper's attractor (Table D.9) lies 2.5 cm above the palm's surface: a 5 cm bottle on
    # the palm (this model's own x* is higher, robots/neodavid/finger_flow.yaml)
    from fingerflow.params import FingerFlowParams

    palm_top = neodavid.finger_flow.hull.palm_height + 0.01
    assert FingerFlowParams.default().flow.attractor_height - palm_top == pytest.approx(0.025)


def test_bad_input_is_named(pin_robot: PinocchioRobot) -> None:
    with pytest.raises(ValueError, match="frame 'elbow_tip' is unknown"):
        pin_robot.frame_id("elbow_tip")
    with pytest.raises(ValueError, match="joint 'knee' is unknown"):
        pin_robot.joint_index("knee")
    with pytest.raises(ValueError, match=r"q_full must have shape \(\d+,\), got shape \(3,\)"):
        pin_robot.forward(np.zeros(3))
    with pytest.raises(ValueError, match=r"q_reduced must have shape"):
        pin_robot.to_full(np.zeros(2))
