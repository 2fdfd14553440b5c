"""Pouring and placing after a confirmed grasp (App. D.2, Eq. (D.1), Table D.10).

    q̇_{a,c} = k(τ) q̇_{a,n} + (1 - k(τ)) q̇_{a,r},   q̇_{a,n} = -A_c (q - q_{a,p}),
    k(τ) = ½ [1 + tanh(5 (τ - 1))]                      τ = 2 (t - t_0) / T_blend

so ``k`` rises from ~0 to ~1 within ``T_blend`` = 2 s while the FF reference ``q̇_{a,r}`` fades
out. Placing is the same law toward ``q_{a,e}`` (blended from the pouring command), with the
fingers reopening to the hand cage ``q_{f,o}``.
"""

from __future__ import annotations

import math

import numpy as np

from fingerflow._checks import FloatArray


def blend(t: float, start: float, duration: float = 2.0) -> float:
    """``k(τ)`` of App. D.2 at time ``t`` [s] of a blend that starts at ``start`` and lasts
    ``duration`` [s] (``τ`` runs over [0, 2])."""
    tau = 2.0 * (t - start) / duration
    return 0.5 * (1.0 + math.tanh(5.0 * (tau - 1.0)))


def posture_velocity(q: FloatArray, target: FloatArray, gain: FloatArray) -> FloatArray:
    """``q̇_{a,n} = -A_c (q - q_target)`` [rad/s]."""
    out: FloatArray = -np.asarray(gain) * (np.asarray(q) - np.asarray(target))
    return out


def blended_velocity(
    t: float, start: float, duration: float, q: FloatArray, target: FloatArray, gain: FloatArray, before: FloatArray
) -> FloatArray:
    """Eq. (D.1): ``k q̇_{a,n} + (1 - k) q̇_before``."""
    k = blend(t, start, duration)
    out: FloatArray = k * posture_velocity(q, target, gain) + (1.0 - k) * np.asarray(before)
    return out
