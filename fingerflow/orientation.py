"""The orientation regulator of Eq. (20): a spring-like potential on SO(3)."""

from __future__ import annotations

import numpy as np

from fingerflow._checks import FloatArray


def co_stiffness(stiffness: FloatArray) -> FloatArray:
    """``G = ½ tr(K) I - K`` for ``K = diag(stiffness)`` [1/s] (Sec. 4.3.2)."""
    k = np.diag(np.asarray(stiffness, dtype=float))
    result: FloatArray = 0.5 * np.trace(k) * np.eye(3) - k
    return result


def nearest_rotation(matrix: FloatArray) -> FloatArray:
    """The rotation closest to ``matrix`` in the Frobenius norm (polar decomposition).

    A rank-deficient input (a degenerate tracker estimate) still maps to a rotation.
    """
    u, _, vt = np.linalg.svd(matrix)
    d = np.sign(np.linalg.det(u @ vt)) or 1.0
    result: FloatArray = u @ np.diag([1.0, 1.0, d]) @ vt
    return result


def orientation_regulator(object_rotation: FloatArray, desired_rotation: FloatArray, g: FloatArray) -> FloatArray:
    """Hand angular velocity ``ω_r = vee(asym(ᴴR_{o,d} G))`` [rad/s] in ``{H}``, Eq. (20).

    ``ᴴR_{o,d} = ᴴR_O (ᴴR_d)ᵀ`` is the rotation from the hand to the hand pose that holds the
    object at its desired orientation ``ᴴR_d`` (footnote 5), ``asym(M) = ½ (M - Mᵀ)``. For
    ``K = k I`` this is ``ω = ½ k sin θ u`` for an error of angle ``θ`` about ``u``; the object's
    orientation in ``{H}`` then obeys ``d/dt ᴴR_O = -[ω]× ᴴR_O`` and converges to ``ᴴR_d``.
    """
    error = object_rotation @ desired_rotation.T @ g
    return 0.5 * np.array([error[2, 1] - error[1, 2], error[0, 2] - error[2, 0], error[1, 0] - error[0, 1]])
