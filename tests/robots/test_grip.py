"""The grip alone: the power grasp on an object held at the grasp pose, released, carried."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from fingerflow.robots.grip import (
    GRAVITY_DIRECTIONS,
    choose_power_grasp_depth,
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


@pytest.mark.parametrize(("radius", "pick"), [(0.025, 0.1), (0.03, 0.0), (0.035, 0.0)])
def test_the_robots_grasp_depth_is_the_depth_rules_choice_on_the_roly_poly(
    neodavid: RobotSpec, radius: float, pick: float
) -> None:
    """robot.yaml's ``grasp_depth`` at the roly-poly's radii (Table 3's 5 and 7 cm, the
    scenario's 6 cm): from the grasp fitted on the 6 cm cylinder, the rule deepens to the first
    depth at which the confirmation's n_c = 6 joints and a margin of 2 feel the roly-poly of that
    radius (at ``x*3 = max(3 cm, r)``, as ``fingerflow grip roly_poly --choose --radius``) in
    every gravity direction, and it is held in all four. The table takes that pick, or at 2.5 cm
    the 5 cm bottle's deeper one (the next test)."""
    scenario = load_scenario(SHIPPED["roly_poly"])
    assert scenario.bottle is not None
    bottle = replace(scenario.bottle, radius=radius)
    params = scenario.controller.finger_flow
    flow = replace(params.flow, attractor_height=max(params.flow.attractor_height, radius))
    base = params.with_changes(flow=flow, power_grasp=neodavid.finger_flow.power_grasp)
    choice = choose_power_grasp_depth(neodavid, bottle, base, torque_min=0.1, joints_min=6)
    assert choice.depth == pytest.approx(pick), choice
    assert choice.engaged[-1] >= 8 and all(e < 8 for e in choice.engaged[:-1]) and choice.held[-1] == 4, choice
    if radius > 0.025:
        assert choice.depth == pytest.approx(neodavid.grasp_depth_for(radius)), choice
        assert np.allclose(choice.power_grasp, neodavid.power_grasp_for(radius))
    else:
        assert choice.depth < neodavid.grasp_depth_for(radius)


def test_the_robots_grasp_depth_at_2_5_cm_is_the_depth_rules_choice_on_the_5_cm_bottle(neodavid: RobotSpec) -> None:
    """robot.yaml's ``grasp_depth`` at 2.5 cm is the rule's pick on the experiments' bottle (5 cm,
    30 cm, 500 g, x* 3 cm); the fitted grasp engages exactly n_c = 6 of its joints."""
    fitted = neodavid.finger_flow
    choice = choose_power_grasp_depth(neodavid, _ketchup(), fitted, torque_min=0.1, joints_min=6)
    assert choice.depth == pytest.approx(neodavid.grasp_depth_for(0.025)) == pytest.approx(0.2), choice
    assert choice.engaged[0] <= 6 and choice.engaged[1] < 8 <= choice.engaged[2] and choice.held[2] == 4, choice
    scenario = load_scenario(SHIPPED["tabletop"])  # and the scenario runs with that grasp
    assert np.allclose(scenario.controller.finger_flow.power_grasp, choice.power_grasp)
