"""Small dense QPs for the differential IK, by solver name:

* ``osqp``: OSQP through its own API, set up once for a fixed size and dense pattern, then
  only updated (values of ``P``, ``A``, ``c``, bounds) and warm-started each tick;
* ``daqp``: DAQP (dual active set) through its own API, with simple bounds and equalities
  passed as such;
* ``qpsolvers:<name>``: any solver ``qpsolvers`` offers (``qpsolvers:quadprog``, ...),
  which rebuilds its problem every call.

Each solves ``min ½ xᵀP x + cᵀx  s.t.  A x = b,  lb ≤ x ≤ ub`` and returns ``None`` when the
solver fails or finds the problem infeasible.
"""

from __future__ import annotations

import warnings
from typing import Protocol

import daqp
import numpy as np
import osqp
import qpsolvers
import scipy.sparse as sp
from qpsolvers.warnings import SparseConversionWarning

from fingerflow._checks import FloatArray

# qpsolvers converts our dense matrices for sparse solvers and says so on every call
warnings.filterwarnings("ignore", category=SparseConversionWarning)


class QPSolver(Protocol):
    name: str
    exact: bool  # equalities hold to rounding (active-set solvers), not to a tolerance

    def solve(
        self, P: FloatArray, c: FloatArray, A: FloatArray, b: FloatArray, lb: FloatArray, ub: FloatArray
    ) -> FloatArray | None:
        """Solve; ``None`` if the solver fails or the problem is infeasible."""
        ...


class OsqpSolver:
    """OSQP set up once for ``n`` variables and ``m`` dense equality rows (plus the bounds)."""

    name = "osqp"
    exact = False

    def __init__(self, n: int, m: int, eps: float = 1e-7) -> None:
        self.n, self.m = n, m
        cols, rows = np.tril_indices(n)  # upper-triangle entries in CSC (column-major) order
        self._p_index = (rows, cols)
        self._a = np.vstack([np.ones((m, n)), np.eye(n)])
        self._a_mask = np.vstack([np.ones((m, n), dtype=bool), np.eye(n, dtype=bool)]).ravel(order="F")
        self._solver = osqp.OSQP()
        self._solver.setup(
            sp.csc_matrix(np.triu(np.ones((n, n)))),
            np.zeros(n),
            sp.csc_matrix(self._a),
            -np.ones(m + n),
            np.ones(m + n),
            verbose=False,
            eps_abs=eps,
            eps_rel=eps,
            polishing=False,  # polishing prints to stdout whatever `verbose` says
            warm_starting=True,
            max_iter=20000,
        )
        self._solved = int(osqp.SolverStatus.OSQP_SOLVED)

    def solve(
        self, P: FloatArray, c: FloatArray, A: FloatArray, b: FloatArray, lb: FloatArray, ub: FloatArray
    ) -> FloatArray | None:
        self._a[: self.m] = A
        ax = self._a.ravel(order="F")[self._a_mask]
        try:
            self._solver.update(q=c, l=np.concatenate([b, lb]), u=np.concatenate([b, ub]), Px=P[self._p_index], Ax=ax)
            result = self._solver.solve(raise_error=False)
        except Exception:  # a solver's own failure must not leave the control loop
            return None
        if result.info.status_val != self._solved or result.x is None:
            return None
        x: FloatArray = np.asarray(result.x, dtype=np.float64)
        return x


class DaqpSolver:
    """DAQP through its own API: simple bounds first, then the rows of ``A`` as equalities."""

    name = "daqp"
    exact = True

    def __init__(self, n: int, m: int) -> None:
        self.n = n
        self._sense = np.r_[np.zeros(n), np.full(m, 5)].astype(np.intc)  # 5: equality (DAQP's code)
        self._upper, self._lower = np.zeros(n + m), np.zeros(n + m)

    def solve(
        self, P: FloatArray, c: FloatArray, A: FloatArray, b: FloatArray, lb: FloatArray, ub: FloatArray
    ) -> FloatArray | None:
        n, upper, lower = self.n, self._upper, self._lower
        upper[:n], upper[n:], lower[:n], lower[n:] = ub, b, lb, b
        for widen in (0.0, 1e-7):
            if widen:  # a degenerate vertex (many bounds meeting at 0) can read as infeasible
                upper[:n] += widen
                lower[:n] -= widen
            try:
                x, _, exitflag, _ = daqp.solve(P, c, A, upper, lower, self._sense)
            except Exception:  # a solver's own failure must not leave the control loop
                return None
            if exitflag >= 1:
                out: FloatArray = np.asarray(x, dtype=np.float64)
                return out
        return None


class QpsolversSolver:
    """Any solver of ``qpsolvers`` by name (``quadprog``, ``proxqp``, ``clarabel``, ``daqp``, ...)."""

    def __init__(self, name: str) -> None:
        if name not in qpsolvers.available_solvers:
            raise ValueError(
                f"QP solver 'qpsolvers:{name}' is not available; qpsolvers offers {sorted(qpsolvers.available_solvers)}"
            )
        self.name = f"qpsolvers:{name}"
        self._solver = name
        self.exact = name in ("daqp", "quadprog", "qpoases", "qpalm")

    def solve(
        self, P: FloatArray, c: FloatArray, A: FloatArray, b: FloatArray, lb: FloatArray, ub: FloatArray
    ) -> FloatArray | None:
        try:
            rows = A if len(A) else None
            x = qpsolvers.solve_qp(P, c, A=rows, b=b if len(A) else None, lb=lb, ub=ub, solver=self._solver)
        except Exception:  # a solver's own failure must not leave the control loop
            return None
        if x is None:
            return None
        out: FloatArray = np.asarray(x, dtype=np.float64)
        return out


SOLVERS = ("daqp", "osqp", *(f"qpsolvers:{name}" for name in sorted(qpsolvers.available_solvers)))


def make_solver(name: str, n: int, m: int) -> QPSolver:
    """A solver by name (module docstring) for ``n`` variables and ``m`` equality rows."""
    if name == "osqp":
        return OsqpSolver(n, m)
    if name == "daqp":
        return DaqpSolver(n, m)
    if name.startswith("qpsolvers:"):
        return QpsolversSolver(name.removeprefix("qpsolvers:"))
    raise ValueError(f"QP solver {name!r} is unknown; known: {', '.join(SOLVERS)}")
