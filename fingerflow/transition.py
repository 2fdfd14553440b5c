"""The state-dependent transition ``η(Γ)`` of Eq. (B.14) (computed by :func:`fingerflow.kernel.eta`)."""

from __future__ import annotations

import numpy as np

from fingerflow import kernel
from fingerflow._checks import FloatArray

ETA_FORMS = ("renormalised", "paper")


def transition(gamma: FloatArray, sigma1: float, gamma0: float, form: str = "renormalised") -> FloatArray:
    """``η(Γ) = ½ [1 - tanh(σ_1 (Γ - Γ_0))]`` (Eq. (B.14)), in ``[0, 1]``.

    With Table D.9's ``σ_1 = 0.01``, ``Γ_0 = 150``, the paper's form gives ``η(1) ≈ 0.95``, so
    the flow on the boundary is not exactly tangent. ``form="renormalised"`` (the default)
    returns ``η̃ = min(1, η(Γ)/η(1))``, which is 1 on the boundary (see docs/errata.md).

    Args:
        gamma: the metric ``Γ`` (dimensionless).
        sigma1: reactive rate ``σ_1``. gamma0: distance margin ``Γ_0``.
        form: ``"renormalised"`` or ``"paper"``.
    """
    if form not in ETA_FORMS:
        raise ValueError(f"form must be one of {list(ETA_FORMS)}, got {form!r}")
    g = np.asarray(gamma, dtype=np.float64)
    scale = kernel.eta_scale(float(sigma1), float(gamma0), form == "renormalised")
    values = [kernel.eta(float(v), float(sigma1), float(gamma0), scale) for v in g.ravel()]
    result: FloatArray = np.array(values, dtype=np.float64).reshape(g.shape)
    return result
