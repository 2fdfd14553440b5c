"""The plant's per-tick work around ``mj_step``, compiled (numba): which contact constraints
count for ``τ_ext`` (:meth:`fingerflow.robots.plant.Plant.contact_torques`), the hand's first
touch, and the servos' references (the fingers' ramp, the arm's anti-windup), where numpy's
fancy indexing cost more than the step's physics left to Python (~27 µs of a tick)."""

from __future__ import annotations

import numpy as np

from fingerflow._checks import FloatArray
from fingerflow._jit import jit


@jit
def external_forces(
    efc_type: np.ndarray,
    efc_force: FloatArray,
    efc_id: np.ndarray,
    geom1: np.ndarray,
    geom2: np.ndarray,
    geom_body: np.ndarray,
    is_contact: np.ndarray,
    is_robot: np.ndarray,
    only: int,
) -> tuple[FloatArray, bool]:
    """The constraint forces (nefc,) of the contacts between the robot and the world outside
    it (with ``only`` ≥ 0: that body alone), zero elsewhere, and whether any is left. A contact
    within the robot is internal; one between two bodies outside it has no part on the
    robot's joints."""
    forces = np.zeros(efc_force.shape[0])
    left = False
    for row in range(efc_type.shape[0]):
        if not is_contact[efc_type[row]]:
            continue
        contact = efc_id[row]
        a, b = geom_body[geom1[contact]], geom_body[geom2[contact]]
        if is_robot[a] == is_robot[b]:  # within the robot, or both outside it
            continue
        if only >= 0 and a != only and b != only:
            continue
        forces[row] = efc_force[row]
        left = True
    return forces, left


@jit
def first_hand_contact(
    geom1: np.ndarray, geom2: np.ndarray, geom_body: np.ndarray, is_hand: np.ndarray, body: int
) -> tuple[int, int]:
    """The first contact (in MuJoCo's order) between body ``body`` and a hand body, and that
    hand body: ``(contact, hand body)``, or ``(-1, -1)`` if there is none."""
    for contact in range(geom1.shape[0]):
        a, b = geom_body[geom1[contact]], geom_body[geom2[contact]]
        other = b if a == body else a if b == body else 0  # 0, the world, is not the hand
        if is_hand[other]:
            return contact, other
    return -1, -1


@jit
def ramp_references(ctrl: FloatArray, actuators: np.ndarray, target: FloatArray, step: FloatArray) -> None:
    """One timestep of position-servo references toward ``target`` [rad]: each reference
    ``ctrl[actuators[i]]`` moves by ``target[i] - reference`` clipped to ``±step[i]``, in place."""
    for i in range(actuators.shape[0]):
        reference = ctrl[actuators[i]]
        ctrl[actuators[i]] = reference + min(max(target[i] - reference, -step[i]), step[i])


@jit
def clamp_references(
    act: FloatArray, activations: np.ndarray, qpos: FloatArray, joints: np.ndarray, lead: float
) -> None:
    """Anti-windup: each integrated-velocity servo's reference ``act[activations[i]]`` kept
    within ``lead`` [rad] of its joint ``qpos[joints[i]]``, in place."""
    for i in range(activations.shape[0]):
        q = qpos[joints[i]]
        act[activations[i]] = min(max(act[activations[i]], q - lead), q + lead)
