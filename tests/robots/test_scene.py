from __future__ import annotations

import numpy as np
import pytest
from fingerflow.robots.plant import Plant
from fingerflow.robots.scene import TABLE_THICKNESS, Bottle, Scene, Table
from fingerflow.robots.spec import RobotSpec


def test_a_bottle_stands_on_a_table_of_the_given_height(neodavid: RobotSpec) -> None:
    table = Table(position=(0.7, 0.4), height=0.9)
    bottle = Bottle(position=(0.7, 0.4, 0.9 + 0.15 + 0.002), mass=0.5)
    plant = Plant(neodavid, Scene(table=table, bottle=bottle))
    plant.step(np.zeros(5), neodavid.finger_configuration("hand_cage"), steps=1000)
    centre = plant.body_pose("bottle")[:3, 3]
    assert centre[2] == pytest.approx(0.9 + 0.15, abs=2e-3)
    assert plant.model.body_mass[plant.model.body("bottle").id] == pytest.approx(0.5)
    top = plant.model.geom("table_top")
    assert plant.data.geom_xpos[top.id][2] + TABLE_THICKNESS / 2 == pytest.approx(0.9)


def test_the_centre_of_mass_is_settable(neodavid: RobotSpec) -> None:
    bottle = Bottle(position=(2.0, 0.0, 1.0), com_offset=-0.1)
    plant = Plant(neodavid, Scene(bottle=bottle))
    body = plant.model.body("bottle").id
    assert np.allclose(plant.model.body_ipos[body], [0.0, 0.0, -0.1])
    assert np.all(bottle.inertia() > 0)


def test_a_hung_bottle_swings_on_its_rope(neodavid: RobotSpec) -> None:
    anchor = (1.5, 0.0, 2.0)
    bottle = Bottle(position=(1.7, 0.0, 1.35), rope_anchor=anchor)  # rope taut, off the vertical
    length = float(np.linalg.norm(np.array([1.7, 0.0, 1.5]) - anchor))
    plant = Plant(neodavid, Scene(bottle=bottle))
    xs = []
    for _ in range(100):
        plant.step(np.zeros(5), neodavid.finger_configuration("hand_cage"), steps=10)
        top = plant.body_pose("bottle") @ np.array([0, 0, 0.15, 1.0])
        assert np.linalg.norm(top[:3] - anchor) <= length + 2e-3
        xs.append(top[0])
    assert min(xs) < 1.6  # it swung back toward the vertical below the anchor


def test_bad_scene_values_are_named() -> None:
    with pytest.raises(ValueError, match=r"bottle.radius must be a finite number > 0, got -0.01"):
        Bottle(radius=-0.01)
    with pytest.raises(ValueError, match=r"table.height must be a finite number > 0"):
        Table(height=0.0)
    with pytest.raises(ValueError, match=r"bottle.orientation must be a rotation matrix"):
        Bottle(orientation=np.diag([1.0, 1.0, -1.0]))
    with pytest.raises(ValueError, match=r"bottle.com_offset must lie inside the bottle"):
        Bottle(com_offset=0.2)
