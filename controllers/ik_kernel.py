"""The differential IK's arithmetic around its QP, compiled (numba, as the method's kernel):
the inputs bounded, the hand-fixed point's Jacobian and target, the free axis, the QP's
matrices and the joint box (:func:`prepare`); the solution read back (:func:`finish`). The
equations are :mod:`fingerflow.controllers.ik`'s module docstring; this file holds their
one implementation so that a tick allocates nothing it does not return and loops over no
joint in Python.
"""

from __future__ import annotations

import math

import numpy as np
from fingerflow.controllers import active_set

from fingerflow._checks import FloatArray
from fingerflow._jit import jit

# Inputs beyond any arm's reach are scaled down in their direction before the QP, so that its
# numbers stay well conditioned for any finite input: twists above these norms [m/s], [rad/s]
# (far beyond any joint's velocity limit, so the command is the same), a point farther [m].
MAX_LINEAR = 100.0
MAX_ANGULAR = 100.0
MAX_POINT_DISTANCE = 100.0
MAX_JOINT = 1e300  # [rad]: a joint value beyond it is taken there, so the box cannot overflow
EXACT, LIMITED, SCALED = 0, 1, 2  # the modes finish() tells apart


@jit
def prepare(
    q: FloatArray,
    twist: FloatArray,
    point: FloatArray,
    axis: FloatArray,
    jacobian: FloatArray,
    box: FloatArray,
    weights: FloatArray,
    reg2: FloatArray,
    two_pull: FloatArray,
    hess: FloatArray,
    grad: FloatArray,
    rows: FloatArray,
    lower: FloatArray,
    upper: FloatArray,
) -> tuple[int, FloatArray, FloatArray]:
    """The QP of one tick in ``[q̇; s]``, written into ``hess``, ``grad``, ``rows`` and the
    first ``n`` entries of ``lower``, ``upper``.

    ``point`` and ``axis`` are empty when not given; ``box`` is ``[-q̇_max, q̇_max, q_min + m,
    q_max - m]`` (4, n); ``weights`` ``[rate, 2 w_r, 2 w_p K_p, 1 - √w_a]``. Returns
    ``(status, J, χ)``: 1 if an input is not finite (nothing written), else 0 with the
    Jacobian and twist solved for (of the hand-fixed point at ``point`` if given: ``J_v -
    [x]× J_ω`` and ``v + ω × x``). The QP: ``P = 2 w_r J̃_ωᵀ J̃_ω + 2 (w_p + λ) I``,
    ``c = 2 w_p K_p q - 2 w_r J̃_ωᵀ ω̃ - 2 w_p K_p q_pref``, ``J_v q̇ - s v = 0`` and the box on
    ``q̇`` over one period ``1/rate`` (always holding 0), with ``J̃_ω, ω̃`` through ``W``.
    """
    n = q.shape[0]
    if not (np.isfinite(q).all() and np.isfinite(twist).all() and np.isfinite(point).all() and np.isfinite(axis).all()):
        return 1, jacobian, twist
    rate, two_wr, two_rate, spin_cut = weights[0], weights[1], weights[2], weights[3]
    t = twist.copy()
    largest = 0.0
    for i in range(6):
        largest = max(largest, abs(t[i]))
    if largest * math.sqrt(3.0) > min(MAX_LINEAR, MAX_ANGULAR):  # within both norms: every tick's case
        u = t / largest
        linear = largest * math.sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2])
        angular = largest * math.sqrt(u[3] * u[3] + u[4] * u[4] + u[5] * u[5])
        factor = min(
            1.0, MAX_LINEAR / (linear if linear > 0.0 else 1.0), MAX_ANGULAR / (angular if angular > 0.0 else 1.0)
        )
        if factor < 1.0:
            t *= factor
    jac = jacobian.copy()
    if point.shape[0] == 3:  # the Jacobian and the target of the hand-fixed point at x
        x1, x2, x3 = point[0], point[1], point[2]
        size = max(abs(x1), abs(x2), abs(x3))
        if size > MAX_POINT_DISTANCE:  # same direction, at MAX_POINT_DISTANCE
            u1, u2, u3 = x1 / size, x2 / size, x3 / size
            scale = MAX_POINT_DISTANCE / math.sqrt(u1 * u1 + u2 * u2 + u3 * u3)
            x1, x2, x3 = u1 * scale, u2 * scale, u3 * scale
        for j in range(n):
            w1, w2, w3 = jac[3, j], jac[4, j], jac[5, j]
            jac[0, j] -= x2 * w3 - x3 * w2  # J_v - [x]× J_ω, column by column: v_j - x × ω_j
            jac[1, j] -= x3 * w1 - x1 * w3
            jac[2, j] -= x1 * w2 - x2 * w1
        w1, w2, w3 = t[3], t[4], t[5]
        t[0] += w2 * x3 - w3 * x2
        t[1] += w3 * x1 - w1 * x3
        t[2] += w1 * x2 - w2 * x1
    j_w = jac[3:].copy()
    w0, w1, w2 = t[3], t[4], t[5]
    if axis.shape[0] == 3:  # |W e|² with W = I - (1 - √w_a) a aᵀ: J_ω and ω through W
        size = math.sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2])
        if size > 0.0 and math.isfinite(size):
            a0, a1, a2 = axis[0] / size, axis[1] / size, axis[2] / size
            for j in range(n):
                along = spin_cut * (a0 * j_w[0, j] + a1 * j_w[1, j] + a2 * j_w[2, j])
                j_w[0, j] -= along * a0
                j_w[1, j] -= along * a1
                j_w[2, j] -= along * a2
            along = spin_cut * (a0 * w0 + a1 * w1 + a2 * w2)
            w0, w1, w2 = w0 - along * a0, w1 - along * a1, w2 - along * a2
    for i in range(n):  # P = 2 w_r J̃_ωᵀ J̃_ω + 2 (w_p + λ) I,  c = 2 w_p K_p q - 2 w_r J̃_ωᵀ ω̃ - 2 w_p K_p q_pref
        for j in range(i, n):
            value = two_wr * (j_w[0, i] * j_w[0, j] + j_w[1, i] * j_w[1, j] + j_w[2, i] * j_w[2, j]) + reg2[i, j]
            hess[i, j] = value
            hess[j, i] = value
        qc = min(max(q[i], -MAX_JOINT), MAX_JOINT)
        grad[i] = two_rate * qc - (two_wr * (j_w[0, i] * w0 + j_w[1, i] * w1 + j_w[2, i] * w2) + two_pull[i])
    rows[:, :n] = jac[:3]
    rows[0, n], rows[1, n], rows[2, n] = -t[0], -t[1], -t[2]
    joint_box(q, box, rate, lower, upper)
    return 0, jac, t


@jit
def joint_box(q: FloatArray, box: FloatArray, rate: float, lower: FloatArray, upper: FloatArray) -> None:
    """The box on ``q̇`` at ``q`` (written into the first ``n`` entries of ``lower``, ``upper``):
    ``max(-q̇_max, min(0, (q_min + m - q) rate)) ≤ q̇ ≤ min(q̇_max, max(0, (q_max - m - q) rate))``,
    the position limits over one period ``1/rate`` and the velocity limits; it always holds 0
    (``q`` taken within ``±MAX_JOINT``, so it cannot overflow)."""
    for j in range(q.shape[0]):
        qj = min(max(q[j], -MAX_JOINT), MAX_JOINT)
        lower[j] = max(box[0, j], min(0.0, (box[2, j] - qj) * rate))
        upper[j] = min(box[1, j], max(0.0, (box[3, j] - qj) * rate))


@jit
def _solve3(m: FloatArray, r: FloatArray) -> tuple[bool, FloatArray]:
    """``m⁻¹ r`` for a 3×3 ``m`` by Cramer's rule; false if ``m`` is singular."""
    a, b, c, d, e, f, g, h, i = m[0, 0], m[0, 1], m[0, 2], m[1, 0], m[1, 1], m[1, 2], m[2, 0], m[2, 1], m[2, 2]
    det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g)
    out = np.zeros(3)
    if abs(det) < 1e-300:
        return False, out
    x, y, z = r[0], r[1], r[2]
    out[0] = (x * (e * i - f * h) - b * (y * i - f * z) + c * (y * h - e * z)) / det
    out[1] = (a * (y * i - f * z) - x * (d * i - f * g) + c * (d * z - y * g)) / det
    out[2] = (a * (e * z - y * h) - b * (d * z - y * g) + x * (d * h - e * g)) / det
    return True, out


@jit
def finish(
    solution: FloatArray, jacobian: FloatArray, twist: FloatArray, exact: bool, lower: FloatArray, upper: FloatArray
) -> tuple[FloatArray, float, int]:
    """``(q̇, s, mode)`` from the QP's solution ``[q̇; s]``: ``s`` clipped to ``[0, 1]`` (1 within
    1e-9); for a solver that meets equalities only to its tolerance (ADMM, interior point), the
    residual of ``J_v q̇ = s v`` removed by ``q̇ += J_vᵀ (J_v J_vᵀ)⁻¹ r``; the mode ``SCALED``
    (``s < 1``), ``LIMITED`` (a bound active) or ``EXACT``, or -1 if ``q̇`` is not finite; ``q̇``
    then clipped into the box (solver tolerances never cross a limit)."""
    n = lower.shape[0]
    velocity = solution[:n].copy()
    scale: float = min(1.0, max(0.0, float(solution[n])))
    if scale > 1.0 - 1e-9:
        scale = 1.0
    if not exact:
        j_v = jacobian[:3]
        v = twist[:3]
        residual = scale * v - j_v @ velocity
        if residual @ residual > 1e-20 * (1.0 + v @ v):
            ok, correction = _solve3(j_v @ j_v.T, residual)
            if ok:
                velocity += j_v.T @ correction
    active = False
    for j in range(n):
        if velocity[j] <= lower[j] + 1e-12 or velocity[j] >= upper[j] - 1e-12:
            active = True
    if not np.isfinite(velocity).all():
        return velocity, scale, -1
    mode = SCALED if scale < 1.0 else LIMITED if active else EXACT
    for j in range(n):  # solver tolerances never cross a limit
        velocity[j] = min(max(velocity[j], lower[j]), upper[j])
    return velocity, scale, mode


@jit
def prepare_solve_finish(
    q: FloatArray,
    twist: FloatArray,
    point: FloatArray,
    axis: FloatArray,
    jacobian: FloatArray,
    box: FloatArray,
    weights: FloatArray,
    reg2: FloatArray,
    two_pull: FloatArray,
    hess: FloatArray,
    grad: FloatArray,
    rows: FloatArray,
    lower: FloatArray,
    upper: FloatArray,
    zero: FloatArray,
    G: FloatArray,
    h: FloatArray,
    solution: FloatArray,
) -> tuple[int, FloatArray, float, int, FloatArray, FloatArray]:
    """:func:`prepare`, the QP by :func:`fingerflow.controllers.active_set.solve_qp` (into
    ``solution``) and :func:`finish`, in one call: the IK's tick with the compiled solver
    (``zero``: the translation rows' right-hand side, 3 zeros). Returns ``(status, q̇, s,
    mode, J, χ)``: status 1 if an input is not finite, 2 if the QP failed (``q̇``, ``s``,
    ``mode`` then meaningless), else 0."""
    n = q.shape[0]
    status, jac, t = prepare(
        q, twist, point, axis, jacobian, box, weights, reg2, two_pull, hess, grad, rows, lower, upper
    )
    if status:
        return status, solution[:n], math.nan, -1, jac, t
    code, _ = active_set.solve_qp(hess, grad, rows, zero, G, h, lower, upper, solution)
    if code != active_set.SOLVED:
        return 2, solution[:n], math.nan, -1, jac, t
    velocity, scale, mode = finish(solution, jac, t, True, lower[:n], upper[:n])
    return 0, velocity, scale, mode, jac, t
