"""The carriers of the hand (scenarios/carrier.py): what the arm does after the grasp."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from fingerflow.controllers.sequence import Phase
from fingerflow.scenarios.carrier import ArmCarrier
from fingerflow.scenarios.spec import scenario_from_dict
from fingerflow.scenarios.trial import Trial

from fingerflow._yaml import ConfigError


@pytest.mark.parametrize("lift", [0.0, 0.1])
def test_the_arm_lifts_the_hand_as_the_pour_begins(lift: float, tmp_path: Path) -> None:
    """``sequence.lift_speed``: at the start of the pour's blend (``k ≈ 0``) the arm's
    command is the IK's for lifting ``{H}`` along the world's ``z`` at that speed; at ``0``
    (the paper's Eq. (D.1)) it is Finger Flow's reference, whatever its twist. Either goes
    in the asked direction at a share of the asked speed no larger than the one the IK's
    ``scale_weight`` pulls toward, ``s₀ = min(1, w_s / 2)`` (neoDavid's ``w_s = 1``: a half,
    less where holding ``ω = 0`` costs the 5 joints some of it: the lift runs at 0.42)."""
    scenario = scenario_from_dict({"kind": "roly_poly", "sequence": {"lift_speed": lift}}, tmp_path)
    assert scenario.sequence.lift_speed == lift
    run = Trial(scenario, 0)
    carrier, robot = run.carrier, run.robot
    assert isinstance(carrier, ArmCarrier)
    q = run.plant.q()
    carrier.hand_pose()
    carrier.sequence._enter(Phase.POUR, 0.0)
    away = np.array([0.0, 0.05, 0.0, 0.0, 0.0, 0.0])  # FF's reference: 5 cm/s along x2 of {H}
    carrier.command(0.0, away, run.ff.attractor, run.ff.params.hand_cage, np.zeros(20))
    dt = 1e-4
    moved = q.copy()
    moved[: len(robot.spec.arm_active)] += carrier._motion * dt
    before, after = robot.arm_frame_pose(q, "hand"), robot.arm_frame_pose(moved, "hand")
    velocity = (after[:3, 3] - before[:3, 3]) / dt  # world [m/s]
    expected = np.array([0.0, 0.0, lift]) if lift else before[:3, :3] @ away[:3]
    pull = min(1.0, scenario.controller.ik.scale_weight / 2.0)
    share = float(velocity @ expected / (expected @ expected))
    assert 0.8 * pull <= share <= pull + 0.05, (share, pull)
    # along the direction asked, to 5 % of its speed (5 joints: the hand turns a little for ω = 0)
    assert np.linalg.norm(velocity - share * expected) < 0.05 * np.linalg.norm(expected), (velocity, expected)


def test_a_negative_lift_speed_is_named(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="lift_speed"):
        scenario_from_dict({"kind": "roly_poly", "sequence": {"lift_speed": -0.1}}, tmp_path)
