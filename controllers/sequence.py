"""The grasp sequence (Fig. 15): approach with a reference generator (Finger Flow) until the
grasp is confirmed, then pour, then place and reopen the hand.

    APPROACH --confirmed--> POUR --pour_time--> PLACE --place_time--> REOPEN

During APPROACH the confirmation timer restarts whenever the torque condition breaks, so an
object that slips before confirmation simply keeps the sequence approaching: Finger Flow's
state-dependent reference re-opens the fingers and follows the object (the recovery of
Fig. 21). After confirmation the motion is open loop, as in the paper. Every phase change
is logged with its time, and so are the starts (``contact``) and breaks (``lost``) of the
torque condition during the approach.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum
from typing import Protocol

import numpy as np
from fingerflow.controllers.grasp import GraspConfirmation
from fingerflow.controllers.params import SequenceParams
from fingerflow.controllers.pouring import PostureMotion

from fingerflow._checks import FloatArray
from fingerflow.fingers import closing_direction


class Phase(Enum):
    APPROACH = "approach"
    POUR = "pour"
    PLACE = "place"
    REOPEN = "reopen"


class Motion(Protocol):
    """What carries the hand after a confirmed grasp, from its state (the arm's joints, or a
    floating hand's pose) to its command (their velocity, or the hand's twist):
    :class:`~fingerflow.controllers.pouring.PostureMotion`, :class:`~.pouring.LiftMotion`."""

    def pour(self, t: float, since: float, state: FloatArray, before: FloatArray) -> FloatArray: ...

    def place(self, t: float, since: float, state: FloatArray) -> FloatArray: ...

    def rest(self, state: FloatArray) -> FloatArray: ...


@dataclass(frozen=True)
class Command:
    """One tick of the sequence: the carrier's motion (the active arm joints' velocity
    [rad/s], or a floating hand's body twist [m/s, rad/s]) and the finger targets [rad]."""

    motion: FloatArray
    finger_targets: FloatArray
    phase: Phase


@dataclass
class GraspSequence:
    """State machine over phases; feed it every tick (see :meth:`update`)."""

    params: SequenceParams
    hand_cage: FloatArray
    power_grasp: FloatArray  # q_{f,d}: with the cage, the way each finger joint closes
    motion: Motion | None = None  # after the grasp; default: the arm's Eq. (D.1) with the params
    phase: Phase = Phase.APPROACH
    log: list[tuple[float, str]] = field(default_factory=list)

    def __post_init__(self) -> None:
        p = self.params
        if self.motion is None:
            self.motion = PostureMotion(p.pour_posture, p.place_posture, p.posture_gain, p.blend_time)
        # the closing direction a joint's τ_ext must resist to count (None: its magnitude)
        direction = closing_direction(self.hand_cage, self.power_grasp) if p.torque_direction == "closing" else None
        self.confirmation = GraspConfirmation(p.torque_min, p.joints_min, p.hold_time, p.break_time, direction)
        self._since = 0.0
        self._grip: FloatArray | None = None  # finger targets held after confirmation
        self.log.append((0.0, Phase.APPROACH.value))

    def _enter(self, phase: Phase, t: float) -> None:
        self.phase, self._since = phase, t
        self.log.append((t, phase.value))

    def update(
        self,
        t: float,
        state: FloatArray,
        finger_torques: FloatArray,
        approach_motion: FloatArray,
        approach_fingers: FloatArray,
    ) -> Command:
        """Advance to time ``t`` [s]: ``state`` the carrier's measured state (the active arm
        joints), ``finger_torques`` ``τ_ext``, and the approach controller's outputs (its
        ``q̇_{a,r}``, or a floating hand's twist, and ``q_{f,r}``)."""
        p = self.params
        motion = self.motion
        assert motion is not None
        if self.phase is Phase.APPROACH:
            held = self.confirmation.since is not None
            confirmed = self.confirmation.update(t, finger_torques)
            if self.confirmation.since is not None and not held:
                self.log.append((t, "contact"))
            elif held and self.confirmation.since is None:
                self.log.append((t, "lost"))
            if confirmed:
                self._grip = np.asarray(approach_fingers, dtype=np.float64).copy()
                self._enter(Phase.POUR, t)
        if self.phase is Phase.POUR and t - self._since >= p.pour_time:
            self._enter(Phase.PLACE, t)
        if self.phase is Phase.PLACE and t - self._since >= p.place_time:
            self._enter(Phase.REOPEN, t)
        if self.phase is Phase.APPROACH:
            velocity, fingers = np.asarray(approach_motion, dtype=np.float64), approach_fingers
        elif self.phase is Phase.POUR:
            velocity = motion.pour(t, self._since, state, approach_motion)
            fingers = self._grip if self._grip is not None else approach_fingers
        elif self.phase is Phase.PLACE:
            velocity = motion.place(t, self._since, state)
            fingers = self._grip if self._grip is not None else approach_fingers
        else:
            velocity = motion.rest(state)
            fingers = self.hand_cage
        return Command(velocity, np.asarray(fingers, dtype=np.float64), self.phase)
