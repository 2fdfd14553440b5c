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

import numpy as np
from fingerflow.controllers.grasp import GraspConfirmation
from fingerflow.controllers.params import SequenceParams
from fingerflow.controllers.pouring import blended_velocity

from fingerflow._checks import FloatArray


class Phase(Enum):
    APPROACH = "approach"
    POUR = "pour"
    PLACE = "place"
    REOPEN = "reopen"


@dataclass(frozen=True)
class Command:
    """One tick of the sequence: the active arm joints' velocity [rad/s], finger targets [rad]."""

    arm_velocity: FloatArray
    finger_targets: FloatArray
    phase: Phase


@dataclass
class GraspSequence:
    """State machine over phases; feed it every tick (see :meth:`update`)."""

    params: SequenceParams
    hand_cage: FloatArray
    phase: Phase = Phase.APPROACH
    log: list[tuple[float, str]] = field(default_factory=list)

    def __post_init__(self) -> None:
        p = self.params
        self.confirmation = GraspConfirmation(p.torque_min, p.joints_min, p.hold_time)
        self._since = 0.0
        self._grip: FloatArray | None = None  # finger targets held after confirmation
        self.log.append((0.0, Phase.APPROACH.value))

    def _enter(self, phase: Phase, t: float) -> None:
        self.phase, self._since = phase, t
        self.log.append((t, phase.value))

    def update(
        self,
        t: float,
        q_arm: FloatArray,
        finger_torques: FloatArray,
        approach_velocity: FloatArray,
        approach_fingers: FloatArray,
    ) -> Command:
        """Advance to time ``t`` [s]: ``q_arm`` the measured active arm joints, ``finger_torques``
        ``τ_ext``, and the approach controller's outputs (its ``q̇_{a,r}`` and ``q_{f,r}``)."""
        p = self.params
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
            velocity, fingers = np.asarray(approach_velocity, dtype=np.float64), approach_fingers
        elif self.phase is Phase.POUR:
            velocity = blended_velocity(
                t, self._since, p.blend_time, q_arm, p.pour_posture, p.posture_gain, approach_velocity
            )
            fingers = self._grip if self._grip is not None else approach_fingers
        elif self.phase is Phase.PLACE:
            pour = -p.posture_gain * (q_arm - p.pour_posture)
            velocity = blended_velocity(t, self._since, p.blend_time, q_arm, p.place_posture, p.posture_gain, pour)
            fingers = self._grip if self._grip is not None else approach_fingers
        else:
            velocity = -p.posture_gain * (q_arm - p.place_posture)
            fingers = self.hand_cage
        return Command(velocity, np.asarray(fingers, dtype=np.float64), self.phase)
