"""Version 0.3.0's transition, vectorised (the oracle of tests/test_kernel.py)."""

from __future__ import annotations

import numpy as np

from fingerflow._checks import FloatArray

ETA_FORMS = ("renormalised", "paper")


def transition(gamma: FloatArray, sigma1: float, gamma0: float, form: str = "renormalised") -> FloatArray:
    """``η(Γ)`` of Eq. (B.14), vectorised."""
    eta = 0.5 * (1.0 - np.tanh(sigma1 * (gamma - gamma0)))
    if form == "paper":
        return eta
    if form != "renormalised":
        raise ValueError(f"form must be one of {list(ETA_FORMS)}, got {form!r}")
    at_boundary = 0.5 * (1.0 - np.tanh(sigma1 * (1.0 - gamma0)))
    result: FloatArray = np.minimum(1.0, eta / at_boundary)
    return result
