"""The grip alone: the power grasp on an object held at the grasp pose, released, carried."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from fingerflow.robots.grip import (
    GRAVITY_DIRECTIONS,
    choose_power_grasp_depth,
    deepened,
    grip_check,
    object_rotation,
)
from fingerflow.robots.scene import GraspObject
from fingerflow.robots.spec import RobotSpec
from fingerflow.scenarios.spec import SHIPPED, load_scenario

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
    assert closed.engaged >= 6, closed  # the confirmation's n_c (Sec. 6) through the hold's last half second
    open_hand = grip_check(neodavid, ROLY_POLY, params, "out_of_palm", power_grasp=params.hand_cage)
    assert not open_hand.held and not open_hand.forces and open_hand.engaged == 0, open_hand
    # a threshold above every contact's torque engages nothing: the count is the threshold's
    assert grip_check(neodavid, ROLY_POLY, params, "axial", torque_min=1e3).engaged == 0


def _ketchup() -> GraspObject:
    """The experiments' bottle (Sec. 6: 5 cm, 30 cm, 500 g), as the tabletop scenario has it."""
    bottle = load_scenario(SHIPPED["tabletop"]).bottle
    assert bottle is not None and bottle.radius == 0.025
    return bottle


def test_deepening_flexes_only_the_metacarpal_joints_of_the_fingers_but_the_thumb(neodavid: RobotSpec) -> None:
    params = neodavid.finger_flow
    change = (deepened(params, neodavid, 0.3) - params.power_grasp).reshape(5, 4)
    assert next(iter(neodavid.fingers)) == "thumb" and np.all(change[0] == 0.0)
    assert np.allclose(change[1:, 1], 0.3) and np.all(change[1:, [0, 2, 3]] == 0.0)


def test_the_shipped_power_grasp_is_the_depth_rules_choice_on_the_5_cm_bottle(neodavid: RobotSpec) -> None:
    """From the grasp fitted on the 6 cm cylinder (the shipped one 0.2 rad shallower), the rule
    deepens to the first depth at which twice the confirmation's n_c = 6 joints feel the 5 cm
    bottle in every gravity direction: the shipped grasp. The fitted grasp engaged 6 exactly."""
    params = neodavid.finger_flow
    fitted = params.with_changes(power_grasp=deepened(params, neodavid, -0.2))
    choice = choose_power_grasp_depth(neodavid, _ketchup(), fitted, torque_min=0.1, joints_min=6)
    assert choice.depth == pytest.approx(0.2) and np.allclose(choice.power_grasp, params.power_grasp), choice
    assert choice.engaged[0] <= 6 and choice.engaged[1] < 12 <= choice.engaged[2] and choice.held[2] == 4, choice
