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
