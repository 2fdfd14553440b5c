"""Robots loaded once per session (building the MuJoCo and Pinocchio models takes time)."""

from __future__ import annotations

import pytest
from fingerflow.robots.load import available, load_spec
from fingerflow.robots.pinocchio_model import PinocchioRobot
from fingerflow.robots.spec import RobotSpec

ROBOTS = ("neodavid", "allegro_xarm7")


@pytest.fixture(scope="session", params=ROBOTS)
def spec(request: pytest.FixtureRequest) -> RobotSpec:
    assert request.param in available()
    return load_spec(request.param)


@pytest.fixture(scope="session")
def neodavid() -> RobotSpec:
    return load_spec("neodavid")


@pytest.fixture(scope="session")
def pin_robot(spec: RobotSpec) -> PinocchioRobot:
    return PinocchioRobot(spec)
