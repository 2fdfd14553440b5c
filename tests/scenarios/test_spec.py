"""Scenario files (scenarios/spec.py): counts a user can mistype are bounded, every error
names its field."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml
from fingerflow.scenarios.spec import MAX_DURATION_S, MAX_TRIALS, SHIPPED, load_scenario

from fingerflow._yaml import ConfigError


def _file(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "s.yaml"
    path.write_text("kind: roly_poly\n" + text)
    return path


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("trials: 1000000000000000\n", rf"trials: must be in \[1, {MAX_TRIALS}\]"),
        ("trials: 2.5\n", "trials: must be a whole number"),
        ("duration: 1.0e+12\n", f"duration: must be <= {MAX_DURATION_S}"),
        ("duration: 1e12\n", f"duration: must be <= {MAX_DURATION_S}"),
        ("seed: -1\n", r"seed: must be in \[0, "),
        ("tracker: {rate_hz: 1.0e+9}\n", "tracker.rate_hz: must be <="),
        ("setup: {thumb_sector: ten}\n", "setup.thumb_sector: must be a number"),
        ("controller: {rate_hz: 1e12}\n", "controller.rate_hz: must be <="),
    ],
)
def test_absurd_counts_and_times_are_refused_with_the_field(tmp_path: Path, text: str, message: str) -> None:
    """Issue 16, item 4: trials 1e15 exhausted memory; duration 1e12 never ended; 1e12 was text."""
    with pytest.raises(ConfigError, match=message):
        load_scenario(_file(tmp_path, text))


def test_the_limits_hold_for_every_way_of_building_a_scenario(tmp_path: Path) -> None:
    scenario = load_scenario(SHIPPED["roly_poly"])
    with pytest.raises(ConfigError, match="trials: must be in"):
        scenario.with_trials(trials=MAX_TRIALS + 1)
    with pytest.raises(ConfigError, match="trials: must be a whole number"):
        scenario.with_trials(trials=0)
    with pytest.raises(ConfigError, match="seed: must be"):
        scenario.with_trials(seed=-1)


def test_a_tabletop_out_of_reach_blames_the_table_not_the_distance(tmp_path: Path) -> None:
    """Issue 16: ``table_centre: [5, 5]`` was blamed on ``setup.start_distance``."""
    from fingerflow.robots.pinocchio_model import PinocchioRobot
    from fingerflow.scenarios.start import draw_setup

    data = yaml.safe_load(SHIPPED["tabletop"].read_text())
    data["setup"] = {"table_centre": [5.0, 5.0]}
    path = tmp_path / "far.yaml"
    path.write_text(yaml.safe_dump(data))
    scenario = load_scenario(path)
    with pytest.raises(ValueError, match=r"found no start.*setup\.table_centre") as error:
        draw_setup(scenario, 0, PinocchioRobot(scenario.robot), tries=50)
    reasons = str(error.value).split("of the draws: ")[1].split("; ")
    assert sum(int(r.split(" ", 1)[0]) for r in reasons) == 50
    assert all("setup.table_centre" in r or "setup.grid_span" in r for r in reasons), reasons


def test_a_nested_override_keeps_the_defaults_beside_it(tmp_path: Path) -> None:
    """Issue 17: ``desired_rotation: {angle_deg: 80}`` failed with "axis: missing" in a
    scenario: every layer merges deeply now (one merge)."""
    import numpy as np

    from fingerflow._yaml import deep_merge

    scenario = load_scenario(_file(tmp_path, "controller: {finger_flow: {desired_rotation: {angle_deg: 80}}}\n"))
    from fingerflow._yaml import load_mapping
    from fingerflow.params import axis_angle, spun

    shipped = load_mapping(scenario.robot.urdf.parent / "finger_flow.yaml")["desired_rotation"]
    turned = axis_angle(np.asarray(shipped["axis"], dtype=float), np.radians(80))  # the robot's axis, the new angle
    expected = spun(turned, shipped.get("spin_deg", 0.0))  # and the robot's spin, if it gives one
    assert np.allclose(scenario.controller.finger_flow.desired_rotation, expected)
    assert deep_merge({"a": {"b": 1, "c": [1, 2]}, "d": "x"}, {"a": {"c": [3]}, "d": {"e": 1}}) == {
        "a": {"b": 1, "c": [3]},
        "d": {"e": 1},
    }
