"""Grasp confirmation (Sec. 6, Table D.10): a power grasp counts as established when at least
``n_c`` finger joints feel an external torque ``τ_ext ≥ τ_min`` for more than ``hold_time``
without a break. A joint feels the object when its external torque resists its closing
(:func:`fingerflow.fingers.engaged` with the closing direction, ``torque_direction: closing``),
or by the torque's magnitude alone (``any``, 0.22.0's reading, which counts the back of a
finger pressed on an object held in front of it). The paper confirms from estimated tendon
torques; the plant gives ``Jᵀ f`` of the contacts
(:meth:`fingerflow.robots.plant.Plant.finger_torques`). A break no longer than ``break_time``
does not restart the timer (ours; the paper's ``0``: any break does): contact torques sampled
every millisecond flicker below ``τ_min`` for a tick or a few while the fingers settle on the
object, which a torque estimate filtered like a real robot's would not."""

from __future__ import annotations

import numpy as np

from fingerflow._checks import FloatArray
from fingerflow.fingers import engaged


def opposed(torques: FloatArray, thumb: np.ndarray, torque_min: float) -> bool:
    """``o``: the object is felt between the thumb and a finger, a joint of the thumb
    (``thumb``, a mask of the finger-joint vector) and a joint of another finger both with
    ``|τ_ext| ≥ τ_min`` [N m] (the confirmation's threshold; the closing hold is measured with
    the magnitude, :func:`fingerflow.fingers.engaged` without a direction). What
    :class:`fingerflow.fingers.ClosingFilter` holds ``ε`` on; NaN never counts."""
    felt = engaged(torques, torque_min)
    if not felt.any():  # most ticks: nothing felt
        return False
    return bool(felt[thumb].any() and felt[~thumb].any())


def touched(torques: FloatArray, torque_min: float) -> bool:
    """A joint of any finger with ``|τ_ext| ≥ τ_min`` [N m]: the object is felt at all (the
    hold's ``closing_hold_touch: any``); NaN never counts."""
    return bool(engaged(torques, torque_min).any())


def felt(torques: FloatArray, thumb: np.ndarray, torque_min: float, touch: str) -> bool:
    """What the closing hold holds ``ε`` on (``closing_hold_touch``): :func:`opposed` for
    ``"opposition"``, :func:`touched` for ``"any"``."""
    return opposed(torques, thumb, torque_min) if touch == "opposition" else touched(torques, torque_min)


class GraspConfirmation:
    """Feed it ``update(t, τ_ext)`` every tick; it says when the grasp is confirmed.
    ``direction``: the fingers' closing direction (:func:`fingerflow.fingers.closing_direction`;
    ``None`` counts a torque's magnitude)."""

    def __init__(
        self,
        torque_min: float = 0.1,
        joints_min: int = 6,
        hold_time: float = 1.0,
        break_time: float = 0.0,
        direction: FloatArray | None = None,
    ) -> None:
        if not torque_min > 0 or joints_min < 1 or not hold_time >= 0 or not break_time >= 0:
            raise ValueError(
                f"grasp confirmation needs torque_min > 0, joints_min >= 1, hold_time >= 0, break_time >= 0; got "
                f"{torque_min}, {joints_min}, {hold_time}, {break_time}"
            )
        self.torque_min, self.joints_min, self.hold_time = torque_min, joints_min, hold_time
        self.break_time = break_time
        self.direction = None if direction is None else np.asarray(direction, dtype=np.float64)
        self.since: float | None = None  # when the condition last started to hold [s]
        self._held_at = 0.0  # when it last held [s]
        self.engaged = 0  # joints above threshold at the last update

    def reset(self) -> None:
        self.since = None

    def update(self, t: float, torques: FloatArray) -> bool:
        """``True`` once the condition has held for more than ``hold_time`` up to ``t`` [s]."""
        self.engaged = int(np.count_nonzero(engaged(torques, self.torque_min, self.direction)))
        if self.engaged < self.joints_min:
            if self.since is not None and t - self._held_at > self.break_time:
                self.since = None
            return False
        if self.since is None:
            self.since = t
        self._held_at = t
        return t - self.since > self.hold_time
