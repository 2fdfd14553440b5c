"""The orientation regulator of Eq. (20): a spring-like potential on SO(3)."""

from __future__ import annotations

import numpy as np

from fingerflow import kernel
from fingerflow._checks import FloatArray


def co_stiffness(stiffness: FloatArray) -> FloatArray:
    """``G = ½ tr(K) I - K`` for ``K = diag(stiffness)`` [1/s] (Sec. 4.3.2)."""
    k = np.diag(np.asarray(stiffness, dtype=float))
    result: FloatArray = 0.5 * np.trace(k) * np.eye(3) - k
    return result


ORIENTATION_SPEED_UP = 2.0
"""How much faster than the translation the orientation must converge (ours: Sec. 4.3.2 asks
"significantly faster" and gives no number; twice the translation's fastest rate)."""


def orientation_rates(stiffness: FloatArray) -> FloatArray:
    """The regulator's rates [1/s] about ``{H}``'s axes for a small error: Eq. (20) linearised.

    For ``ᴴR_{o,d} = exp([θ]×)`` with small ``θ``, ``asym([θ]× G) = ½ [(tr(G) I - G) θ]×`` and
    ``tr(G) I - G = K`` (``G = ½ tr(K) I - K``), so ``ω = ½ K θ``: the error about ``x_i``
    decays at ``k_i / 2`` (time constant ``2 / k_i`` [s])."""
    result: FloatArray = 0.5 * np.asarray(stiffness, dtype=float)
    return result


def orientation_speed_up(stiffness: FloatArray, gain: FloatArray) -> float:
    """The slowest rate of the orientation (:func:`orientation_rates`) over the fastest of the
    translation (``A = diag(a_1, a_1, a_3)`` of Eq. (10), rates ``a_i`` [1/s]).

    Sec. 4.3.2: "The orientation regulation is designed to achieve significantly faster
    convergence compared to the translational dynamic system", so that the circular section of
    Assumption 1 holds for a cylinder as it comes in. The rule: at least
    :data:`ORIENTATION_SPEED_UP`."""
    return float(orientation_rates(stiffness).min() / np.max(gain))


def nearest_rotation(matrix: FloatArray) -> FloatArray:
    """The rotation closest to ``matrix`` in the Frobenius norm (polar decomposition).

    A rank-deficient input (a degenerate tracker estimate) still maps to a rotation.
    """
    u, _, vt = np.linalg.svd(matrix)
    d = np.sign(np.linalg.det(u @ vt)) or 1.0
    result: FloatArray = u @ np.diag([1.0, 1.0, d]) @ vt
    return result


def rotation_vector(rotation: FloatArray) -> FloatArray:
    """``log(R)^∨``: the rotation vector (3,) [rad] of a rotation matrix, its unit axis times
    its angle in ``[0, π]`` (the inverse of Rodrigues' formula, Eq. (12))."""
    r = np.asarray(rotation, dtype=float)
    angle = float(np.arccos(np.clip((np.trace(r) - 1.0) / 2.0, -1.0, 1.0)))
    if angle < 1e-12:
        return np.zeros(3)
    if np.pi - angle < 1e-6:  # sin θ ≈ 0: the axis is the column of R + I with the largest norm
        columns = r + np.eye(3)
        axis = columns[:, int(np.argmax(np.linalg.norm(columns, axis=0)))]
        on_pi: FloatArray = axis / np.linalg.norm(axis) * angle
        return on_pi
    w = np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    result: FloatArray = w / (2.0 * np.sin(angle)) * angle
    return result


def orientation_regulator(object_rotation: FloatArray, desired_rotation: FloatArray, g: FloatArray) -> FloatArray:
    """Hand angular velocity ``ω_r = vee(asym(ᴴR_{o,d} G))`` [rad/s] in ``{H}``, Eq. (20)
    (:func:`fingerflow.kernel.angular_velocity`).

    ``ᴴR_{o,d} = ᴴR_O (ᴴR_d)ᵀ`` is the rotation from the hand to the hand pose that holds the
    object at its desired orientation ``ᴴR_d`` (footnote 5), ``asym(M) = ½ (M - Mᵀ)``. For
    ``K = k I`` this is ``ω = ½ k sin θ u`` for an error of angle ``θ`` about ``u``; the object's
    orientation in ``{H}`` then obeys ``d/dt ᴴR_O = -[ω]× ᴴR_O`` and converges to ``ᴴR_d``.
    """
    return np.array(kernel.angular_velocity(_matrix(object_rotation), _matrix(desired_rotation), _matrix(g), False))


SYMMETRIES = ("none", "axis")


def nearest_desired_rotation(object_rotation: FloatArray, desired_rotation: FloatArray) -> FloatArray:
    """``ᴴR_d R_z(φ*)``: of the desired orientations of an object symmetric about its own
    ``z`` axis (a cylinder, Assumption 1), the one nearest to ``ᴴR_O``
    (:func:`fingerflow.kernel.nearest_desired_rotation`, which gives the equation)."""
    result: FloatArray = kernel.nearest_desired_rotation(_matrix(object_rotation), _matrix(desired_rotation))
    return result


def _matrix(value: FloatArray) -> FloatArray:
    return np.ascontiguousarray(value, dtype=np.float64)
