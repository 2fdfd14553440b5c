"""The MuJoCo plant holds, tracks and senses (issue: robot models, "the plant holds")."""

from __future__ import annotations

import numpy as np
import pytest
from fingerflow.robots.plant import Plant
from fingerflow.robots.scene import GraspObject, Scene
from fingerflow.robots.spec import RobotSpec
from fingerflow.robots.urdf import velocity_limits


@pytest.fixture(scope="module")
def plant(spec: RobotSpec) -> Plant:
    return Plant(spec)


def test_the_arm_holds_home_under_gravity(plant: Plant) -> None:
    spec = plant.robot
    plant.reset(spec.home())
    start = plant.frame_pose("hand")[:3, 3].copy()
    plant.step(
        np.zeros(len(spec.arm_active)), spec.finger_configuration("hand_cage"), steps=round(5.0 / plant.timestep)
    )
    assert np.linalg.norm(plant.frame_pose("hand")[:3, 3] - start) < 1e-3


def test_the_arm_tracks_a_velocity_reference(plant: Plant) -> None:
    spec = plant.robot
    plant.reset(spec.home())
    v = np.zeros(len(spec.arm_active))
    v[0], v[3] = 0.2, -0.3
    plant.step(v, spec.finger_configuration("hand_cage"), steps=round(0.5 / plant.timestep))
    moved = plant.q()[: len(spec.arm_active)] - spec.home()[: len(spec.arm_active)]
    assert np.allclose(moved, v * 0.5, atol=0.01)


def test_the_fingers_close_within_half_a_second(plant: Plant) -> None:
    spec = plant.robot
    plant.reset(spec.home())
    power = spec.finger_configuration("power_grasp")
    plant.step(np.zeros(len(spec.arm_active)), power, steps=round(0.5 / plant.timestep))
    assert np.max(np.abs(plant.q()[len(spec.arm_joints) :] - power)) < 0.01


@pytest.mark.parametrize("share", [0.17, 1.0])  # a 30 Hz step of the closing ratio, and the whole closing
def test_a_step_of_the_finger_targets_is_a_ramp_at_the_urdfs_velocity_limits(plant: Plant, share: float) -> None:
    spec = plant.robot
    limits = velocity_limits(str(spec.urdf))
    speed = np.array([limits[name] for name in spec.finger_joints])
    assert np.all(np.isfinite(speed)) and np.all(speed > 0)
    plant.reset(spec.home())
    cage, power = spec.finger_configuration("hand_cage"), spec.finger_configuration("power_grasp")
    target = cage + share * (power - cage)
    n_arm, dofs = len(spec.arm_joints), plant.index.dof[len(spec.arm_joints) :]
    peak, reference = 0.0, cage.copy()
    for _ in range(round(0.5 / plant.timestep)):
        plant.step(np.zeros(len(spec.arm_active)), target)
        now = plant.data.ctrl[plant.index.finger_actuators]
        assert np.all(np.abs(now - reference) <= speed * plant.timestep + 1e-12)  # the reference ramps
        reference = now.copy()
        peak = max(peak, float(np.max(np.abs(plant.data.qvel[dofs]) / speed)))
    assert np.max(np.abs(plant.q()[n_arm:] - target)) < 0.01  # and gets there
    assert 0.9 < peak < 1.6, peak  # the joints move near their limit, not at 10-30 times it (no ramp: 12-29)


def test_no_contact_no_torque_and_a_press_is_felt(neodavid: RobotSpec) -> None:
    free = Plant(neodavid)
    free.step(np.zeros(5), neodavid.finger_configuration("power_grasp"), steps=300)
    assert np.all(free.finger_torques() == 0.0)
    # a weightless bottle in the closing fingers' way: they press it while it gives way
    hand = free.frame_pose("hand")
    where = hand[:3, :3] @ np.array([0.09, 0.0, 0.045]) + hand[:3, 3]
    axis = hand[:3, :3] @ neodavid.finger_flow.desired_rotation
    pressed = Plant(neodavid, Scene(bottle=GraspObject(position=tuple(where), orientation=axis)))
    pressed.model.body_gravcomp[pressed.model.body("bottle").id] = 1.0
    felt = only_bottle = 0
    for _ in range(30):
        pressed.step(np.zeros(5), neodavid.finger_configuration("power_grasp"), steps=10)
        felt = max(felt, int(np.count_nonzero(np.abs(pressed.finger_torques()) > 1e-3)))
        only_bottle = max(only_bottle, int(np.count_nonzero(np.abs(pressed.finger_torques("bottle")) > 1e-3)))
        assert np.all(pressed.finger_torques("table") == 0.0)  # there is no table here
    assert felt >= 3 and only_bottle == felt


def _hold_in_power_grasp(spec: RobotSpec, seconds: float) -> tuple[float, float]:
    """Place the bottle at x* weightless and damped, close the hand from cage to power grasp,
    then switch gravity on: (distance to x* once placed, largest distance during hold) [m]."""
    probe = Plant(spec)
    hand = probe.frame_pose("hand")
    x_star = np.array([0.0, 0.0, spec.finger_flow.flow.attractor_height])
    bottle = GraspObject(
        position=tuple(hand[:3, :3] @ x_star + hand[:3, 3]),
        orientation=hand[:3, :3] @ spec.finger_flow.desired_rotation,
    )
    plant = Plant(spec, Scene(bottle=bottle))
    body = plant.model.body("bottle").id
    dof = plant.model.jnt_dofadr[plant.model.joint("bottle_free").id]
    plant.model.body_gravcomp[body] = 1.0
    plant.model.dof_damping[dof : dof + 6] = 2.0
    zero = np.zeros(len(spec.arm_active))
    cage, power = spec.finger_configuration("hand_cage"), spec.power_grasp_for(bottle.radius)
    for k in range(1, 11):
        plant.step(zero, cage + (power - cage) * k / 10, steps=50)
    plant.step(zero, power, steps=500)

    def offset() -> float:
        h, b = plant.frame_pose("hand"), plant.body_pose("bottle")
        return float(np.linalg.norm(h[:3, :3].T @ (b[:3, 3] - h[:3, 3]) - x_star))

    placed = offset()
    plant.model.body_gravcomp[body] = 0.0
    plant.model.dof_damping[dof : dof + 6] = 0.0
    worst = placed
    for _ in range(round(seconds / 0.1)):
        plant.step(zero, power, steps=round(0.1 / plant.timestep))
        worst = max(worst, offset())
    return placed, worst


@pytest.mark.xfail(
    reason="known miss: this hand's power grasp holds a 5 cm bottle (it no longer slides out) but 2.1-2.8 cm "
    "from x*, not within 1 cm (see robots/neodavid/README.md; `fingerflow grip roly_poly` reports the shift)",
    strict=True,
)
def test_a_bottle_in_the_power_grasp_stays_near_the_attractor(neodavid: RobotSpec) -> None:
    placed, worst = _hold_in_power_grasp(neodavid, 5.0)
    assert worst < 0.01, (placed, worst)


def test_a_task_moves_the_scene_by_name(spec: RobotSpec) -> None:
    """The holder's weld released, the holder moved, the bottle pushed: by name, whatever
    else the model holds (a floating hand adds its own weld and mocap target)."""
    bottle = GraspObject(position=(0.6, 0.0, 0.4))
    for mount in ("arm", "floating"):
        plant = Plant(spec.with_plant(mount=mount), Scene(bottle=bottle, holder=True))
        hold = plant.model.equality("hold").id
        assert plant.data.eq_active[hold] == 1
        plant.release("hold")
        assert plant.data.eq_active[hold] == 0 and plant.data.eq_active.sum() == plant.model.neq - 1
        holder = plant.model.body("holder").mocapid[0]
        start = plant.data.mocap_pos[holder].copy()
        plant.move_mocap("holder", start + np.array([1.0, -1.0, 0.0]), 0.01)
        assert np.allclose(plant.data.mocap_pos[holder] - start, [0.01, -0.01, 0.0])
        before = plant.body_velocity("bottle")
        plant.push(np.array([0.1, 0.0, 0.2]))
        assert np.allclose(plant.body_velocity("bottle") - before, [0.1, 0.0, 0.2])
    with pytest.raises(ValueError, match="table"):
        plant.push(np.zeros(3), "table")
