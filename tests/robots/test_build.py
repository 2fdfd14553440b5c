from __future__ import annotations

import numpy as np
from fingerflow.robots.neodavid.build import URDF, build_urdf
from fingerflow.robots.urdf import rpy_of


def test_the_committed_urdf_is_what_the_builder_makes() -> None:
    assert URDF.read_text() == build_urdf(), "run `python -m fingerflow.robots.neodavid.build`"


def test_rpy_round_trip(rng: np.random.Generator) -> None:
    for _ in range(100):
        roll, pitch, yaw = rng.uniform(-np.pi, np.pi), rng.uniform(-1.5, 1.5), rng.uniform(-np.pi, np.pi)
        rx = np.array([[1, 0, 0], [0, np.cos(roll), -np.sin(roll)], [0, np.sin(roll), np.cos(roll)]])
        ry = np.array([[np.cos(pitch), 0, np.sin(pitch)], [0, 1, 0], [-np.sin(pitch), 0, np.cos(pitch)]])
        rz = np.array([[np.cos(yaw), -np.sin(yaw), 0], [np.sin(yaw), np.cos(yaw), 0], [0, 0, 1]])
        assert np.allclose(rpy_of(rz @ ry @ rx), (roll, pitch, yaw))
