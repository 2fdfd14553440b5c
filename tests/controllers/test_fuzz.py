"""DifferentialIK.solve's contract (controllers/fuzz.py): never raises, a finite command in the
joint limits' box for any finite input, ``bad_input`` for any malformed one."""

from __future__ import annotations

import numpy as np
import pytest
from fingerflow.controllers.fuzz import fuzz_solve
from fingerflow.controllers.ik import DifferentialIK, velocity_bounds
from fingerflow.robots.pinocchio_model import PinocchioRobot


@pytest.fixture(scope="module")
def ik(neodavid_robot: PinocchioRobot) -> DifferentialIK:
    return DifferentialIK(neodavid_robot)


def test_solve_keeps_its_contract_on_inputs_of_every_magnitude_and_kind(ik: DifferentialIK) -> None:
    report = fuzz_solve(ik, 1000, 300, np.random.default_rng(0)).as_dict()
    assert report["calls"] == 1000 and report["bad_calls"] == 300
    assert report["raised"] == report["nan"] == report["unbounded"] == report["bad_not_refused"] == 0, report


@pytest.mark.parametrize("distance", [1e13, 1e200, 1e308])
def test_a_far_point_or_a_huge_twist_gives_a_bounded_command(ik: DifferentialIK, distance: float) -> None:
    """Issue 16, item 5: |point| >= 1e13 raised LinAlgError (the damped fallback); huge
    twists gave NaN."""
    q = ik.arm.home.copy()
    lower, upper = velocity_bounds(ik.arm, q, ik.params)
    for point, twist in (
        (np.array([1.0, 0.0, 0.0]) * distance, np.array([0.1, 0, 0, 0, 0, 0.5])),
        (np.array([0.1, 0.0, 0.1]), np.array([1.0, 0, 0, 0, 1.0, 0]) * distance),
    ):
        out = ik.solve(q, twist, point)
        assert np.isfinite(out.velocity).all() and out.mode != "bad_input"
        assert (out.velocity >= lower - 1e-12).all() and (out.velocity <= upper + 1e-12).all()


@pytest.mark.parametrize(
    "twist", ["fast", {"v": 1.0}, [[0.0] * 3, [0.0] * 2], [10**400] + [0] * 5, np.zeros(6) + 1j, None]
)
def test_malformed_input_is_bad_input_not_an_exception(ik: DifferentialIK, twist: object) -> None:
    out = ik.solve(ik.arm.home.copy(), twist)  # type: ignore[arg-type]
    assert out.mode == "bad_input" and not out.velocity.any()
