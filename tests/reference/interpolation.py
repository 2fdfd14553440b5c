"""Version 0.3.0's interpolation, vectorised (the oracle of tests/test_kernel.py)."""

from __future__ import annotations

import numpy as np

from fingerflow._checks import FloatArray

TWO_PI = 2.0 * np.pi


def interval(alpha: FloatArray, knot_alpha: FloatArray) -> tuple[np.ndarray, np.ndarray, FloatArray, FloatArray]:
    """Knot interval of each angle: ``(k, k + 1 mod K, t, α_{k+1} - α_k)``, the last one wrapping."""
    a = np.mod(alpha, TWO_PI)
    a = np.where(a < knot_alpha[0], a + TWO_PI, a)
    ext = np.append(knot_alpha, knot_alpha[0] + TWO_PI)
    k = np.clip(np.searchsorted(ext, a, side="right") - 1, 0, len(knot_alpha) - 1)
    span = ext[k + 1] - ext[k]
    return k, (k + 1) % len(knot_alpha), (a - ext[k]) / span, span


def interpolate(alpha: FloatArray, knot_alpha: FloatArray, knot_values: FloatArray) -> FloatArray:
    """Cubic Hermite interpolation in ``α`` with zero end slopes, Eq. (A.8)-(A.9) as docs/errata.md reads them.

    ``v(α) = v_k + (v_{k+1} - v_k)(3t² - 2t³)``, ``t = (α - α_k)/(α_{k+1} - α_k)``; the last
    interval wraps to ``α_0 + 2π``. Args: ``alpha`` (N,) [rad], ``knot_alpha`` (K,),
    ``knot_values`` (K, C). Returns (N, C).
    """
    k, nxt, t, _ = interval(alpha, knot_alpha)
    h = (t * t * (3.0 - 2.0 * t))[:, None]
    result: FloatArray = np.asarray(knot_values[k] + (knot_values[nxt] - knot_values[k]) * h, dtype=np.float64)
    return result


def interpolate_slope(alpha: FloatArray, knot_alpha: FloatArray, knot_values: FloatArray) -> FloatArray:
    """``dv/dα`` [per rad] of :func:`interpolate`: ``(v_{k+1} - v_k) 6t(1 - t) / (α_{k+1} - α_k)``."""
    k, nxt, t, span = interval(alpha, knot_alpha)
    result: FloatArray = (knot_values[nxt] - knot_values[k]) * (6.0 * t * (1.0 - t) / span)[:, None]
    return result
