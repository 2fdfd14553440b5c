from __future__ import annotations

import numpy as np
import pytest
from fingerflow.robots.plant import Plant
from fingerflow.robots.scene import TABLE_THICKNESS, GraspObject, Scene, Table
from fingerflow.robots.spec import RobotSpec


def test_a_bottle_stands_on_a_table_of_the_given_height(neodavid: RobotSpec) -> None:
    table = Table(position=(0.7, 0.4), height=0.9)
    bottle = GraspObject(position=(0.7, 0.4, 0.9 + 0.15 + 0.002), mass=0.5)
    plant = Plant(neodavid, Scene(table=table, bottle=bottle))
    plant.step(np.zeros(5), neodavid.finger_configuration("hand_cage"), steps=1000)
    centre = plant.body_pose("bottle")[:3, 3]
    assert centre[2] == pytest.approx(0.9 + 0.15, abs=2e-3)
    assert plant.model.body_mass[plant.model.body("bottle").id] == pytest.approx(0.5)
    top = plant.model.geom("table_top")
    assert plant.data.geom_xpos[top.id][2] + TABLE_THICKNESS / 2 == pytest.approx(0.9)


def test_the_centre_of_mass_is_settable(neodavid: RobotSpec) -> None:
    bottle = GraspObject(position=(2.0, 0.0, 1.0), com_offset=-0.1)
    plant = Plant(neodavid, Scene(bottle=bottle))
    body = plant.model.body("bottle").id
    assert np.allclose(plant.model.body_ipos[body], [0.0, 0.0, -0.1])
    assert np.all(bottle.inertia() > 0)


def test_the_bottle_sets_its_friction_against_the_hand_and_the_table(neodavid: RobotSpec) -> None:
    def frictions(bottle: GraspObject) -> tuple[set[float], float]:
        model = Plant(neodavid, Scene(bottle=bottle)).model
        pads = {float(model.geom_friction[g, 0]) for g in range(model.ngeom) if model.geom_priority[g] == 1}
        return pads, float(model.geom_friction[model.geom("bottle").id, 0])

    assert frictions(GraspObject(position=(2.0, 0.0, 1.0), friction=0.4)) == ({neodavid.plant.pads.friction[0]}, 0.4)
    # the pads win every hand contact (priority), so the bottle's grip on the hand is theirs
    assert frictions(GraspObject(position=(2.0, 0.0, 1.0), friction=0.4, hand_friction=2.4)) == ({2.4}, 0.4)
    with pytest.raises(ValueError, match=r"bottle.hand_friction: must be > 0.0, got 0.0"):
        GraspObject(hand_friction=0.0)


def test_a_roly_poly_rocks_in_place_where_a_flat_one_slides(neodavid: RobotSpec) -> None:
    """The same push (0.6 m/s at the centre) on a cylinder with its centre of mass 1.5 cm above
    its bottom: on a hemispherical base it rocks in place and rights itself (the paper's
    "swing like a Roly-Poly toy"); on a flat base it slides without rocking."""
    tilts = {}
    for round_base in (True, False):
        bottle = GraspObject(
            position=(1.5, 0.0, 1.0 + 0.1 + 1e-4),
            radius=0.03,
            height=0.2,
            mass=0.4,
            com_offset=-0.085,
            round_base=round_base,
        )
        plant = Plant(neodavid, Scene(table=Table(position=(1.5, 0.0), height=1.0), bottle=bottle))
        dof = plant.model.jnt_dofadr[plant.model.joint("bottle_free").id]
        plant.data.qvel[dof] = 0.6
        hold = plant.q()[len(neodavid.arm_joints) :]
        tilt = []
        for _ in range(300):
            plant.step(np.zeros(len(neodavid.arm_active)), hold, steps=10)
            pose = plant.body_pose("bottle")
            tilt.append(float(np.degrees(np.arccos(np.clip(pose[2, 2], -1.0, 1.0)))))
        tilts[round_base] = (max(tilt), tilt[-1], float(np.linalg.norm(pose[:2, 3] - [1.5, 0.0])))
    peak, last, moved = tilts[True]
    assert 10.0 < peak < 45.0 and last < peak and moved < 0.02, tilts
    assert tilts[False][0] < 2.0 and tilts[False][2] > 0.01, tilts


def test_a_hung_bottle_swings_on_its_rope(neodavid: RobotSpec) -> None:
    anchor = (1.5, 0.0, 2.0)
    bottle = GraspObject(position=(1.7, 0.0, 1.35), rope_anchor=anchor)  # rope taut, off the vertical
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
    with pytest.raises(ValueError, match=r"bottle.radius: must be > 0.0, got -0.01"):
        GraspObject(radius=-0.01)
    with pytest.raises(ValueError, match=r"table.height: must be > 0.0, got 0.0"):
        Table(height=0.0)
    with pytest.raises(ValueError, match=r"bottle.orientation must be a rotation matrix"):
        GraspObject(orientation=np.diag([1.0, 1.0, -1.0]))
    with pytest.raises(ValueError, match=r"bottle.com_offset must lie inside the bottle"):
        GraspObject(com_offset=0.2)
