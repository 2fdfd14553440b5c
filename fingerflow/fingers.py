"""The finger motion generator of Sec. 5: closing from the hand cage to the power grasp
(Eq. (32)-(33), computed by :mod:`fingerflow.kernel`)."""

from __future__ import annotations

import numpy as np

from fingerflow import kernel
from fingerflow._checks import FloatArray


def closing_ratio(error: FloatArray, finger_gain: FloatArray) -> FloatArray:
    """``ε(x) = exp(-x̃ᵀ Q_f x̃)`` of Eq. (33), ``Q_f = diag(finger_gain)`` [1/m²].

    ``error`` is ``x̃ = x - x*`` [m], shape (3,) or (N, 3); returns a scalar or (N,), in ``(0, 1]``.
    """
    e = np.asarray(error, dtype=np.float64)
    rows = np.ascontiguousarray(e.reshape(-1, 3))
    result: FloatArray = kernel.closing_batch(rows, np.asarray(finger_gain, dtype=np.float64))
    return result.reshape(e.shape[:-1])


def finger_targets(epsilon: float, hand_cage: FloatArray, power_grasp: FloatArray) -> FloatArray:
    """``q_{f,r} = ε q_{f,d} + (1 - ε) q_{f,o}`` [rad], Eq. (32)."""
    result: FloatArray = kernel.finger_targets(
        float(epsilon), np.asarray(hand_cage, dtype=np.float64), np.asarray(power_grasp, dtype=np.float64)
    )
    return result
