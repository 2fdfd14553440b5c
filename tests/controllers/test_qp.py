from __future__ import annotations

import numpy as np
import pytest
from fingerflow.controllers.qp import QP, SOLVERS, make_solver

# the solvers of any feasible QP; `active_set` takes those feasible at x = 0 (the IK's), tested
# on its own in test_active_set.py
GENERAL = tuple(name for name in SOLVERS if name != "active_set")


def _problem(rng: np.random.Generator, n: int = 6) -> tuple[np.ndarray, ...]:
    m = rng.normal(size=(n, n))
    P = m @ m.T + np.eye(n)
    c = rng.normal(size=n)
    A = rng.normal(size=(3, n))
    b = rng.normal(size=3) * 0.1
    return P, c, A, b


@pytest.mark.parametrize("name", GENERAL)
def test_matches_the_kkt_solution_when_no_bound_is_active(name: str, rng: np.random.Generator) -> None:
    P, c, A, b = _problem(rng)
    n = len(c)
    kkt = np.block([[P, A.T], [A, np.zeros((3, 3))]])
    expected = np.linalg.solve(kkt, np.concatenate([-c, b]))[:n]
    big = np.full(n, 1e3)
    solver = make_solver(name, n, 3)
    x = solver.solve(QP(P, c, A, b, np.zeros((0, n)), np.zeros(0), -big, big))
    assert x is not None
    tolerance = 1e-9 if solver.exact else 1e-3  # ADMM and interior-point solvers stop at a tolerance
    assert np.allclose(x, expected, atol=tolerance * (1 + np.abs(expected).max()))


@pytest.mark.parametrize("name", GENERAL)
def test_bounds_hold_and_infeasible_is_none(name: str, rng: np.random.Generator) -> None:
    P, c, A, b = _problem(rng)
    n = len(c)
    solver = make_solver(name, n, 3)
    lb, ub = np.full(n, -0.01), np.full(n, 0.01)
    none, free = np.zeros((0, n)), np.zeros(0)
    x = solver.solve(QP(P, c, A, b * 0.01, none, free, lb, ub))
    tolerance = 1e-9 if solver.exact else 1e-3  # ADMM and interior-point solvers stop at a tolerance
    if x is not None:
        assert np.all(x >= lb - tolerance) and np.all(x <= ub + tolerance)
    # A x = b far outside what the box allows
    assert solver.solve(QP(P, c, A, np.full(3, 100.0), none, free, lb, ub)) is None


@pytest.mark.parametrize("name", GENERAL)
def test_inequality_rows_hold_and_free_rows_do_not_bind(name: str, rng: np.random.Generator) -> None:
    """``G x ≤ h``: a row the unconstrained solution violates becomes active (its value is
    ``h`` to the solver's tolerance and the objective rises); a row with ``h = +inf`` changes
    nothing."""
    P, c, A, b = _problem(rng)
    n = len(c)
    big = np.full(n, 1e3)
    none, free = np.zeros((0, n)), np.zeros(0)
    plain = make_solver(name, n, 3).solve(QP(P, c, A, b, none, free, -big, big))
    assert plain is not None
    g = rng.normal(size=(2, n))
    h = np.array([float(g[0] @ plain) - 0.1, np.inf])  # the first row cuts the plain solution off
    solver = make_solver(name, n, 3, 2)
    x = solver.solve(QP(P, c, A, b, g, h, -big, big))
    assert x is not None
    tolerance = 1e-9 if solver.exact else 1e-3
    assert g[0] @ x == pytest.approx(h[0], abs=tolerance * 10)
    assert np.allclose(A @ x, b, atol=tolerance * 10)
    cost = 0.5 * x @ P @ x + c @ x
    assert cost >= 0.5 * plain @ P @ plain + c @ plain - tolerance
    unbound = solver.solve(QP(P, c, A, b, g, np.full(2, np.inf), -big, big))
    assert unbound is not None and np.allclose(unbound, plain, atol=tolerance * (1 + np.abs(plain).max()))


def test_unknown_solver_names_the_known_ones() -> None:
    with pytest.raises(ValueError, match="QP solver 'gurobi' is unknown; known: daqp, osqp"):
        make_solver("gurobi", 3, 1)
    with pytest.raises(ValueError, match="qpsolvers offers"):
        make_solver("qpsolvers:nope", 3, 1)
