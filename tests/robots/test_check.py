"""One model, three loaders: Pinocchio, MuJoCo and yourdfpy agree (both robots)."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
from fingerflow.robots.check import YourdfpyLoad, kinematics, rotation_angle
from fingerflow.robots.spec import RobotSpec


def test_three_loaders_agree_on_every_frame(spec: RobotSpec, rng: np.random.Generator) -> None:
    figures = kinematics(spec, 1000, rng)
    assert figures["mujoco_max_error_m"] < 1e-6 and figures["mujoco_max_error_rad"] < 1e-6
    assert figures["yourdfpy_max_error_m"] < 1e-6 and figures["yourdfpy_max_error_rad"] < 1e-6
    assert figures["limits_max_error"] == 0.0 and figures["effort_max_error"] == 0.0


def test_yourdfpy_loads_the_urdf_without_a_warning(spec: RobotSpec) -> None:
    assert YourdfpyLoad(spec).warnings == []


def test_rotation_angle_is_accurate_for_small_angles() -> None:
    angle = 3e-9
    c, s = np.cos(angle), np.sin(angle)
    rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    assert abs(rotation_angle(np.eye(3), rot) - angle) < 1e-15
    assert abs(rotation_angle(np.eye(3), np.diag([1.0, -1.0, -1.0])) - np.pi) < 1e-12


# The coverage figures each robot's README quotes, as `fingerflow robot check NAME --seed 7`
# computes them (the coverage's own stream of the seed: [7, 1]).
COVERAGE_QUOTES = {
    "coverage_cage": r"\*\*(\d+\.\d) % at the hand\s+cage\*\*",
    "coverage_power": r"(\d+\.\d) % at\s+the\s+power grasp",
    "coverage_between_min": r"(\d+\.\d) % \(worst\)",
    "coverage_between_median": r"(\d+\.\d) % \(median\)",
}


@pytest.mark.parametrize("name", ["neodavid", "allegro_xarm7"])
def test_the_readmes_coverage_figures_are_the_commands(name: str) -> None:
    """Issue 16: a README quoted coverage figures the command no longer gave (88.1 % against
    78.5 %): each figure is recomputed here and must match within 1 point."""
    from fingerflow.robots.check import hull_coverage
    from fingerflow.robots.load import load_spec

    spec = load_spec(name)
    text = (spec.folder / "README.md").read_text()
    figures = hull_coverage(spec, np.random.default_rng([7, 1]))
    for key, pattern in COVERAGE_QUOTES.items():
        found = re.search(pattern, text)
        assert found, f"{name}'s README quotes no {key} ({pattern})"
        assert abs(float(found.group(1)) - 100 * figures[key]) < 1.0, (key, found.group(1), figures[key])
    main = (Path(__file__).resolve().parents[2] / "README.md").read_text()
    quoted = re.search(rf"robots/{name}/`.*?(\d+\.\d) % at the hand cage", main, re.DOTALL)
    assert quoted and abs(float(quoted.group(1)) - 100 * figures["coverage_cage"]) < 1.0
