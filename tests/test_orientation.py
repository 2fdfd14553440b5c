from __future__ import annotations

import numpy as np

from fingerflow.kinematic import exp_so3, random_rotation
from fingerflow.orientation import co_stiffness, nearest_rotation, orientation_regulator
from fingerflow.params import axis_angle


def test_co_stiffness() -> None:
    g = co_stiffness(np.array([1.0, 2.0, 4.0]))
    assert np.allclose(g, np.diag([2.5, 1.5, -0.5]))


def test_isotropic_regulator_is_half_k_sin_theta_about_the_error_axis(rng: np.random.Generator) -> None:
    g = co_stiffness(np.full(3, 20.0))
    desired = random_rotation(rng)
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    for theta in (0.1, 1.0, 2.5):
        current = axis_angle(axis, theta) @ desired
        omega = orientation_regulator(current, desired, g)
        assert np.allclose(omega, 10.0 * np.sin(theta) * axis)


def test_regulator_converges_under_the_hand_kinematics(rng: np.random.Generator) -> None:
    g = co_stiffness(np.array([20.0, 15.0, 25.0]))
    for _ in range(20):
        desired = random_rotation(rng)
        current = random_rotation(rng)
        hand = np.eye(3)
        obj_world = current
        angle = []
        for _ in range(3000):
            rel = hand.T @ obj_world
            omega = orientation_regulator(rel, desired, g)
            hand = hand @ exp_so3(omega * 1e-3)
            err = rel @ desired.T
            angle.append(np.arccos(np.clip(0.5 * (np.trace(err) - 1), -1, 1)))
        assert angle[-1] < 1e-3 or angle[0] > np.pi - 1e-2
        assert np.all(np.diff(angle) <= 1e-6)  # the error angle never grows


def test_nearest_rotation_of_degenerate_input(rng: np.random.Generator) -> None:
    for m in (np.zeros((3, 3)), np.ones((3, 3)), np.diag([1.0, 1.0, -1.0]), rng.normal(size=(3, 3))):
        r = nearest_rotation(m)
        assert np.allclose(r.T @ r, np.eye(3)) and np.isclose(np.linalg.det(r), 1.0)
    q = random_rotation(rng)
    assert np.allclose(nearest_rotation(q), q)
