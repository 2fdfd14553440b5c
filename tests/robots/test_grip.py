"""The grip alone: the power grasp on an object held at the grasp pose, released, carried."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from fingerflow.robots.grip import GRAVITY_DIRECTIONS, grip_check, object_rotation
from fingerflow.robots.scene import GraspObject
from fingerflow.robots.spec import RobotSpec

ROLY_POLY = GraspObject(radius=0.03, height=0.2, mass=0.4, com_offset=-0.085, round_base=True)


@pytest.mark.parametrize("gravity", GRAVITY_DIRECTIONS)
def test_gravity_points_where_it_is_named_in_the_objects_frame(neodavid: RobotSpec, gravity: str) -> None:
    params = neodavid.finger_flow
    rotation = object_rotation(params, gravity)
    assert np.allclose(rotation.T @ rotation, np.eye(3)) and np.isclose(np.linalg.det(rotation), 1.0)
    down = rotation.T @ np.array([0.0, 0.0, -1.0])  # world gravity in the object's frame
    palm = params.desired_rotation.T @ np.array([0.0, 0.0, 1.0])
    axis = np.array([0.0, 0.0, 1.0])
    expected = {"axial": -axis, "out_of_palm": palm, "into_palm": -palm, "across": np.cross(palm, axis)}[gravity]
    assert np.allclose(down, expected)


def test_an_unknown_direction_is_named(neodavid: RobotSpec) -> None:
    with pytest.raises(ValueError, match="gravity: must be one of"):
        object_rotation(neodavid.finger_flow, "sideways")


def test_the_power_grasp_holds_the_roly_poly_and_open_fingers_do_not(neodavid: RobotSpec) -> None:
    # the roly-poly scenario's x* (0, 0, 3 cm): the 6 cm bottle rests on the palm
    params = neodavid.finger_flow.with_changes(flow=replace(neodavid.finger_flow.flow, attractor_height=0.03))
    closed = grip_check(neodavid, ROLY_POLY, params, "axial")
    assert closed.held and closed.carry_shift_m < 0.02, closed
    assert {"thumb_middle", "index_distal"} <= set(closed.forces) and sum(closed.forces.values()) > 10.0
    open_hand = grip_check(neodavid, ROLY_POLY, params, "out_of_palm", power_grasp=params.hand_cage)
    assert not open_hand.held and not open_hand.forces, open_hand
