"""The arm kept off the robot's own body: the rows are the distances' derivatives, the IK keeps
the clearance where an unconstrained arm would go through the torso."""

from __future__ import annotations

import dataclasses

import numpy as np
import pinocchio as pin
import pytest
from fingerflow.controllers.body_clearance import BodyClearance
from fingerflow.controllers.ik import DifferentialIK
from fingerflow.controllers.params import IKParams
from fingerflow.robots.load import load_spec
from fingerflow.robots.pinocchio_model import PinocchioRobot

from fingerflow._yaml import ConfigError


@pytest.fixture(scope="module")
def with_body() -> PinocchioRobot:
    """neoDavid with its torso and head named as the body (``robot.yaml``'s ``frames.body``)."""
    return PinocchioRobot(dataclasses.replace(load_spec("neodavid"), body_links=("base", "head")))


def _distances(clearance: BodyClearance, q: np.ndarray) -> np.ndarray:
    g, h = np.zeros((clearance.k, len(q))), np.zeros(clearance.k)
    clearance.rows(q, g, h)
    return clearance.distances.copy()


def test_pairs_are_the_arm_links_against_the_body(with_body: PinocchioRobot) -> None:
    clearance = DifferentialIK(with_body).clearance
    assert clearance is not None
    arms = {a for a, _ in clearance.pairs}
    assert {b for _, b in clearance.pairs} == {"base_0", "head_0"}
    assert {"upper_arm_1", "elbow_link_0", "forearm_link_0", "wrist_link_0", "hand_0"} == arms
    # the sphere at the shoulder's centre keeps its distance to the torso whatever the joints do
    assert "upper_arm_0" not in arms


def test_rows_are_the_distance_derivatives(with_body: PinocchioRobot, rng: np.random.Generator) -> None:
    """``-G[k] q̇ = ḋ_k`` against central differences, wherever a pair is within the influence
    and its distance is smooth (a flat cap parallel to a face of the torso has a kink: the
    one-sided differences disagree there, and such pairs are skipped; near one GJK places the
    nearest point only to about a millimetre, hence 1 mm/rad)."""
    ik = DifferentialIK(with_body, dataclasses.replace(IKParams.default(), body_influence=1.0))
    clearance = ik.clearance
    assert clearance is not None
    checked = 0
    for _ in range(60):
        q = ik.arm.model_configuration(rng.uniform(ik.arm.lower, ik.arm.upper))
        g, h = np.zeros((clearance.k, ik.n)), np.zeros(clearance.k)
        clearance.rows(q, g, h)
        d = clearance.distances.copy()
        for j in range(ik.n):
            step = np.zeros(ik.n)
            step[ik.arm.order[j]] = 1e-6
            ahead, behind = _distances(clearance, q + step) - d, d - _distances(clearance, q - step)
            derivative = (ahead + behind) / 2e-6
            smooth = np.abs(ahead - behind) < 1e-9  # [m] over 1 µrad: no kink
            for k in np.flatnonzero((d > 0.005) & (d < 1.0) & smooth):  # not touching
                assert -g[k, j] == pytest.approx(derivative[k], rel=0.02, abs=1e-3), (clearance.pairs[k], j)
                checked += 1
        assert np.all(h[d < 1.0] >= 0.0) and np.all(np.isinf(h[d >= 1.0]))
    assert checked > 500


def test_the_ik_keeps_the_arm_off_the_torso(with_body: PinocchioRobot) -> None:
    """The hand pushed toward the chest for 4 s: with the rows no pair comes closer than
    ``d_s`` (to the solver's rounding); without them the upper arm goes 5 cm into the torso."""
    shortest = {}
    for on in (True, False):
        ik = DifferentialIK(with_body)
        probe = DifferentialIK(with_body).clearance
        assert ik.clearance is not None and probe is not None
        if not on:
            ik.clearance = None
            ik._h[:] = np.inf
        q = ik.arm.home.copy()
        low = np.inf
        for _ in range(4000):
            ik.arm.jacobian(q)
            pin.updateFramePlacements(ik.arm.model, ik.arm.data)
            towards_chest = ik.arm.data.oMf[ik.arm.frame].rotation.T @ np.array([-0.2, 0.3, 0.0])
            q = q + ik.solve(q, np.r_[towards_chest, 0.0, 0.0, 0.0]).velocity / ik.rate_hz
            low = min(low, float(_distances(probe, ik.arm.model_configuration(q)).min()))
        shortest[on] = low
    assert shortest[True] >= ik.params.body_clearance - 1e-4
    assert shortest[False] < -0.05


def test_clearance_must_stay_below_the_influence() -> None:
    with pytest.raises(ConfigError, match="body_influence: must exceed body_clearance"):
        dataclasses.replace(IKParams.default(), body_clearance=0.1, body_influence=0.05)
    with pytest.raises(ConfigError, match=r"ik\.body_approach_speed"):
        IKParams.from_dict({"body_approach_speed": -1.0})


def test_a_robot_without_a_body_gets_no_rows(neodavid_robot: PinocchioRobot, xarm_robot: PinocchioRobot) -> None:
    for robot in (neodavid_robot, xarm_robot):  # neither names a body as shipped
        ik = DifferentialIK(robot)
        assert ik.clearance is None and ik._g.shape[0] == 0 and ik.arm.geometry is None


def test_an_unknown_body_link_is_named(with_body: PinocchioRobot) -> None:
    spec = dataclasses.replace(with_body.spec, body_links=("base", "torso"))
    with pytest.raises(ValueError, match=r"robot\.frames\.body: link 'torso' has no collision geometry"):
        DifferentialIK(PinocchioRobot(spec))
