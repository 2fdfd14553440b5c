from __future__ import annotations

import itertools

import numpy as np
import pytest
from fingerflow.controllers.pouring import blend, blended_velocity


def test_blend_of_app_d2() -> None:
    assert blend(0.0, 0.0) == pytest.approx(0.5 * (1 + np.tanh(-5)))
    assert blend(1.0, 0.0) == pytest.approx(0.5)
    assert blend(2.0, 0.0) == pytest.approx(0.5 * (1 + np.tanh(5)))
    assert blend(10.0, 8.0, 4.0) == pytest.approx(0.5)  # the middle of a 4 s blend
    ks = [blend(t, 0.0) for t in np.linspace(0, 2, 50)]
    assert all(b > a for a, b in itertools.pairwise(ks))


def test_eq_d1_goes_from_the_ff_reference_to_the_posture() -> None:
    q, target, gain = np.zeros(5), np.deg2rad([25, 40, -10, 70, -60]), np.ones(5)
    ff = np.full(5, 0.3)
    assert np.allclose(blended_velocity(0.0, 0.0, 2.0, q, target, gain, ff), ff, atol=1e-4)
    assert np.allclose(blended_velocity(2.0, 0.0, 2.0, q, target, gain, ff), target, atol=1e-4)


def test_blend_rate_is_the_derivative_of_the_blend() -> None:
    from fingerflow.controllers.pouring import blend, blend_rate

    h = 1e-6
    for t in (0.3, 1.0, 1.2, 1.7, 2.5):
        numeric = (blend(t + h, 0.2, 2.0) - blend(t - h, 0.2, 2.0)) / (2 * h)
        assert abs(blend_rate(t, 0.2, 2.0) - numeric) < 1e-7


def test_a_floating_hand_lifts_then_carries_holding_its_orientation() -> None:
    import pinocchio as pin
    from fingerflow.controllers.pouring import LiftMotion

    motion = LiftMotion(blend_time=2.0)
    pose = np.eye(4)
    pose[:3, :3] = pin.exp3(np.array([0.3, -0.2, 0.5]))
    pose[:3, 3] = [0.5, -0.2, 1.1]
    start = pose.copy()
    dt = 1e-3
    for k in range(6000):
        t = k * dt
        twist = motion.pour(t, 0.0, pose, np.full(6, 9.0)) if t < 4.0 else motion.place(t, 0.0, pose)
        pose = pose @ pin.exp6(pin.Motion(twist * dt)).homogeneous
        if k == 2000:
            assert np.allclose(pose[:3, 3] - start[:3, 3], [0.0, 0.0, 0.1], atol=2e-3)  # lifted, not yet carried
    away = np.array([0.5, -0.2, 0.0]) / np.hypot(0.5, 0.2)  # from the robot (the origin) out
    assert np.allclose(pose[:3, 3] - start[:3, 3], 0.3 * away + [0.0, 0.0, 0.1], atol=1e-3)
    assert np.allclose(pose[:3, :3], start[:3, :3], atol=1e-9)  # the approach twist is not blended in
