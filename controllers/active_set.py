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
rank. Each system (at most ``n + m + n_ineq`` unknowns) is solved by Gaussian elimination with
partial pivoting; a pivot below ``PIVOT_TOLERANCE`` of the matrix's largest entry (``A``
rank-deficient: a singular ``J_v``) is a failure, and so is ``MAX_ITERATIONS`` iterations
(cycling at a degenerate vertex), or a start that is not feasible. The equalities hold to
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
    # the inequalities aᵢᵀ x ≤ βᵢ with a finite bound: upper bounds, lower bounds, rows of G
    rows = np.zeros((2 * n + k, n))
    beta = np.zeros(2 * n + k)
    count = 0
    for j in range(n):
        if ub[j] < math.inf:
            rows[count, j], beta[count] = 1.0, ub[j]
            count += 1
        if lb[j] > -math.inf:
            rows[count, j], beta[count] = -1.0, -lb[j]
            count += 1
    for i in range(k):
        if h[i] < math.inf:
            rows[count] = G[i]
            beta[count] = h[i]
            count += 1
    for i in range(count):
        if beta[i] < -FEASIBILITY_TOLERANCE or not math.isfinite(beta[i]):
            return NOT_FEASIBLE_AT_ZERO, 0
    working = np.zeros(count, dtype=np.bool_)
    order = np.zeros(count, dtype=np.int64)  # the working inequalities, in the order they joined
    size_w = 0
    x[:] = 0.0
    top = n + m + count
    kkt = np.zeros((top, top))
    rhs = np.zeros(top)
    gradient = np.zeros(n)
    minimised = False  # the last step was a full one: x minimises the QP on W, whatever rounding leaves in p
    for iteration in range(1, MAX_ITERATIONS + 1):
        for i in range(n):
            total = c[i]
            for j in range(n):
                total += P[i, j] * x[j]
            gradient[i] = total
        size = n + m + size_w
        kkt[:size, :size] = 0.0
        kkt[:n, :n] = P
        for r in range(m):
            for j in range(n):
                kkt[n + r, j] = A[r, j]
                kkt[j, n + r] = A[r, j]
        for w in range(size_w):
            i = order[w]
            for j in range(n):
                kkt[n + m + w, j] = rows[i, j]
                kkt[j, n + m + w] = rows[i, j]
        rhs[:n] = -gradient
        rhs[n:size] = 0.0
        if not _solve_linear(kkt, rhs, size):
            return SINGULAR, iteration
        step, scale = 0.0, 1.0
        for j in range(n):
            step = max(step, abs(rhs[j]))
            scale = max(scale, abs(x[j]))
        if minimised or step <= STEP_TOLERANCE * scale or m + size_w >= n:  # n rows: p = 0 but for rounding
            minimised = False
            g_scale = 1.0
            for j in range(n):
                g_scale = max(g_scale, abs(gradient[j]))
            worst, leaving = -MULTIPLIER_TOLERANCE * g_scale, -1
            for w in range(size_w):
                if rhs[n + m + w] < worst:
                    worst, leaving = rhs[n + m + w], w
            if leaving < 0:
                return SOLVED, iteration
            working[order[leaving]] = False
            for w in range(leaving, size_w - 1):
                order[w] = order[w + 1]
            size_w -= 1
            continue
        alpha, blocking = 1.0, -1
        for i in range(count):
            if working[i]:
                continue
            along, at = 0.0, 0.0
            for j in range(n):
                along += rows[i, j] * rhs[j]
                at += rows[i, j] * x[j]
            if along > ALONG_TOLERANCE * step:
                room = max(beta[i] - at, 0.0)
                if room < alpha * along:
                    alpha, blocking = room / along, i
        for j in range(n):
            x[j] += alpha * rhs[j]
        if blocking >= 0:
            working[blocking] = True
            order[size_w] = blocking
            size_w += 1
        else:
            minimised = True
    return ITERATIONS, MAX_ITERATIONS
