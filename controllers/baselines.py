"""The two baselines of the simulation study (Sec. 6.4.1, Table 2).

* **PBVS**: position-based visual servoing, the linear law ``ẋ = -A (x - x*)`` everywhere
  (the same gain ``A`` as Finger Flow, no hull, so the object moves to ``x*`` in a straight
  line in ``{H}``), with Finger Flow's orientation regulator and finger closing law.
* **Open-loop FF**: at ``t = 0`` Finger Flow is integrated from the initial object pose, as
  if the object stood still in the world, on a free-flying hand: a predetermined hand
  trajectory (Sec. 6.4.1). The hand then follows it with no object feedback: the plan's
  twist and finger targets, plus a servo on the hand's own pose toward the planned one
  (ours: replayed twists alone drift wherever the arm saturates or stops).

Both return :class:`fingerflow.controller.StepResult`, like :meth:`FingerFlow.step`.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from fingerflow._checks import FloatArray, as_array
from fingerflow.controller import FingerFlow, StepResult
from fingerflow.flow import Region
from fingerflow.kinematic import exp_so3
from fingerflow.orientation import nearest_rotation


class PBVS:
    """The linear law with Finger Flow's gain, orientation regulator and finger closing."""

    def __init__(self, ff: FingerFlow) -> None:
        self.ff = ff
        p = ff.params.flow
        self._gain = p.gain
        self._target = np.array([0.0, 0.0, p.attractor_height])

    def step(
        self,
        object_position: FloatArray,
        object_rotation: FloatArray,
        q_fingers: FloatArray,
        object_twist: FloatArray | None = None,
    ) -> StepResult:
        """As :meth:`FingerFlow.step`, with ``f = -A (x - x*)`` for the flow."""
        x = as_array("object_position", object_position, (3,))
        rotation = nearest_rotation(as_array("object_rotation", object_rotation, (3, 3)))
        as_array("q_fingers", q_fingers, (self.ff.params.hull.n_finger_joints,))
        flow = -self._gain * (x - self._target)
        twist, saturated, epsilon, targets = self.ff.references(x, rotation, flow, object_twist)
        twist.flags.writeable = False
        targets.flags.writeable = False
        flow.flags.writeable = False
        return StepResult(twist, targets, flow, Region.CONE, float("nan"), 0.0, 0.0, epsilon, saturated)


class OpenLoopFF:
    """Finger Flow planned once from the initial object pose, then followed blind.

    Args:
        ff: the controller.
        object_position, object_rotation: the object's pose in ``{H}`` at ``t = 0``.
        duration, dt: length and step [s] of the plan; after it the hand holds the plan's
            last pose.
        finger_time_constant: lag [s] of the planned fingers toward their targets.
        tracking_gain: ``k`` [1/s] of the servo on the hand pose (ours): with the hand at
            ``(R, p)`` relative to its start and the plan at ``(R_p, p_p)``, the twist is the
            plan's plus ``k [Rᵀ (p_p - p); log(Rᵀ R_p)]``; 0 replays the twists alone.
    """

    def __init__(
        self,
        ff: FingerFlow,
        object_position: FloatArray,
        object_rotation: FloatArray,
        duration: float = 6.0,
        dt: float = 1e-3,
        finger_time_constant: float = 0.05,
        tracking_gain: float = 5.0,
    ) -> None:
        if not (np.isfinite(tracking_gain) and tracking_gain >= 0.0):
            raise ValueError(f"tracking_gain must be finite and >= 0, got {tracking_gain!r}")
        self.ff, self.dt, self.tracking_gain = ff, dt, tracking_gain
        p = ff.params
        hand_r, hand_p = np.eye(3), np.zeros(3)
        obj_p = as_array("object_position", object_position, (3,)).copy()
        obj_r = nearest_rotation(as_array("object_rotation", object_rotation, (3, 3)))
        q = p.hand_cage.copy()
        steps = round(duration / dt)
        self._plan: list[StepResult] = []
        self._poses: list[tuple[FloatArray, FloatArray]] = []  # the planned hand pose at each step
        for _ in range(steps):
            out = ff.step(hand_r.T @ (obj_p - hand_p), hand_r.T @ obj_r, q)
            self._plan.append(out)
            self._poses.append((hand_r, hand_p))
            v, w = out.hand_twist[:3], out.hand_twist[3:]
            hand_p = hand_p + hand_r @ v * dt
            hand_r = hand_r @ exp_so3(w * dt)
            q = q + (out.finger_targets - q) * min(1.0, dt / finger_time_constant)
        self.final_hand_position, self.final_hand_rotation = hand_p, hand_r

    @property
    def duration(self) -> float:
        return len(self._plan) * self.dt

    def step(self, t: float, hand: FloatArray | None = None) -> StepResult:
        """The references at time ``t`` [s] (zero-order hold); no object input. ``hand`` is
        the measured hand pose (4, 4) relative to the hand's pose at ``t = 0``; without it
        the plan's twist is replayed as it is."""
        k = int(t / self.dt) if t >= 0 else 0
        if k < len(self._plan):
            planned = self._plan[k]
            goal_r, goal_p = self._poses[k]
            twist = np.array(planned.hand_twist)
        else:
            planned = self._plan[-1]
            goal_r, goal_p = self.final_hand_rotation, self.final_hand_position
            twist = np.zeros(6)
        if hand is not None and self.tracking_gain > 0.0:
            pose = as_array("hand", hand, (4, 4))
            r, p = pose[:3, :3], pose[:3, 3]
            twist[:3] += self.tracking_gain * (r.T @ (goal_p - p))
            twist[3:] += self.tracking_gain * pin.log3(r.T @ goal_r)
        twist.flags.writeable = False
        return StepResult(
            twist,
            planned.finger_targets,
            planned.object_velocity,
            planned.region,
            planned.gamma,
            planned.eta,
            planned.angle,
            planned.closing,
            planned.saturated,
        )
