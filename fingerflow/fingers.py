"""The finger motion generator of Sec. 5: closing from the hand cage to the power grasp."""

from __future__ import annotations

import numpy as np

from fingerflow._checks import FloatArray


def closing_ratio(error: FloatArray, finger_gain: FloatArray) -> FloatArray:
    """``ε(x) = exp(-x̃ᵀ Q_f x̃)`` of Eq. (33), ``Q_f = diag(finger_gain)`` [1/m²].

    ``error`` is ``x̃ = x - x*`` [m], shape (3,) or (N, 3); returns a scalar or (N,), in ``(0, 1]``.
    """
    result: FloatArray = np.exp(-np.einsum("...i,i,...i->...", error, finger_gain, error))
    return result


def finger_targets(epsilon: float, hand_cage: FloatArray, power_grasp: FloatArray) -> FloatArray:
    """``q_{f,r} = ε q_{f,d} + (1 - ε) q_{f,o}`` [rad], Eq. (32)."""
    result: FloatArray = epsilon * power_grasp + (1.0 - epsilon) * hand_cage
    return result
