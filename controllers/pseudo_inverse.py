"""The paper's joint velocity reference, Eq. (22), damped near singularities.

    q̇_{a,r} = J# χ_r + (I - J# J) q̇_null,    J# = Jᵀ (J Jᵀ + μ² I)⁻¹

With 5 active joints the paper uses the translational rows only (footnote 7: ``J_T`` is
3×5), so ``χ_r`` is then the linear part of the hand twist. ``μ`` grows as the smallest
singular value of ``J`` falls below ``σ_0`` (a standard damped least squares), and the result
is scaled into the joint limits like the QP's fallback. No limits are part of Eq. (22).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from fingerflow.controllers.ik import ArmIK, IKResult, scale_into, velocity_bounds
from fingerflow.robots.pinocchio_model import PinocchioRobot

from fingerflow._checks import FloatArray


def damped_pseudo_inverse(jac: FloatArray, sigma0: float = 0.01, mu_max: float = 0.05) -> FloatArray:
    """``J# = Jᵀ (J Jᵀ + μ² I)⁻¹`` with ``μ² = (1 - (σ_min/σ_0)²) μ_max²`` below ``σ_0``, else 0."""
    sigma_min = float(np.linalg.svd(jac, compute_uv=False).min())
    mu2 = 0.0 if sigma_min >= sigma0 else (1.0 - (sigma_min / sigma0) ** 2) * mu_max**2
    out: FloatArray = jac.T @ np.linalg.inv(jac @ jac.T + mu2 * np.eye(jac.shape[0]))
    return out


class PseudoInverseIK(ArmIK):
    """Eq. (22) for the active joints of a robot (``translation_only`` as in footnote 7; the
    other arguments are :class:`~fingerflow.controllers.ik.ArmIK`'s)."""

    def __init__(self, robot: PinocchioRobot, translation_only: bool = True, **arm: Any) -> None:
        super().__init__(robot, **arm)
        self.translation_only = translation_only

    def solve(self, q: FloatArray, twist: FloatArray, null_velocity: FloatArray | None = None) -> IKResult:
        """``q̇_{a,r}``; ``null_velocity`` defaults to the posture task ``K_p (q_pref - q)``."""
        n = self.arm.n
        q = np.asarray(q, dtype=np.float64)
        twist = np.asarray(twist, dtype=np.float64)
        if q.shape != (n,) or twist.shape != (6,) or not (np.isfinite(q).all() and np.isfinite(twist).all()):
            return IKResult(np.zeros(n), "bad_input", float("nan"), np.zeros((6, n)), np.zeros(6))
        jac = self.arm.jacobian(q)
        task, target = (jac[:3], twist[:3]) if self.translation_only else (jac, twist)
        pinv = damped_pseudo_inverse(task)
        null = self.params.posture_gain * (self.posture - q) if null_velocity is None else null_velocity
        velocity = pinv @ target + (np.eye(n) - pinv @ task) @ null
        lower, upper = velocity_bounds(self.arm, q, self.params, self.rate_hz)
        velocity = scale_into(velocity, lower, upper)
        return IKResult(velocity, "pseudo_inverse", float("nan"), jac, twist)
