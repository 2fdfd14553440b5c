"""The primal active-set QP solver: the KKT conditions checked directly, DAQP's solutions
reproduced on random problems of its kind and on the IK's own QPs, and every failure a
``None``/status, never a wrong answer."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from fingerflow.controllers import active_set
from fingerflow.controllers.bench import _states
from fingerflow.controllers.ik import DifferentialIK
from fingerflow.controllers.params import IKParams
from fingerflow.controllers.qp import QP, make_solver
from fingerflow.robots.load import load_spec
from fingerflow.robots.pinocchio_model import PinocchioRobot
from scipy.optimize import nnls

from fingerflow.controller import FingerFlow


def _zero_feasible(rng: np.random.Generator, n: int = 6, m: int = 3, k: int = 2) -> QP:
    """A strictly convex QP feasible at x = 0, as the IK's are: b = 0, a box around 0 with some
    bounds at 0 itself (a joint on its limit), rows of G with h ≥ 0 (one at 0, one free)."""
    root = rng.normal(size=(n, n))
    lb, ub = -rng.uniform(0.05, 2.0, n), rng.uniform(0.05, 2.0, n)
    lb[rng.random(n) < 0.2], ub[rng.random(n) < 0.2] = 0.0, 0.0
    h = np.array([0.0, np.inf, *rng.uniform(0.0, 0.5, max(k - 2, 0))])[:k]
    return QP(root @ root.T + 0.1 * np.eye(n), rng.normal(size=n) * 10.0, rng.normal(size=(m, n)), np.zeros(m),
              rng.normal(size=(k, n)), h, lb, ub)  # fmt: skip


def _kkt_residuals(qp: QP, x: np.ndarray) -> tuple[float, float]:
    """How far ``x`` misses feasibility and optimality: the worst constraint violation, and
    the stationarity residual ``|∇f + Σ μᵢ aᵢ|`` with the best multipliers of the right signs
    (equalities free, the active inequalities ≥ 0; non-negative least squares) on the active set."""
    n = len(x)
    bound = np.isfinite(qp.h)
    violation = max(
        float(np.abs(qp.A @ x - qp.b).max(initial=0.0)),
        float(np.max(x - qp.ub)),
        float(np.max(qp.lb - x)),
        float(np.max(qp.G[bound] @ x - qp.h[bound], initial=0.0)),
    )
    free, signed = [qp.A], []  # multipliers of any sign (equalities, a variable fixed by lb = ub), and ≥ 0
    for j in range(n):
        row = np.eye(n)[j][None]
        if qp.lb[j] == qp.ub[j]:
            free.append(row)
        elif x[j] >= qp.ub[j] - 1e-10:
            signed.append(row)
        elif x[j] <= qp.lb[j] + 1e-10:
            signed.append(-row)
    for i in np.flatnonzero(bound):
        if qp.G[i] @ x >= qp.h[i] - 1e-10:
            signed.append(qp.G[i][None])
    active = np.vstack(free + signed)
    gradient = qp.P @ x + qp.c
    f = len(active) - len(signed)
    # the best multipliers of the right signs (a free one as the difference of two ≥ 0)
    split = np.hstack([active[:f].T, -active[:f].T, active[f:].T])
    _, stationarity = nnls(split, -gradient)
    return violation, float(stationarity) / (1.0 + float(np.abs(gradient).max()))


def test_its_solutions_meet_the_kkt_conditions_and_match_daqp(rng: np.random.Generator) -> None:
    daqp = make_solver("daqp", 6, 3, 2)
    for _ in range(300):
        qp = _zero_feasible(rng)
        x = np.zeros(6)
        status, iterations = active_set.solve_qp(qp.P, qp.c, qp.A, qp.b, qp.G, qp.h, qp.lb, qp.ub, x)
        assert status == active_set.SOLVED and iterations <= 20
        violation, optimality = _kkt_residuals(qp, x)
        assert violation < 1e-11 and optimality < 1e-9
        reference = daqp.solve(qp)
        assert reference is not None
        assert np.abs(x - reference).max() < 1e-8 * (1.0 + np.abs(reference).max())


def test_a_problem_it_cannot_start_or_solve_is_a_status_not_an_answer(rng: np.random.Generator) -> None:
    qp = _zero_feasible(rng)
    x = np.zeros(6)

    def status(**change: np.ndarray) -> int:
        changed = dataclasses.replace(qp, **change)
        return int(active_set.solve_qp(changed.P, changed.c, changed.A, changed.b, changed.G, changed.h,
                                       changed.lb, changed.ub, x)[0])  # fmt: skip

    assert status(b=np.full(3, 0.1)) == active_set.NOT_FEASIBLE_AT_ZERO
    assert status(lb=np.full(6, 0.1), ub=np.full(6, 1.0)) == active_set.NOT_FEASIBLE_AT_ZERO
    assert status(h=np.array([-0.1, np.inf])) == active_set.NOT_FEASIBLE_AT_ZERO
    assert status(A=np.vstack([qp.A[:2], qp.A[0]])) == active_set.SINGULAR  # a singular J_v: rows dependent
    solver = make_solver("active_set", 6, 3, 2)
    assert solver.solve(dataclasses.replace(qp, b=np.full(3, 0.1))) is None
    assert solver.solve(qp) is not None


def test_a_vertex_where_every_bound_is_at_zero() -> None:
    """Every joint on a limit and ``s`` at 0 (a degenerate start): only moves the bounds allow."""
    rng = np.random.default_rng(3)
    qp = _zero_feasible(rng)
    lower, upper = np.array([0.0, -1.0, 0.0, -1.0, 0.0, 0.0]), np.array([1.0, 0.0, 1.0, 0.0, 1.0, 1.0])
    qp = dataclasses.replace(qp, lb=lower, ub=upper)
    x = np.zeros(6)
    assert active_set.solve_qp(qp.P, qp.c, qp.A, qp.b, qp.G, qp.h, qp.lb, qp.ub, x)[0] == active_set.SOLVED
    violation, optimality = _kkt_residuals(qp, x)
    assert violation < 1e-11 and optimality < 1e-9


@pytest.mark.parametrize("robot_ik", ["core", "neodavid"])
def test_the_ik_commands_the_same_velocities_as_with_daqp(robot_ik: str) -> None:
    """On the IK's own QPs (the benchmark's states: arm anywhere in its limits, object anywhere
    around the hand), with the core's and neoDavid's IK parameters."""
    spec = load_spec("neodavid")
    robot = PinocchioRobot(spec)
    ff = FingerFlow(spec.finger_flow)
    params = IKParams.default() if robot_ik == "core" else IKParams.for_robot(spec)
    ours = DifferentialIK(robot, dataclasses.replace(params, solver="active_set"))
    theirs = DifferentialIK(robot, dataclasses.replace(params, solver="daqp"))
    for q, x, rotation, fingers in _states(ff, ours, 300, np.random.default_rng(1)):
        step = ff.step(x, rotation, fingers)
        a = ours.solve(q, step.hand_twist, x, step.free_axis)
        b = theirs.solve(q, step.hand_twist, x, step.free_axis)
        assert np.abs(a.velocity - b.velocity).max() <= 1e-8 * (1.0 + np.abs(b.velocity).max())
        assert a.scale == pytest.approx(b.scale, abs=1e-8)
    assert ours.counts["fallback"] == 0
