"""Each scenario kind runs one short trial end to end (the runner's first cut)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from fingerflow.scenarios.spec import KINDS, scenario_from_dict
from fingerflow.scenarios.trial import run_trial

from fingerflow._yaml import ConfigError

OUTCOMES = {"success", "dropped", "finger_collision", "knocked_away", "lost_tracking", "timeout"}


@pytest.mark.parametrize("kind", KINDS)
def test_a_short_trial_runs_and_reports(kind: str, tmp_path: Path) -> None:
    scenario = scenario_from_dict({"kind": kind, "duration": 0.5, "seed": 3}, tmp_path, kind)
    row = run_trial(scenario, 0, tmp_path / "trajectories")
    assert row["trial"] == 0 and row["outcome"] in OUTCOMES and row["region"] in ("palmar", "dorsal")
    assert row["simulated_s"] == pytest.approx(0.5, abs=0.002)
    saved = np.load(tmp_path / "trajectories" / "trial_00000.npz")
    assert saved["q"].shape[1] == len(scenario.robot.full_joints) and len(saved["t"]) >= 40


def test_the_same_seed_gives_the_same_row(tmp_path: Path) -> None:
    scenario = scenario_from_dict({"kind": "roly_poly", "duration": 0.3, "seed": 5}, tmp_path)
    a, b = run_trial(scenario, 1), run_trial(scenario, 1)
    for row in (a, b):
        row.pop("wall_s")
    assert a == b


def test_bad_scenarios_are_named(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match=r"kind: must be one of"):
        scenario_from_dict({"kind": "juggling"}, tmp_path)
    with pytest.raises(ConfigError, match=r"object.mass: must be > 0(.0)?, got -0.5"):
        scenario_from_dict({"kind": "tabletop", "object": {"mass": -0.5}}, tmp_path)
    with pytest.raises(ConfigError, match=r"colour: unknown field"):
        scenario_from_dict({"kind": "tabletop", "colour": "red"}, tmp_path)
    with pytest.raises(ConfigError, match=r"setup.grid: must be >= 1"):
        scenario_from_dict({"kind": "tabletop", "setup": {"grid": 0}}, tmp_path)
    with pytest.raises(ConfigError, match=r"controller.rate_hz: the plant steps at 1000 Hz"):
        scenario_from_dict({"kind": "tabletop", "controller": {"rate_hz": 300}}, tmp_path)
    with pytest.raises(ConfigError, match=r"torque_source: must be one of \['external', 'object'\], got 'tactile'"):
        scenario_from_dict({"kind": "tabletop", "torque_source": "tactile"}, tmp_path)
    with pytest.raises(ConfigError, match=r"gain: must be \[a1, a1, a3\]"):
        scenario_from_dict({"kind": "tabletop", "controller": {"finger_flow": {"gain": [1, 2, 3]}}}, tmp_path)
