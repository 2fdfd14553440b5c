"""A primal active-set QP solver for the IK's small dense problems, compiled (numba).

Solves the strictly convex QP

    min ½ xᵀP x + cᵀx   s.t.   A x = b,   G x ≤ h,   lb ≤ x ≤ ub

(``P`` symmetric positive definite; an entry ``+inf`` of ``h``, ``ub`` or ``-inf`` of ``lb``
leaves its row free) from ``x⁰ = 0``, which must be feasible: ``b = 0``, ``lb ≤ 0 ≤ ub`` and
``h ≥ 0``. The differential IK's QPs are built so (:mod:`fingerflow.controllers.ik`: the
translation's row ``J_v q̇ - s v = 0``, a joint box that always holds 0, body dampers whose
bound is never negative), so no phase 1 is needed. The method is Nocedal and Wright's
Algorithm 16.3 (*Numerical Optimization*, 2nd ed., Sec. 16.5): with the working set ``W`` of
inequalities held as equalities, each iteration solves the equality-constrained step

    [P  A_Wᵀ] [ p ]   [-(P x + c)]
    [A_W  0 ] [ μ ] = [     0    ]

(``A_W`` the rows of ``A`` and of the working inequalities, written ``aᵢᵀ x ≤ βᵢ``; a bound is
the row ``±e_j``). If ``p = 0`` (or the last step was a full one, so ``x`` already minimises
the QP on ``W`` and ``p`` is rounding) and every working inequality's multiplier ``μᵢ ≥ 0`` the point
is optimal (the KKT conditions); a negative one leaves ``W``. Otherwise ``x`` moves along ``p``
to the first inequality it would cross, which joins ``W``: it is independent of ``W``'s rows
(``aᵢᵀ p > 0`` while ``A_W p = 0``), so the system stays regular as long as ``A`` has full row
rank. A working bound ``±x_j ≤ β`` is not a row of the system: it holds ``x_j`` at the bound
and ``p_j = 0``, so the system is that of the free variables, ``A``'s rows and the working rows
of ``G`` (the IK's: at most 6 + 3 unknowns, where bounds as rows made up to 6 + 3 + 6), and
the bound's multiplier is read from the ``j``-th row of the full system, ``μ_j = ∓(P (x + p) +
c + A_Wᵀ μ)_j`` (``A_W`` here the rows without the bounds; ``∓`` for an upper, a lower bound).
Each system is solved by Gaussian elimination with partial pivoting; a pivot below
``PIVOT_TOLERANCE`` of the matrix's largest entry (``A`` rank-deficient: a singular ``J_v``)
is a failure, and so is ``MAX_ITERATIONS`` iterations (cycling at a degenerate vertex), or a
start that is not feasible. The equalities hold to
rounding, as with DAQP, whose solution it reproduces (``tests/controllers/test_active_set.py``).
"""

from __future__ import annotations

import math

import numpy as np

from fingerflow._checks import FloatArray
from fingerflow._jit import jit

MAX_ITERATIONS = 100
PIVOT_TOLERANCE = 1e-13  # relative to the system's largest entry
STEP_TOLERANCE = 1e-12  # |p|∞ below this (relative to 1 + |x|∞) is no step
ALONG_TOLERANCE = 1e-11  # a row whose aᵢᵀ p is below this share of |p|∞ does not block the step (rounding)
MULTIPLIER_TOLERANCE = 1e-14  # μᵢ above -this (relative to 1 + |P x + c|∞) counts as ≥ 0
FEASIBILITY_TOLERANCE = 1e-12  # how far x⁰ = 0 may miss a row

SOLVED, NOT_FEASIBLE_AT_ZERO, SINGULAR, ITERATIONS = 0, 1, 2, 3


@jit
def _solve_linear(m: FloatArray, r: FloatArray, size: int) -> bool:
    """``m[:size, :size] y = r[:size]`` in place (``r`` becomes ``y``; ``m`` is overwritten) by
    Gaussian elimination with partial pivoting; false if a pivot is below ``PIVOT_TOLERANCE``
    of the largest entry."""
    largest = 0.0
    for i in range(size):
        for j in range(size):
            largest = max(largest, abs(m[i, j]))
    floor = PIVOT_TOLERANCE * (largest if largest > 0.0 else 1.0)
    for k in range(size):
        pivot, row = abs(m[k, k]), k
        for i in range(k + 1, size):
            if abs(m[i, k]) > pivot:
                pivot, row = abs(m[i, k]), i
        if pivot <= floor:
            return False
        if row != k:
            for j in range(k, size):
                m[k, j], m[row, j] = m[row, j], m[k, j]
            r[k], r[row] = r[row], r[k]
        inverse = 1.0 / m[k, k]
        for i in range(k + 1, size):
            factor = m[i, k] * inverse
            if factor != 0.0:
                for j in range(k + 1, size):
                    m[i, j] -= factor * m[k, j]
                r[i] -= factor * r[k]
    for k in range(size - 1, -1, -1):
        total = r[k]
        for j in range(k + 1, size):
            total -= m[k, j] * r[j]
        r[k] = total / m[k, k]
    return True


@jit
def solve_qp(
    P: FloatArray,
    c: FloatArray,
    A: FloatArray,
    b: FloatArray,
    G: FloatArray,
    h: FloatArray,
    lb: FloatArray,
    ub: FloatArray,
    x: FloatArray,
) -> tuple[int, int]:
    """The QP of the module docstring; its solution is written into ``x`` (n,). Returns
    ``(status, iterations)``: ``SOLVED``, ``NOT_FEASIBLE_AT_ZERO``, ``SINGULAR`` or
    ``ITERATIONS``."""
    n, m, k = P.shape[0], A.shape[0], G.shape[0]
    for i in range(m):
        if abs(b[i]) > FEASIBILITY_TOLERANCE:
            return NOT_FEASIBLE_AT_ZERO, 0
    for j in range(n):  # the box must hold 0 (a NaN bound is no bound, as ±inf)
        if ub[j] < -FEASIBILITY_TOLERANCE or lb[j] > FEASIBILITY_TOLERANCE:
            return NOT_FEASIBLE_AT_ZERO, 0
    for i in range(k):
        if h[i] < math.inf and (h[i] < -FEASIBILITY_TOLERANCE or not math.isfinite(h[i])):
            return NOT_FEASIBLE_AT_ZERO, 0
    # the working set W, in the order its members joined: a bound of variable j is the entry j
    # (which one in fixed[j]: +1 upper, -1 lower; the variable is then held there and leaves the
    # KKT system), a row i of G the entry n + i
    fixed = np.zeros(n, dtype=np.int64)
    working_row = np.zeros(k, dtype=np.bool_)
    order = np.zeros(n + k, dtype=np.int64)
    size_w = 0
    x[:] = 0.0
    top = n + m + k
    kkt = np.zeros((top, top))
    rhs = np.zeros(top)
    gradient = np.zeros(n)
    p = np.zeros(n)
    free = np.zeros(n, dtype=np.int64)  # the free variables, then the working rows of G
    rows = np.zeros(k, dtype=np.int64)
    minimised = False  # the last step was a full one: x minimises the QP on W, whatever rounding leaves in p
    for iteration in range(1, MAX_ITERATIONS + 1):
        for i in range(n):
            total = c[i]
            for j in range(n):
                total += P[i, j] * x[j]
            gradient[i] = total
        n_free = 0
        for j in range(n):
            if fixed[j] == 0:
                free[n_free] = j
                n_free += 1
        n_rows = 0
        for w in range(size_w):
            if order[w] >= n:
                rows[n_rows] = order[w] - n
                n_rows += 1
        size = n_free + m + n_rows
        kkt[:size, :size] = 0.0
        for a in range(n_free):
            fa = free[a]
            for e in range(n_free):
                kkt[a, e] = P[fa, free[e]]
            for r in range(m):
                kkt[n_free + r, a] = A[r, fa]
                kkt[a, n_free + r] = A[r, fa]
            for r in range(n_rows):
                kkt[n_free + m + r, a] = G[rows[r], fa]
                kkt[a, n_free + m + r] = G[rows[r], fa]
            rhs[a] = -gradient[fa]
        rhs[n_free:size] = 0.0
        if not _solve_linear(kkt, rhs, size):
            return SINGULAR, iteration
        step, scale = 0.0, 1.0
        p[:] = 0.0
        for a in range(n_free):
            p[free[a]] = rhs[a]
            step = max(step, abs(rhs[a]))
        for j in range(n):
            scale = max(scale, abs(x[j]))
        if minimised or step <= STEP_TOLERANCE * scale or m + (n - n_free) + n_rows >= n:  # p = 0 but for rounding
            minimised = False
            g_scale = 1.0
            for j in range(n):
                g_scale = max(g_scale, abs(gradient[j]))
            worst, leaving = -MULTIPLIER_TOLERANCE * g_scale, -1
            row = 0
            for w in range(size_w):
                entry = order[w]
                if entry >= n:  # a row of G: its multiplier is the system's
                    multiplier = rhs[n_free + m + row]
                    row += 1
                else:  # a bound ±e_j: the j-th row of P p + Aᵀλ + G_Wᵀν ± μ_j = -∇f
                    total = gradient[entry]
                    for a in range(n_free):
                        total += P[entry, free[a]] * rhs[a]
                    for r in range(m):
                        total += A[r, entry] * rhs[n_free + r]
                    for r in range(n_rows):
                        total += G[rows[r], entry] * rhs[n_free + m + r]
                    multiplier = -total * fixed[entry]
                if multiplier < worst:
                    worst, leaving = multiplier, w
            if leaving < 0:
                return SOLVED, iteration
            entry = order[leaving]
            if entry >= n:
                working_row[entry - n] = False
            else:
                fixed[entry] = 0
            for w in range(leaving, size_w - 1):
                order[w] = order[w + 1]
            size_w -= 1
            continue
        alpha, blocking, side = 1.0, -1, 0
        floor = ALONG_TOLERANCE * step
        for j in range(n):  # the free variables' bounds
            if fixed[j] != 0:
                continue
            if p[j] > floor and ub[j] < math.inf:
                room = max(ub[j] - x[j], 0.0)
                if room < alpha * p[j]:
                    alpha, blocking, side = room / p[j], j, 1
            elif -p[j] > floor and lb[j] > -math.inf:
                room = max(x[j] - lb[j], 0.0)
                if room < -alpha * p[j]:
                    alpha, blocking, side = room / -p[j], j, -1
        for i in range(k):  # the rows of G with a finite bound
            if working_row[i] or not h[i] < math.inf:
                continue
            along, at = 0.0, 0.0
            for j in range(n):
                along += G[i, j] * p[j]
                at += G[i, j] * x[j]
            if along > floor:
                room = max(h[i] - at, 0.0)
                if room < alpha * along:
                    alpha, blocking, side = room / along, n + i, 0
        for j in range(n):
            x[j] += alpha * p[j]
        if blocking >= 0:
            if blocking < n:
                fixed[blocking] = side
                x[blocking] = ub[blocking] if side > 0 else lb[blocking]
            else:
                working_row[blocking - n] = True
            order[size_w] = blocking
            size_w += 1
        else:
            minimised = True
    return ITERATIONS, MAX_ITERATIONS
