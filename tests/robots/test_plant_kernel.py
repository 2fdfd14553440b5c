from __future__ import annotations

import numpy as np
from fingerflow.robots.plant_kernel import clamp_references, external_forces, first_hand_contact, ramp_references


def test_only_contacts_between_the_robot_and_the_world_outside_it_count() -> None:
    """Bodies 1-2 are the robot, 3 the bottle, 4 the table; geom g sits on body g."""
    is_robot = np.array([False, True, True, False, False])
    geom_body = np.arange(5)
    is_contact = np.array([False, True])  # constraint type 1 is a contact, 0 is not
    #          robot-robot, robot-bottle, bottle-table, robot-table, a joint limit (type 0)
    geom1 = np.array([1, 2, 3, 1, 0])
    geom2 = np.array([2, 3, 4, 4, 0])
    efc_type = np.array([1, 1, 1, 1, 1, 0])
    efc_id = np.array([0, 1, 1, 2, 3, 4])  # the robot-bottle contact has two rows (a cone)
    force = np.array([1.0, 2.0, 3.0, 4.0, 5.0, 6.0])
    forces, left = external_forces(efc_type, force, efc_id, geom1, geom2, geom_body, is_contact, is_robot, -1)
    assert left and np.array_equal(forces, [0.0, 2.0, 3.0, 0.0, 5.0, 0.0])
    only_bottle, left = external_forces(efc_type, force, efc_id, geom1, geom2, geom_body, is_contact, is_robot, 3)
    assert left and np.array_equal(only_bottle, [0.0, 2.0, 3.0, 0.0, 0.0, 0.0])
    none, left = external_forces(efc_type[:1], force[:1], efc_id[:1], geom1, geom2, geom_body, is_contact, is_robot, -1)
    assert not left and np.array_equal(none, [0.0])


def test_the_first_hand_contact_with_a_body_in_contact_order() -> None:
    """Bodies 1-2 are the hand, 3 the arm, 4 the bottle, 5 the table; geom g sits on body g."""
    is_hand = np.array([False, True, True, False, False, False])
    geom_body = np.arange(6)
    #        bottle-table, arm-bottle, table-hand 2, bottle-hand 2, hand 1-bottle
    geom1 = np.array([4, 3, 5, 4, 1])
    geom2 = np.array([5, 4, 2, 2, 4])
    assert first_hand_contact(geom1, geom2, geom_body, is_hand, 4) == (3, 2)
    assert first_hand_contact(geom1[[0, 1, 2, 4]], geom2[[0, 1, 2, 4]], geom_body, is_hand, 4) == (3, 1)
    assert first_hand_contact(geom1[:3], geom2[:3], geom_body, is_hand, 4) == (-1, -1)
    assert first_hand_contact(geom1[:0], geom2[:0], geom_body, is_hand, 4) == (-1, -1)


def test_the_servo_references_ramp_and_stay_near_their_joints_as_the_numpy_forms_did(rng: np.random.Generator) -> None:
    """The compiled ramp and anti-windup give the numpy expressions they replace bit for bit
    (the trials' rows do not move), on indices out of order, in place, and nowhere else."""
    ctrl, target, step = rng.normal(size=9), rng.normal(size=4), rng.uniform(0.0, 0.5, 4)
    actuators = np.array([7, 2, 5, 0])
    expected = ctrl.copy()
    expected[actuators] = ctrl[actuators] + np.minimum(np.maximum(target - ctrl[actuators], -step), step)
    ramp_references(ctrl, actuators, target, step)
    assert np.array_equal(ctrl, expected)
    act, qpos = rng.normal(size=6), rng.normal(size=8)
    activations, joints = np.array([4, 1, 3]), np.array([0, 6, 2])
    expected = act.copy()
    expected[activations] = np.minimum(np.maximum(act[activations], qpos[joints] - 0.05), qpos[joints] + 0.05)
    clamp_references(act, activations, qpos, joints, 0.05)
    assert np.array_equal(act, expected)
