"""What carries the hand (the ladder's rungs): a floating hand follows its twist exactly and
drags what it touches; an exactly tracking arm follows its velocity reference within limits."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from fingerflow.robots.pinocchio_model import PinocchioRobot
from fingerflow.robots.plant import Plant
from fingerflow.robots.scene import GraspObject, Scene, Table
from fingerflow.robots.spec import RobotSpec

from fingerflow._yaml import ConfigError


def test_a_floating_hand_follows_its_body_twist_closely(spec: RobotSpec) -> None:
    """The palm follows the commanded twist through its stiff weld: after 1 s of a twist
    with every component non-zero, within 1 mm and 0.25 deg of the exact pose."""
    floating = spec.with_plant(mount="floating")
    plant = Plant(floating)
    start = PinocchioRobot(spec).frame_pose(spec.home(), "hand")
    plant.reset(spec.home(), hand_pose=start)
    assert np.abs(plant.frame_pose("hand") - start).max() < 1e-12
    assert plant.q().shape == (len(spec.finger_joints),)
    twist = np.array([0.1, -0.05, 0.02, 0.3, -0.2, 0.4])
    plant.step_hand(twist, spec.finger_configuration("hand_cage"), steps=round(1.0 / plant.timestep))
    expected = start @ pin.exp6(pin.Motion(twist * 1.0)).homogeneous
    error = pin.log6(np.linalg.solve(expected, plant.frame_pose("hand"))).vector
    assert np.linalg.norm(error[:3]) < 1e-3 and np.degrees(np.linalg.norm(error[3:])) < 0.25, error
    with pytest.raises(ValueError, match="step_hand"):
        plant.step(np.zeros(len(spec.arm_active)), spec.finger_configuration("hand_cage"))


def test_a_floating_hand_stops_at_what_holds_it_up(neodavid: RobotSpec) -> None:
    """Driven down onto a table for 1 s, the palm stops on it: its target leads it by at most
    MAX_HAND_LEAD, so the contact force stays bounded and the fingers stay within their limits."""
    spec = neodavid.with_plant(mount="floating")
    plant = Plant(spec, Scene(table=Table(position=(0.55, -0.2), height=1.0, radius=0.4)))
    hand = np.eye(4)
    hand[:3, :3] = np.diag([1.0, -1.0, -1.0])  # x3, out of the palm, points down
    hand[:3, 3] = [0.55, -0.2, 1.1]
    plant.reset(spec.home(), hand_pose=hand)
    down, cage = np.array([0.0, 0.0, 0.3, 0.0, 0.0, 0.0]), spec.finger_configuration("hand_cage")
    plant.step_hand(down, cage, steps=500)  # 15 cm of command: the table is 10 cm down
    held = plant.frame_pose("hand")[2, 3]
    plant.step_hand(down, cage, steps=500)
    assert abs(plant.frame_pose("hand")[2, 3] - held) < 1e-3 and held > 0.95  # stopped on the table
    lower, upper = plant.model.jnt_range[plant.model.jnt_limited.astype(bool)].T
    q = plant.data.qpos[plant.model.jnt_qposadr[plant.model.jnt_limited.astype(bool)]]
    assert np.all(q > lower - 0.05) and np.all(q < upper + 0.05)


def test_a_floating_hand_drags_an_object_by_friction(neodavid: RobotSpec) -> None:
    """Contacts see the floating hand's velocity (unlike a mocap body's, which drags nothing):
    a palm lowered onto a squat box-like bottle and moved sideways carries it along."""
    puck = GraspObject(position=(0.55, -0.2, 1.03), radius=0.04, height=0.06, mass=0.1, friction=0.3)
    spec = neodavid
    plant = Plant(spec.with_plant(mount="floating"), Scene(table=Table(), bottle=puck))
    hand = np.eye(4)
    hand[:3, :3] = np.diag([1.0, -1.0, -1.0])  # x3, out of the palm, points down
    hand[:3, 3] = [0.55, -0.2, 1.25]
    plant.reset(spec.home(), hand_pose=hand)
    cage = spec.finger_configuration("hand_cage")
    bottle_id = plant.model.body("bottle").id
    for _ in range(4000):  # down along x3 until the hand touches, then press for 0.3 s
        plant.step_hand(np.array([0.0, 0.0, 0.05, 0.0, 0.0, 0.0]), cage, steps=1)
        if plant.hand_touch(bottle_id) is not None:
            break
    assert plant.hand_touch(bottle_id) is not None
    plant.step_hand(np.array([0.0, 0.0, 0.05, 0.0, 0.0, 0.0]), cage, steps=300)
    start = plant.body_pose("bottle")[:3, 3].copy()
    # along the world's +y: {H}'s y is the world's -y
    plant.step_hand(np.array([0.0, -0.1, 0.0, 0.0, 0.0, 0.0]), cage, steps=500)
    moved = plant.body_pose("bottle")[:3, 3] - start
    assert moved[1] > 0.03, moved


def test_a_floating_hand_lifts_a_bottle_in_a_side_grasp_without_slip(neodavid: RobotSpec) -> None:
    """Regression: within a timestep the solver moved the light palm like any free body, so a
    bottle held by friction pulled it down and slid out (4 cm in a 10 cm lift). An upright
    roly-poly at x* with the paper's R_d (the palm vertical), the fingers closed to the power
    grasp for its radius, lifted 10 cm and carried 30 cm, stays within 1 cm of where it was
    closed (the bug slid it 4 cm in the lift alone). Measured: 0.6 cm with the fitted grasp, the
    grasp for 6 cm since 0.14.0; 0.7 cm with 0.13.0's (0.1 rad deeper); 1.7 cm with 0.12.0's
    one grasp for every object (0.2 rad deeper, bound 2 cm then), which squeezed the bottle 8 mm
    out of the palm as it settled."""
    spec = neodavid.with_plant(mount="floating")
    bottle = GraspObject(
        position=(0.4, -0.2, 1.0001), radius=0.03, height=0.2, mass=0.4, com_offset=-0.085, round_base=True
    )
    ff = spec.finger_flow.with_changes(power_grasp=spec.power_grasp_for(bottle.radius))
    plant = Plant(spec, Scene(table=Table(position=(0.4, -0.2), height=0.9, radius=0.4), bottle=bottle))
    rotation = ff.desired_rotation.T  # the upright bottle at ᴴR_d in {H}
    hand = np.eye(4)
    hand[:3, :3] = rotation
    # the roly-poly scenario's x* (0, 0, 3 cm): the 6 cm bottle rests on the palm
    hand[:3, 3] = np.array(bottle.position) - rotation @ np.array([0.0, 0.0, 0.03])
    q = spec.home()
    q[len(spec.arm_joints) :] = ff.hand_cage
    plant.reset(q, hand_pose=hand)

    def in_hand() -> np.ndarray:
        h = plant.frame_pose("hand")
        return h[:3, :3].T @ (plant.body_pose("bottle")[:3, 3] - h[:3, 3])

    for k in range(150):  # close over 0.5 s, hold 1 s
        fingers = ff.hand_cage + min(1.0, k / 50) * (ff.power_grasp - ff.hand_cage)
        plant.step_hand(np.zeros(6), fingers, steps=10)
    closed = in_hand()
    for world in ([0.0, 0.0, 0.1], [-0.3, 0.0, 0.0]):  # up 10 cm, then 30 cm sideways
        v = rotation.T @ np.array(world)
        plant.step_hand(np.r_[v, 0.0, 0.0, 0.0], ff.power_grasp, steps=1000)
    assert np.linalg.norm(in_hand() - closed) < 0.01, (closed, in_hand())


def test_an_exact_arm_follows_its_velocity_within_the_limits(spec: RobotSpec) -> None:
    """In 0.5 s the joints move by the velocity, clipped at the limits, to 1e-6 rad (the
    armature lets the servos and dampers change a step's velocity by ~1e-7 rad/s)."""
    plant = Plant(spec.with_plant(arm_tracking="exact"))
    plant.reset(spec.home())
    n = len(spec.arm_active)
    velocity = np.zeros(n)
    velocity[0], velocity[1], velocity[3] = 0.2, -1.0, -0.3  # neoDavid's shoulder_2 runs into its limit
    plant.step(velocity, spec.finger_configuration("hand_cage"), steps=500)
    limits = PinocchioRobot(spec).limits()
    expected = np.clip(spec.home()[:n] + velocity * 0.5, limits.lower[:n], limits.upper[:n])
    assert np.abs(plant.q()[:n] - expected).max() < 1e-6


def test_mount_and_tracking_are_validated(spec: RobotSpec) -> None:
    with pytest.raises(ConfigError, match=r"robot.mount: .*'wheels'"):
        spec.with_plant(mount="wheels")
    with pytest.raises(ConfigError, match=r"robot.arm_tracking: .*'perfect'"):
        spec.with_plant(arm_tracking="perfect")


def test_an_exact_arm_moves_by_the_velocity_its_contacts_see(neodavid: RobotSpec) -> None:
    """Regression: the exact arm's positions were reset after each timestep, jumps that the
    contacts do not see, so a held object stayed behind (77 of 79 confirmed grasps lost in
    the pour on the ladder's exact rung). With the roly-poly closed in the power grasp at the
    grasp posture (contact forces on the hand) and the shoulder turning, every timestep moves
    the active joints by exactly the velocity the physics used, the commanded one."""
    from fingerflow.robots.grasp_reach import grasp_posture, solver_starts

    spec = neodavid.with_plant(arm_tracking="exact")
    robot = PinocchioRobot(spec)
    ff = spec.finger_flow
    centre = np.array([0.35, -0.45, 1.34])  # the roly-poly scenario's setup.object_centre
    attractor = np.array([0.0, 0.0, 0.03])
    up = np.array([0.0, 0.0, 1.0])
    found = grasp_posture(robot, centre, up, attractor, ff.desired_rotation, solver_starts(robot, 6))
    assert found is not None
    q = spec.home()
    n = len(spec.arm_active)
    q[:n] = found.q
    q[len(spec.arm_joints) :] = ff.hand_cage
    hand = robot.frame_pose(q, "hand")
    bottle = GraspObject(
        position=tuple(hand[:3, 3] + hand[:3, :3] @ attractor), orientation=hand[:3, :3] @ ff.desired_rotation,
        radius=0.03, height=0.2, mass=0.4, com_offset=-0.085, round_base=True,
    )  # fmt: skip
    pedestal = Table(position=(float(centre[0]), float(centre[1])), height=float(centre[2]) - 0.1, radius=0.06)
    plant = Plant(spec, Scene(table=pedestal, bottle=bottle))
    plant.reset(q)
    for k in range(150):  # close over 0.5 s, hold 1 s
        fingers = ff.hand_cage + min(1.0, k / 50) * (ff.power_grasp - ff.hand_cage)
        plant.step(np.zeros(n), fingers, steps=10)
    assert np.abs(plant.finger_torques("bottle")).max() > 0.1  # the object pushes on the hand
    velocity = np.zeros(n)
    velocity[:3] = [0.15, 0.15, -0.2]  # the shoulder's joints [rad/s]: the hand goes up and out
    dofs = plant.index.dof[:n]
    for _ in range(300):
        before = plant.q()[:n]
        plant.step(velocity, ff.power_grasp)
        moved = (plant.q()[:n] - before) / plant.timestep
        assert np.abs(moved - velocity).max() < 1e-6, moved - velocity
        assert np.abs(plant.data.qvel[dofs] - velocity).max() < 1e-6, plant.data.qvel[dofs] - velocity
