from __future__ import annotations

import numpy as np
from fingerflow.controllers.pseudo_inverse import PseudoInverseIK, damped_pseudo_inverse
from fingerflow.robots.pinocchio_model import PinocchioRobot


def test_eq22_tracks_the_translation_and_keeps_the_null_space_out(
    neodavid_robot: PinocchioRobot, rng: np.random.Generator
) -> None:
    ik = PseudoInverseIK(neodavid_robot)
    span = ik.arm.upper - ik.arm.lower
    for _ in range(50):
        q = rng.uniform(ik.arm.lower + 0.2 * span, ik.arm.upper - 0.2 * span)
        twist = rng.normal(size=6) * 0.02
        if np.linalg.svd(ik.arm.jacobian(q)[:3], compute_uv=False).min() < 0.05:
            continue
        plain = ik.solve(q, twist, null_velocity=np.zeros(5))
        pulled = ik.solve(q, twist, null_velocity=rng.normal(size=5) * 0.1)
        j_t = plain.jacobian[:3]
        assert plain.translation_error < 1e-9  # footnote 7: J_T only, tracked exactly
        assert np.allclose(j_t @ pulled.velocity, j_t @ plain.velocity, atol=1e-9)


def test_damping_bounds_the_inverse_near_a_singularity() -> None:
    jac = np.array([[1.0, 0.0, 0.0], [0.0, 1e-9, 0.0]])
    pinv = damped_pseudo_inverse(jac)
    assert np.all(np.isfinite(pinv)) and np.abs(pinv).max() < 100
    assert np.allclose(damped_pseudo_inverse(np.eye(3)), np.eye(3))
