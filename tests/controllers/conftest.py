"""Robots and controllers loaded once per session."""

from __future__ import annotations

import pytest
from fingerflow.robots.load import load_spec
from fingerflow.robots.pinocchio_model import PinocchioRobot

from fingerflow.controller import FingerFlow


@pytest.fixture(scope="session")
def neodavid_robot() -> PinocchioRobot:
    return PinocchioRobot(load_spec("neodavid"))


@pytest.fixture(scope="session")
def xarm_robot() -> PinocchioRobot:
    return PinocchioRobot(load_spec("allegro_xarm7"))


@pytest.fixture(scope="session")
def neodavid_ff(neodavid_robot: PinocchioRobot) -> FingerFlow:
    return FingerFlow(neodavid_robot.spec.finger_flow)
