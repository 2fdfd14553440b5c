from __future__ import annotations

import numpy as np
import pytest
from fingerflow.controllers.grasp import GraspConfirmation, felt, opposed, touched


def test_needs_the_full_second_above_threshold_on_enough_joints() -> None:
    confirm = GraspConfirmation(torque_min=0.1, joints_min=6, hold_time=1.0)
    six = np.r_[np.full(6, 0.15), np.zeros(14)]
    five = np.r_[np.full(5, 0.15), np.zeros(15)]
    dt = 0.001
    assert not any(confirm.update(k * dt, five) for k in range(3000))
    results = [confirm.update(3.0 + k * dt, six) for k in range(1002)]
    assert not any(results[:1001]) and results[1001]  # confirmed only past 1 s


def test_a_break_restarts_the_timer() -> None:
    confirm = GraspConfirmation()
    held = np.full(20, 0.2)
    dt = 0.001
    for k in range(900):
        assert not confirm.update(k * dt, held)
    assert not confirm.update(0.9, -0.05 * held)  # the object slips for one tick
    assert not any(confirm.update(0.9 + k * dt, held) for k in range(1, 1000))
    assert confirm.update(0.9 + 1001 * dt, held)


def test_bad_thresholds_are_named() -> None:
    with pytest.raises(ValueError, match="torque_min > 0"):
        GraspConfirmation(torque_min=0.0)


def test_a_break_no_longer_than_break_time_keeps_the_timer() -> None:
    """With break_time 0.1 s a 50 ms dip keeps the hold running and a 150 ms one restarts
    it; with the paper's 0 any dip does."""
    held, dropped = np.full(20, 0.5), np.zeros(20)

    def run(confirm: GraspConfirmation, dip: float) -> float | None:
        t = 0.0
        while t < 3.0:
            if confirm.update(t, dropped if 0.5 <= t < 0.5 + dip else held):
                return t
            t = round(t + 0.001, 6)
        return None

    assert run(GraspConfirmation(break_time=0.1), 0.05) == pytest.approx(1.001)
    assert run(GraspConfirmation(break_time=0.1), 0.15) == pytest.approx(0.65 + 1.001)
    assert run(GraspConfirmation(), 0.05) == pytest.approx(0.55 + 1.001)
    with pytest.raises(ValueError, match="break_time >= 0"):
        GraspConfirmation(break_time=-1.0)


def test_opposition_needs_the_thumb_and_another_finger() -> None:
    """``o``: a thumb joint and a joint of another finger both at ``|τ_ext| ≥ τ_min``."""
    thumb = np.array([True] * 4 + [False] * 16)
    tau = np.zeros(20)
    assert not opposed(tau, thumb, 0.1)
    tau[2] = -0.1  # the thumb alone, at the threshold
    assert not opposed(tau, thumb, 0.1)
    tau[9] = 0.05  # a finger below it
    assert not opposed(tau, thumb, 0.1)
    tau[9] = 0.2
    assert opposed(tau, thumb, 0.1)
    tau[2] = np.nan  # NaN never counts
    assert not opposed(tau, thumb, 0.1)
    assert not opposed(np.ones(20), np.zeros(20, dtype=bool), 0.1)  # a hand without a thumb


def test_the_holds_touch_is_opposition_or_any_finger() -> None:
    """``closing_hold_touch``: ``opposition`` needs the thumb and another finger, ``any`` one
    joint of any finger at ``|τ_ext| ≥ τ_min``; NaN never counts for either."""
    thumb = np.array([True] * 4 + [False] * 16)
    tau = np.zeros(20)
    assert not touched(tau, 0.1) and not felt(tau, thumb, 0.1, "any")
    tau[2] = 0.1  # the thumb alone
    assert touched(tau, 0.1) and felt(tau, thumb, 0.1, "any") and not felt(tau, thumb, 0.1, "opposition")
    tau[2], tau[9] = np.nan, 0.3  # a finger alone, the thumb's reading NaN
    assert felt(tau, thumb, 0.1, "any") and not felt(tau, thumb, 0.1, "opposition")
    tau[9] = np.nan
    assert not touched(tau, 0.1)


def test_a_press_on_the_backs_of_the_fingers_is_not_a_grasp() -> None:
    """With the closing direction, a torque that closes the fingers further (an object held in
    front of the hand, pressed on the backs of its fingers) engages no joint that closes; the
    same torque resisting the closing confirms; without a direction both do (0.22.0)."""
    direction = np.r_[np.ones(16), np.zeros(4)]  # the last four do not move in the closing
    back, grip = np.r_[np.full(16, 0.3), np.zeros(4)], np.r_[np.full(16, -0.3), np.zeros(4)]
    dt = 0.001

    def confirmed(confirm: GraspConfirmation, torques: np.ndarray) -> bool:
        return any(confirm.update(k * dt, torques) for k in range(1500))

    assert not confirmed(GraspConfirmation(direction=direction), back)
    assert confirmed(GraspConfirmation(direction=direction), grip)
    assert confirmed(GraspConfirmation(), back) and confirmed(GraspConfirmation(), grip)
    sideways = np.r_[np.zeros(14), np.full(6, 0.3)]  # four abductions and two closing joints pushed closed
    assert not confirmed(GraspConfirmation(direction=direction), sideways)
