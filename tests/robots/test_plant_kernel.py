from __future__ import annotations

import numpy as np
from fingerflow.robots.plant_kernel import external_forces, first_hand_contact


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
