"""What carries the hand in a trial: the robot's arm, or the hand alone, floating.

Both take the controller's hand twist for the object point and the grasp sequence's phases
the same way, so the trial loop is one loop for every rung of the ladder study
(``robot.mount``, ``robot.arm_tracking``; see :class:`fingerflow.robots.spec.PlantSettings`):

* :class:`ArmCarrier`: ``{H}`` from the encoders through Pinocchio, the QP IK
  (:class:`~fingerflow.controllers.ik.DifferentialIK`) turns the twist into the active arm
  joints' velocity, and after the grasp the arm pours by Eq. (D.1);
* :class:`FloatingCarrier`: ``{H}`` is the floating hand's pose, the twist moves it exactly,
  and after the grasp it lifts and carries (:class:`~fingerflow.controllers.pouring.LiftMotion`).
"""

from __future__ import annotations

from typing import Protocol

import numpy as np
from fingerflow.controllers.ik import DifferentialIK
from fingerflow.controllers.params import SequenceParams
from fingerflow.controllers.pouring import LiftMotion
from fingerflow.controllers.sequence import GraspSequence, Phase
from fingerflow.robots.pinocchio_model import PinocchioRobot
from fingerflow.robots.plant import Plant

from fingerflow._checks import FloatArray


class Carrier(Protocol):
    """The hand's carrier in a trial's loop."""

    sequence: GraspSequence

    def reset(self, q_arm: FloatArray, fingers: FloatArray) -> None:
        """Start with the arm at ``q_arm`` (active joints) [rad], or the floating hand where the
        arm would put it, and the fingers at ``fingers`` [rad]."""

    def hand_pose(self) -> FloatArray:
        """World pose (4×4) of ``{H}`` as the controller knows it."""

    def q_fingers(self) -> FloatArray:
        """Finger joint encoders [rad]."""

    def command(
        self,
        t: float,
        twist: FloatArray | None,
        point: FloatArray,
        fingers: FloatArray,
        torques: FloatArray,
        free_axis: FloatArray | None = None,
    ) -> Phase:
        """Run the grasp sequence at ``t`` [s] on the controller's hand ``twist`` (``None``: hold
        still) for the object point ``point`` [m] in ``{H}``, finger targets [rad] and the
        finger torques ``τ_ext`` [N m], and set the plant's references; returns the phase.
        ``free_axis``: the direction in ``{H}`` about which the twist's rotation is free
        (``StepResult.free_axis``), for a carrier that cannot give every twist."""

    def step(self, steps: int) -> None:
        """Advance the plant by ``steps`` timesteps under the last command."""

    def ik_counts(self) -> dict[str, int]:
        """How often each IK mode happened (none for a floating hand)."""


class ArmCarrier:
    """The robot's arm: Pinocchio's ``{H}`` of the measured joints, the QP IK, Eq. (D.1)."""

    def __init__(self, plant: Plant, robot: PinocchioRobot, ik: DifferentialIK, sequence: GraspSequence) -> None:
        self.plant, self.robot, self.ik, self.sequence = plant, robot, ik, sequence
        self._n_active = len(robot.spec.arm_active)
        self._q = plant.q()
        self._hand = robot.arm_frame_pose(self._q, "hand")  # {H} of the joints last read
        self._motion, self._fingers = np.zeros(self._n_active), plant.q_fingers()

    def reset(self, q_arm: FloatArray, fingers: FloatArray) -> None:
        q = self.robot.spec.home()
        q[: len(q_arm)] = q_arm
        q[len(self.robot.spec.arm_joints) :] = fingers
        self.plant.reset(q)
        self.hand_pose()

    def hand_pose(self) -> FloatArray:
        self._q = self.plant.q()
        self._hand = self.robot.arm_frame_pose(self._q, "hand")
        return self._hand

    def q_fingers(self) -> FloatArray:
        return self.plant.q_fingers()

    def command(
        self,
        t: float,
        twist: FloatArray | None,
        point: FloatArray,
        fingers: FloatArray,
        torques: FloatArray,
        free_axis: FloatArray | None = None,
    ) -> Phase:
        q_active = self._q[: self._n_active]
        lift = self.sequence.params.lift_speed
        if lift > 0.0 and self.sequence.phase is Phase.POUR:  # q̇_{a,r} of Eq. (D.1) lifts (lift_speed)
            up = self._hand[2, :3] * lift  # Rᵀ (0, 0, lift): the world's up in {H}
            twist, free_axis = np.concatenate((up, np.zeros(3))), None
        velocity = (
            np.zeros(self._n_active) if twist is None else self.ik.solve(q_active, twist, point, free_axis).velocity
        )
        out = self.sequence.update(t, q_active, torques, velocity, fingers)
        self._motion, self._fingers = out.motion, out.finger_targets
        return out.phase

    def step(self, steps: int) -> None:
        self.plant.step(self._motion, self._fingers, steps=steps)

    def ik_counts(self) -> dict[str, int]:
        return dict(self.ik.counts)


class FloatingCarrier:
    """The hand alone on a free joint, moved exactly along the commanded twist; it starts
    where the arm's start puts ``{H}``, so both carriers start from the same hand poses."""

    def __init__(
        self,
        plant: Plant,
        robot: PinocchioRobot,
        params: SequenceParams,
        hand_cage: FloatArray,
        power_grasp: FloatArray,
    ) -> None:
        self.plant, self.robot = plant, robot
        self.sequence = GraspSequence(params, hand_cage, power_grasp, motion=LiftMotion(params.blend_time))
        self._motion, self._fingers = np.zeros(6), plant.q_fingers()

    def reset(self, q_arm: FloatArray, fingers: FloatArray) -> None:
        q = self.robot.spec.home()
        q[: len(q_arm)] = q_arm
        hand = self.robot.frame_pose(q, "hand")
        q[len(self.robot.spec.arm_joints) :] = fingers
        self.plant.reset(q, hand_pose=hand)

    def hand_pose(self) -> FloatArray:
        return self.plant.frame_pose("hand")

    def q_fingers(self) -> FloatArray:
        return self.plant.q_fingers()

    def command(
        self,
        t: float,
        twist: FloatArray | None,
        point: FloatArray,
        fingers: FloatArray,
        torques: FloatArray,
        free_axis: FloatArray | None = None,
    ) -> Phase:
        motion = np.zeros(6) if twist is None else np.asarray(twist, dtype=np.float64)
        out = self.sequence.update(t, self.plant.frame_pose("hand"), torques, motion, fingers)
        self._motion, self._fingers = out.motion, out.finger_targets
        return out.phase

    def step(self, steps: int) -> None:
        self.plant.step_hand(self._motion, self._fingers, steps=steps)

    def ik_counts(self) -> dict[str, int]:
        return {}


def make_carrier(
    plant: Plant,
    robot: PinocchioRobot,
    ik: DifferentialIK,
    params: SequenceParams,
    hand_cage: FloatArray,
    power_grasp: FloatArray,
) -> Carrier:
    """The carrier of the plant's mount (``robot.mount``), its fingers closing from
    ``hand_cage`` to ``power_grasp`` [rad]."""
    if plant.floating:
        return FloatingCarrier(plant, robot, params, hand_cage, power_grasp)
    return ArmCarrier(plant, robot, ik, GraspSequence(params, hand_cage, power_grasp))
