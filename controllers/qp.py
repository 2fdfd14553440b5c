"""Small dense QPs for the differential IK, by solver name:

* ``osqp``: OSQP through its own API, set up once for a fixed size and dense pattern, then
  only updated (values of ``P``, ``A``, ``c``, bounds) and warm-started each tick;
* ``daqp``: DAQP (dual active set) through its own API, with simple bounds and equalities
  passed as such;
* ``active_set``: ours, a primal active-set method compiled with the method's kernels
  (:mod:`fingerflow.controllers.active_set`), for the QPs at which ``x = 0`` is feasible (the
  IK's): no Python between the QP's arrays and its solution;
* ``qpsolvers:<name>``: any solver ``qpsolvers`` offers (``qpsolvers:quadprog``, ...),
  which rebuilds its problem every call.

Each solves ``min ½ xᵀP x + cᵀx  s.t.  A x = b,  G x ≤ h,  lb ≤ x ≤ ub`` (``m`` equality and
``k`` inequality rows, fixed per solver; an entry ``+inf`` of ``h`` leaves its row free) and
returns ``None`` when the solver fails or finds the problem infeasible.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import Protocol

import daqp
import numpy as np
import osqp
import qpsolvers
import scipy.sparse as sp
from fingerflow.controllers import active_set
from qpsolvers.warnings import SparseConversionWarning

from fingerflow._checks import FloatArray

# qpsolvers converts our dense matrices for sparse solvers and says so on every call
warnings.filterwarnings("ignore", category=SparseConversionWarning)


@dataclass
class QP:
    """``min ½ xᵀP x + cᵀx  s.t.  A x = b,  G x ≤ h,  lb ≤ x ≤ ub`` (module docstring): the
    arrays a solver reads, set once by its owner and refilled in place (or replaced) per
    solve; ``A`` and ``G`` may have no rows."""

    P: FloatArray
    c: FloatArray
    A: FloatArray
    b: FloatArray
    G: FloatArray
    h: FloatArray
    lb: FloatArray
    ub: FloatArray


class QPSolver(Protocol):
    name: str
    exact: bool  # equalities hold to rounding (active-set solvers), not to a tolerance

    def solve(self, qp: QP) -> FloatArray | None:
        """Solve; ``None`` if the solver fails or the problem is infeasible."""
        ...


class OsqpSolver:
    """OSQP set up once for ``n`` variables, ``m`` dense equality and ``k`` dense inequality
    rows (plus the bounds)."""

    name = "osqp"
    exact = False

    def __init__(self, n: int, m: int, k: int = 0, eps: float = 1e-7) -> None:
        self.n, self.m, self.k = n, m, k
        cols, rows = np.tril_indices(n)  # upper-triangle entries in CSC (column-major) order
        self._p_index = (rows, cols)
        self._a = np.vstack([np.ones((m + k, n)), np.eye(n)])
        self._a_mask = np.vstack([np.ones((m + k, n), dtype=bool), np.eye(n, dtype=bool)]).ravel(order="F")
        self._free = np.full(k, -np.inf)
        self._solver = osqp.OSQP()
        self._solver.setup(
            sp.csc_matrix(np.triu(np.ones((n, n)))),
            np.zeros(n),
            sp.csc_matrix(self._a),
            -np.ones(m + k + n),
            np.ones(m + k + n),
            verbose=False,
            eps_abs=eps,
            eps_rel=eps,
            polishing=False,  # polishing prints to stdout whatever `verbose` says
            warm_starting=True,
            max_iter=20000,
        )
        self._solved = int(osqp.SolverStatus.OSQP_SOLVED)

    def solve(self, qp: QP) -> FloatArray | None:
        P, c, A, b, G, h, lb, ub = qp.P, qp.c, qp.A, qp.b, qp.G, qp.h, qp.lb, qp.ub
        m = self.m
        self._a[:m] = A
        self._a[m : m + self.k] = G
        ax = self._a.ravel(order="F")[self._a_mask]
        lower, upper = np.concatenate([b, self._free, lb]), np.concatenate([b, h, ub])
        try:
            self._solver.update(q=c, l=lower, u=upper, Px=P[self._p_index], Ax=ax)
            result = self._solver.solve(raise_error=False)
        except Exception:  # a solver's own failure must not leave the control loop
            return None
        if result.info.status_val != self._solved or result.x is None:
            return None
        x: FloatArray = np.asarray(result.x, dtype=np.float64)
        return x


class DaqpSolver:
    """DAQP through its own API: simple bounds first, then the rows of ``A`` as equalities,
    then those of ``G`` with a finite ``h`` as inequalities (a free row is not passed)."""

    name = "daqp"
    exact = True

    def __init__(self, n: int, m: int, k: int = 0) -> None:
        self.n, self.m, self.k = n, m, k
        self._sense = np.r_[np.zeros(n), np.full(m, 5), np.zeros(k)].astype(np.intc)  # 5: equality (DAQP's code)
        self._upper, self._lower = np.zeros(n + m + k), np.zeros(n + m + k)
        self._lower[n + m :] = -np.inf
        self._rows = np.zeros((m + k, n))

    def solve(self, qp: QP) -> FloatArray | None:
        P, c, A, b, G, h, lb, ub = qp.P, qp.c, qp.A, qp.b, qp.G, qp.h, qp.lb, qp.ub
        n, m, upper, lower, sense = self.n, self.m, self._upper, self._lower, self._sense
        upper[:n], upper[n : n + m], lower[:n], lower[n : n + m] = ub, b, lb, b
        used = n + m
        if self.k:
            bound = np.flatnonzero(h < np.inf)
            if bound.size:
                rows = self._rows[: m + bound.size]
                rows[:m], rows[m:] = A, G[bound]
                upper[used : used + bound.size] = h[bound]
                A, used = rows, used + bound.size
        upper, lower, sense = upper[:used], lower[:used], sense[:used]
        for widen in (0.0, 1e-7):
            if widen:  # a degenerate vertex (many bounds meeting at 0) can read as infeasible
                upper[:n] += widen
                lower[:n] -= widen
            try:
                x, _, exitflag, _ = daqp.solve(P, c, A, upper, lower, sense)
            except Exception:  # a solver's own failure must not leave the control loop
                return None
            if exitflag >= 1:
                out: FloatArray = np.asarray(x, dtype=np.float64)
                return out
        return None


class ActiveSetSolver:
    """:func:`fingerflow.controllers.active_set.solve_qp` (its module docstring): the problem
    must be feasible at ``x = 0`` (else ``None``), as the IK's QPs are."""

    name = "active_set"
    exact = True

    def __init__(self, n: int, m: int, k: int = 0) -> None:
        self.n, self.m, self.k = n, m, k
        self._x = np.zeros(n)

    def solve(self, qp: QP) -> FloatArray | None:
        status, _ = active_set.solve_qp(qp.P, qp.c, qp.A, qp.b, qp.G, qp.h, qp.lb, qp.ub, self._x)
        if status != active_set.SOLVED:
            return None
        return self._x.copy()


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

    def solve(self, qp: QP) -> FloatArray | None:
        P, c, A, b, G, h, lb, ub = qp.P, qp.c, qp.A, qp.b, qp.G, qp.h, qp.lb, qp.ub
        equal, bound = len(A) > 0, np.isfinite(h)
        try:
            x = qpsolvers.solve_qp(
                P,
                c,
                G=G[bound] if bound.any() else None,
                h=h[bound] if bound.any() else None,
                A=A if equal else None,
                b=b if equal else None,
                lb=lb,
                ub=ub,
                solver=self._solver,
            )
        except Exception:  # a solver's own failure must not leave the control loop
            return None
        if x is None:
            return None
        out: FloatArray = np.asarray(x, dtype=np.float64)
        return out


SOLVERS = ("daqp", "osqp", "active_set", *(f"qpsolvers:{name}" for name in sorted(qpsolvers.available_solvers)))


def make_solver(name: str, n: int, m: int, k: int = 0) -> QPSolver:
    """A solver by name (module docstring) for ``n`` variables, ``m`` equality and ``k``
    inequality rows."""
    if name == "osqp":
        return OsqpSolver(n, m, k)
    if name == "daqp":
        return DaqpSolver(n, m, k)
    if name == "active_set":
        return ActiveSetSolver(n, m, k)
    if name.startswith("qpsolvers:"):
        return QpsolversSolver(name.removeprefix("qpsolvers:"))
    raise ValueError(f"QP solver {name!r} is unknown; known: {', '.join(SOLVERS)}")
