from __future__ import annotations

import math

import numpy as np
from fingerflow.controllers import ik_kernel
from fingerflow.controllers.ik import DifferentialIK, limit_box
from fingerflow.robots.pinocchio_model import PinocchioRobot


def test_prepare_builds_the_qp_of_the_module_docstring(
    neodavid_robot: PinocchioRobot, rng: np.random.Generator
) -> None:
    """P, c, the equality rows and the box against the equations written out in numpy."""
    ik = DifferentialIK(neodavid_robot)
    p, n = ik.params, ik.n
    rate, w_r, w_p, k_p, lam = ik.rate_hz, p.orientation_weight, p.posture_weight, p.posture_gain, p.damping
    cut = 1.0 - math.sqrt(p.free_axis_weight)
    box = limit_box(ik.arm, p)
    for _ in range(50):
        q = rng.uniform(ik.arm.lower, ik.arm.upper)
        twist, x, a = rng.normal(size=6) * 0.3, rng.normal(size=3) * 0.1, rng.normal(size=3)
        jac = ik.arm.jacobian(q)
        hess, grad, rows = np.zeros((n + 1, n + 1)), np.zeros(n + 1), np.zeros((3, n + 1))
        lower, upper = np.zeros(n + 1), np.ones(n + 1)
        status, j, t = ik_kernel.prepare(
            q, twist, x, a, jac, box, ik._weights, ik._reg2, ik._two_pull, hess, grad, rows, lower, upper
        )
        assert status == 0
        skew = np.array([[0.0, -x[2], x[1]], [x[2], 0.0, -x[0]], [-x[1], x[0], 0.0]])
        j_v = jac[:3] - skew @ jac[3:]
        v = twist[:3] + np.cross(twist[3:], x)
        u = a / np.linalg.norm(a)
        w_mat = np.eye(3) - cut * np.outer(u, u)
        j_w, w = w_mat @ jac[3:], w_mat @ twist[3:]
        assert np.allclose(j[:3], j_v, atol=1e-14) and np.allclose(t[:3], v, atol=1e-14)
        assert np.allclose(hess[:n, :n], 2 * w_r * j_w.T @ j_w + 2 * (w_p + lam) * np.eye(n), atol=1e-12)
        assert np.allclose(grad[:n], 2 * w_p * k_p * (q - ik.posture) - 2 * w_r * j_w.T @ w, atol=1e-12)
        assert np.allclose(rows[:, :n], j_v, atol=1e-14) and np.allclose(rows[:, n], -v, atol=1e-14)
        want_low = np.maximum(box[0], np.minimum(0.0, (box[2] - q) * rate))
        want_high = np.minimum(box[1], np.maximum(0.0, (box[3] - q) * rate))
        assert np.array_equal(lower[:n], want_low) and np.array_equal(upper[:n], want_high)
        assert np.all(lower[:n] <= 0.0) and np.all(upper[:n] >= 0.0)


def test_prepare_refuses_what_is_not_finite_and_bounds_what_is_huge(neodavid_robot: PinocchioRobot) -> None:
    ik = DifferentialIK(neodavid_robot)
    n = ik.n
    q = 0.5 * (ik.arm.lower + ik.arm.upper)
    work = (np.zeros((n + 1, n + 1)), np.zeros(n + 1), np.zeros((3, n + 1)), np.zeros(n + 1), np.ones(n + 1))
    args = (ik.arm.jacobian(q), limit_box(ik.arm, ik.params), ik._weights, ik._reg2, ik._two_pull)
    bad = np.array([0.0, math.nan, 0.0, 0.0, 0.0, 0.0])
    assert ik_kernel.prepare(q, bad, np.zeros(0), np.zeros(0), *args, *work)[0] == 1
    huge = np.array([1e200, 0.0, 0.0, 0.0, 0.0, 1e200])
    status, _, twist = ik_kernel.prepare(q, huge, np.zeros(0), np.zeros(0), *args, *work)
    assert status == 0 and np.linalg.norm(twist[:3]) <= ik_kernel.MAX_LINEAR * (1 + 1e-12)
    assert np.linalg.norm(twist[3:]) <= ik_kernel.MAX_ANGULAR * (1 + 1e-12)


def test_finish_reads_the_solution_back() -> None:
    lower, upper = np.full(3, -1.0), np.full(3, 1.0)
    jac, twist = np.zeros((6, 3)), np.zeros(6)
    velocity, scale, mode = ik_kernel.finish(np.array([0.1, 0.2, 0.3, 1.0 - 1e-12]), jac, twist, True, lower, upper)
    assert scale == 1.0 and mode == ik_kernel.EXACT and np.array_equal(velocity, [0.1, 0.2, 0.3])
    velocity, scale, mode = ik_kernel.finish(np.array([1.0, 0.2, 1.5, 0.4]), jac, twist, True, lower, upper)
    assert mode == ik_kernel.SCALED and scale == 0.4 and velocity[2] == 1.0  # clipped into the box
    assert ik_kernel.finish(np.array([math.nan, 0.0, 0.0, 1.0]), jac, twist, True, lower, upper)[2] == -1
