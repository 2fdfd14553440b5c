"""One model, three loaders: Pinocchio, MuJoCo and yourdfpy agree (both robots)."""

from __future__ import annotations

import numpy as np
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
