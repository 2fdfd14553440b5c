"""Pouring and placing after a confirmed grasp (App. D.2, Eq. (D.1), Table D.10).

    q̇_{a,c} = k(τ) q̇_{a,n} + (1 - k(τ)) q̇_{a,r},   q̇_{a,n} = -A_c (q - q_{a,p}),
    k(τ) = ½ [1 + tanh(5 (τ - 1))]                      τ = 2 (t - t_0) / T_blend

so ``k`` rises from ~0 to ~1 within ``T_blend`` = 2 s while the FF reference ``q̇_{a,r}`` fades
out. Placing is the same law toward ``q_{a,e}`` (blended from the pouring command), with the
fingers reopening to the hand cage ``q_{f,o}``.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from fingerflow._checks import FloatArray


def blend(t: float, start: float, duration: float = 2.0) -> float:
    """``k(τ)`` of App. D.2 at time ``t`` [s] of a blend that starts at ``start`` and lasts
    ``duration`` [s] (``τ`` runs over [0, 2])."""
    tau = 2.0 * (t - start) / duration
    return 0.5 * (1.0 + math.tanh(5.0 * (tau - 1.0)))


def blend_rate(t: float, start: float, duration: float = 2.0) -> float:
    """``dk/dt`` [1/s] of :func:`blend`: ``5 (1 - tanh²(5 (τ - 1))) / duration``."""
    tau = 2.0 * (t - start) / duration
    return 5.0 * (1.0 - math.tanh(5.0 * (tau - 1.0)) ** 2) / duration


def posture_velocity(q: FloatArray, target: FloatArray, gain: FloatArray) -> FloatArray:
    """``q̇_{a,n} = -A_c (q - q_target)`` [rad/s]."""
    out: FloatArray = -np.asarray(gain) * (np.asarray(q) - np.asarray(target))
    return out


def blended_velocity(
    t: float, start: float, duration: float, q: FloatArray, target: FloatArray, gain: FloatArray, before: FloatArray
) -> FloatArray:
    """Eq. (D.1): ``k q̇_{a,n} + (1 - k) q̇_before``."""
    k = blend(t, start, duration)
    out: FloatArray = k * posture_velocity(q, target, gain) + (1.0 - k) * np.asarray(before)
    return out


class PostureMotion:
    """What the arm does after a confirmed grasp: Eq. (D.1) toward ``q_{a,p}`` (pour), then the
    same law toward ``q_{a,e}`` blended from the pour (place), then ``q_{a,e}`` held (reopen).
    The state is the active arm joints [rad]; the motion their velocity [rad/s]."""

    def __init__(self, pour_posture: FloatArray, place_posture: FloatArray, gain: FloatArray, blend_time: float):
        self.pour_posture, self.place_posture = pour_posture, place_posture
        self.gain, self.blend_time = gain, blend_time

    def pour(self, t: float, since: float, q: FloatArray, before: FloatArray) -> FloatArray:
        return blended_velocity(t, since, self.blend_time, q, self.pour_posture, self.gain, before)

    def place(self, t: float, since: float, q: FloatArray) -> FloatArray:
        pour = posture_velocity(q, self.pour_posture, self.gain)
        return blended_velocity(t, since, self.blend_time, q, self.place_posture, self.gain, pour)

    def rest(self, q: FloatArray) -> FloatArray:
        return posture_velocity(q, self.place_posture, self.gain)


class LiftMotion:
    """What a floating hand does after a confirmed grasp (the arm's pour has no joints to move):
    lift by ``lift`` [m] along the world's z, then carry by ``carry`` [m] horizontally away
    from the robot (along the hand's horizontal position from the world origin, where the
    robot stands; carried toward the robot, the hand ran into its torso), each over
    ``blend_time`` with ``k(τ)``, holding the orientation it had at the confirmation. The
    state is the world pose (4×4) of ``{H}``; the motion its body twist ``[v; ω]``
    [m/s, rad/s], a pose servo of gain ``gain`` [1/s] on the path plus the path's
    own velocity. Unlike Eq. (D.1) the approach twist is not blended out: the path starts at
    rest, and a floating hand has no joints to keep smooth; blended in, the orientation
    regulator of Eq. (20) would keep turning the hand after an object that turns with it."""

    def __init__(self, blend_time: float, lift: float = 0.10, carry: float = 0.30, gain: float = 10.0) -> None:
        self.blend_time, self.lift, self.carry, self.gain = blend_time, lift, carry, gain
        self._start: FloatArray | None = None
        self._away = np.array([1.0, 0.0, 0.0])  # the carry's direction, set at the start

    def _path(self, t: float, since: float) -> tuple[FloatArray, FloatArray]:
        """Position [m] and velocity [m/s] of the path in the world at ``t``."""
        assert self._start is not None
        T = self.blend_time
        up, along = blend(t, since, T), blend(t, since + T, T)
        away = self._away
        position = self._start[:3, 3] + self.carry * along * away + np.array([0.0, 0.0, self.lift * up])
        velocity = self.carry * blend_rate(t, since + T, T) * away + np.array(
            [0.0, 0.0, self.lift * blend_rate(t, since, T)]
        )
        return position, velocity

    def _servo(self, t: float, since: float, pose: FloatArray) -> FloatArray:
        assert self._start is not None
        target, velocity = self._path(t, since)
        rotation = pose[:3, :3]
        omega = -self.gain * pin.log3(rotation @ self._start[:3, :3].T)  # the world rotation still to undo
        linear = velocity + self.gain * (target - pose[:3, 3])
        return np.concatenate([rotation.T @ linear, rotation.T @ omega])

    def pour(self, t: float, since: float, pose: FloatArray, before: FloatArray) -> FloatArray:
        if self._start is None:
            self._start = np.array(pose, dtype=np.float64)
            horizontal = np.array([pose[0, 3], pose[1, 3], 0.0])
            norm = float(np.linalg.norm(horizontal))
            self._away = horizontal / norm if norm > 1e-9 else np.array([1.0, 0.0, 0.0])
        return self._servo(t, since, pose)

    def place(self, t: float, since: float, pose: FloatArray) -> FloatArray:
        return self._servo(math.inf, 0.0, pose)

    def rest(self, pose: FloatArray) -> FloatArray:
        return self._servo(math.inf, 0.0, pose)
