from __future__ import annotations

import numpy as np

from fingerflow import FingerFlow
from fingerflow.fingers import closing_ratio, finger_targets


def test_closing_ratio_is_eq_33(ff: FingerFlow, rng: np.random.Generator) -> None:
    gain = ff.params.finger_gain
    assert np.allclose(gain, [80.0, 1.0, 260.0])
    assert closing_ratio(np.zeros(3), gain) == 1.0
    err = rng.normal(size=(100, 3)) * 0.1
    assert np.allclose(closing_ratio(err, gain), np.exp(-(err**2 * gain).sum(axis=1)))
    # slower along x2 (the bottle's axis under ᴴR_d = R_x(π/2)) than along x1 and x3
    d = np.eye(3) * 0.1
    eps = closing_ratio(d, gain)
    assert eps[1] > eps[0] > eps[2]


def test_targets_blend_cage_and_power_grasp(ff: FingerFlow) -> None:
    p = ff.params
    assert np.array_equal(finger_targets(0.0, p.hand_cage, p.power_grasp), p.hand_cage)
    assert np.array_equal(finger_targets(1.0, p.hand_cage, p.power_grasp), p.power_grasp)
    assert np.allclose(p.hand_cage[:4], [-0.524, 0.524, 0.0, 0.0])  # Table D.9
    assert np.allclose(p.power_grasp[16:], [0.0, 0.7, 0.5, 0.5])
