from __future__ import annotations

import numpy as np

from fingerflow.kinematic import exp_so3, random_rotation
from fingerflow.orientation import (
    ORIENTATION_SPEED_UP,
    co_stiffness,
    nearest_desired_rotation,
    nearest_rotation,
    orientation_rates,
    orientation_regulator,
    orientation_speed_up,
    rotation_vector,
)
from fingerflow.params import FingerFlowParams, axis_angle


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


def test_the_rates_are_the_regulators_derivative_at_the_goal(rng: np.random.Generator) -> None:
    """``ω = ½ K θ`` to first order: the central difference of Eq. (20) in the error's
    rotation vector, at random goals, for an anisotropic ``K``."""
    stiffness = np.array([20.0, 15.0, 25.0])
    g = co_stiffness(stiffness)
    h = 1e-6
    for _ in range(5):
        desired = random_rotation(rng)
        jacobian = np.empty((3, 3))
        for i in range(3):
            step = np.zeros(3)
            step[i] = h
            plus = orientation_regulator(exp_so3(step) @ desired, desired, g)
            minus = orientation_regulator(exp_so3(-step) @ desired, desired, g)
            jacobian[:, i] = (plus - minus) / (2.0 * h)
        assert np.allclose(jacobian, np.diag(orientation_rates(stiffness)), atol=1e-6)


def test_the_orientation_rule_of_sec_4_3_2() -> None:
    """The core's default ``K`` turns twice as fast as Table D.9's ``A`` moves; 0.16.0's
    neoDavid ``K`` = 5 /s (rate 2.5 /s) was slower than the translation and fails."""
    paper = FingerFlowParams.default()
    gain = paper.flow.gain
    assert orientation_speed_up(paper.stiffness, gain) == ORIENTATION_SPEED_UP == 2.0
    assert orientation_speed_up(np.full(3, 5.0), gain) == 0.5
    assert orientation_speed_up(np.array([40.0, 20.0, 40.0]), gain) == 2.0  # the slowest axis counts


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


def _angle(r: np.ndarray) -> float:
    return float(np.arccos(np.clip(0.5 * (np.trace(r) - 1.0), -1.0, 1.0)))


def test_a_cylinders_nearest_desired_rotation_is_the_closest_spin(rng: np.random.Generator) -> None:
    """``ᴴR_d R_z(φ*)`` beats every other spin (a 3600-step scan), keeps the desired axis, and
    is ``ᴴR_d`` itself when the object differs from it by a spin only."""
    spins = np.linspace(-np.pi, np.pi, 3600)
    for _ in range(50):
        desired, current = random_rotation(rng), random_rotation(rng)
        nearest = nearest_desired_rotation(current, desired)
        assert np.allclose(nearest[:, 2], desired[:, 2]) and np.allclose(nearest.T @ nearest, np.eye(3))
        best = min(_angle(current @ (desired @ axis_angle(np.array([0, 0, 1.0]), a)).T) for a in spins)
        assert _angle(current @ nearest.T) <= best + 1e-9
        spun = desired @ axis_angle(np.array([0, 0, 1.0]), rng.uniform(-3, 3))
        assert np.allclose(nearest_desired_rotation(spun, desired), spun)


def test_the_axis_regulator_never_turns_about_the_object_axis(rng: np.random.Generator) -> None:
    """With ``object_symmetry: axis`` the hand's ω is the full regulator's toward the nearest
    spin: no part about the object's axis, the same for every spin of the object, and the
    axis error shrinks to zero under the hand kinematics."""
    from fingerflow.controller import FingerFlow
    from fingerflow.params import FingerFlowParams

    ff = FingerFlow(FingerFlowParams.default().with_changes(object_symmetry="axis"))
    zero = (0.0, 0.0, 0.0)
    x = np.array([0.0, 0.0, 0.1])
    for _ in range(20):
        current = random_rotation(rng)
        w = ff.references(x, current, zero)[0][3:]
        assert abs(w @ current[:, 2]) < 1e-9
        spun = current @ axis_angle(np.array([0, 0, 1.0]), rng.uniform(-3, 3))
        assert np.allclose(ff.references(x, spun, zero)[0][3:], w)
        hand, world = np.eye(3), current
        for _ in range(2000):
            w = ff.references(x, hand.T @ world, zero)[0][3:]
            hand = hand @ exp_so3(w * 1e-3)
        axis = (hand.T @ world)[:, 2]
        desired_axis = ff.params.desired_rotation[:, 2]
        assert axis @ desired_axis > 1 - 1e-6 or (current[:, 2] @ desired_axis) < -1 + 1e-2


def test_rotation_vector_inverts_rodrigues(rng: np.random.Generator) -> None:
    for angle in (0.0, 1e-9, 0.3, 2.0, np.pi - 1e-8, np.pi):
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        rotation = exp_so3(axis * angle)
        back = exp_so3(rotation_vector(rotation))
        assert np.allclose(back, rotation, atol=1e-7)
        assert np.isclose(np.linalg.norm(rotation_vector(rotation)), angle, atol=1e-7)
