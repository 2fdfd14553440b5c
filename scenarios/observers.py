"""What watches a trial's loop: the outcome bookkeeping (:class:`Bookkeeper`, whose
:meth:`~Bookkeeper.row` is the trial's :class:`TrialRow`) and the trajectory
(:class:`Recorder`). Each sees every control tick (:class:`Tick`) and changes nothing in the
simulation; the loop (``scenarios/trial.py``) calls them in a fixed order.

The outcome is ``success`` (confirmed within ``HELD_DISTANCE`` of ``x*``, and still there when
the pour ends) or the first failure that applies: ``dropped`` (confirmed, then lost),
``false_confirmation`` (confirmed while the object was not in the hand: the torques came from
another contact), ``finger_collision`` (the hand touched the object before caging it,
``ε < CAGED``, and no grasp followed), ``knocked_away`` (the object fell over or left its
support), ``lost_tracking`` (more than a second in all without a fresh measurement: the
estimate held or lost), ``timeout``.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any, NamedTuple

import numpy as np
from fingerflow.controllers.sequence import Phase

from fingerflow._checks import FloatArray
from fingerflow.controller import StepResult

CAGED = 0.5  # ε above which the object counts as in the hand cage
HELD_DISTANCE = 0.08  # [m] object centre to x* at confirmation and after the pour for a grasp
RECORD_RATE = 100.0  # [Hz] of the saved trajectory
LOST_TRACKING_S = 1.0  # [s] without a fresh measurement for a lost track


class Tick(NamedTuple):
    """One control tick as the loop saw it (a named tuple: cheap to build every tick): the
    time [s], the object's true pose (4×4) and speed [m/s], the hand's pose (4×4) as the
    controller knows it, the object's true and seen position in ``{H}`` [m] (``seen`` False
    while the track is lost; ``fresh`` False while the estimate is held or lost), the
    controller's output (``None`` while lost), the finger torques [N m], the sequence's phase,
    ε, and the hand link touching the object with the contact point (world) while approaching."""

    t: float
    truth: FloatArray
    speed: float
    hand: FloatArray
    q_fingers: FloatArray
    x_true: FloatArray
    x: FloatArray
    seen: bool
    fresh: bool
    out: StepResult | None
    torques: FloatArray
    phase: Phase
    closing: float
    touch: tuple[str, FloatArray] | None


@dataclass(frozen=True)
class TrialRow:
    """A trial's results row (one line of ``results.jsonl``, :meth:`as_dict`)."""

    trial: int
    outcome: str
    grasped: bool  # Table 2's criterion: confirmed within HELD_DISTANCE of x*
    held: bool  # still in the hand after the pour (= success)
    side: str  # the start side (the hand's side facing the object): palmar | dorsal
    time_to_grasp: float | None  # [s] of the confirmation
    object_peak_speed: float  # [m/s]
    distance_at_confirmation: float | None  # [m] object to x*
    in_cage: str | None  # slid | rolled: how the object moved between first contact and confirmation
    closest_distance: float  # [m] object to x* before the confirmation
    first_touch: dict[str, Any] | None  # the first hand link to touch the object, and the moment
    ik_fallbacks: int
    ik_soft: int
    tracker_lost_s: float
    tracker_occluded: int
    start_x: list[float]  # [m] the object's start in the start hand frame
    simulated_s: float
    wall_s: float

    def as_dict(self) -> dict[str, Any]:
        return asdict(self)


class Bookkeeper:
    """What the row needs, tick by tick: the peak speed, the closest approach, the first
    touch, whether the hand touched before caging, the confirmation, the lost time, a fall."""

    def __init__(self, attractor: FloatArray, gamma: Any, dt: float, desired: FloatArray) -> None:
        self.attractor, self._gamma, self._dt, self._desired = attractor, gamma, dt, desired
        self.peak_speed, self.closest, self.lost_time = 0.0, math.inf, 0.0
        self.first_touch: dict[str, Any] | None = None
        self.touched_before_cage = self.fell = False
        self.confirmed_at: float | None = None
        self.distance_at_confirm, self.spin_at_confirm = math.nan, math.nan
        self.spin_at_contact: float | None = None

    def see(self, tick: Tick, knocked_over: bool) -> None:
        self.peak_speed = max(self.peak_speed, tick.speed)
        if not tick.fresh:
            self.lost_time += self._dt
        approaching = tick.phase is Phase.APPROACH
        if approaching:
            self.closest = min(self.closest, float(np.linalg.norm(tick.x_true - self.attractor)))
        if tick.touch is not None and self.first_touch is None:
            self.first_touch = self._touch(tick)
        if tick.touch is not None and tick.closing < CAGED:
            self.touched_before_cage = True
        if self.spin_at_contact is None and np.any(np.abs(tick.torques) > 0):
            self.spin_at_contact = _spin(tick.truth)
        if self.confirmed_at is None and not approaching:
            self.confirmed_at = tick.t
            self.distance_at_confirm = float(np.linalg.norm(tick.x_true - self.attractor))
            self.spin_at_confirm = _spin(tick.truth)
        self.fell |= knocked_over

    def _touch(self, tick: Tick) -> dict[str, Any]:
        assert tick.touch is not None
        link, point = tick.touch
        return {
            "time": tick.t,
            "link": link,
            # where on the object: the contact in the object's frame (its axis is z) [m]
            "on_object": np.linalg.solve(tick.truth, np.r_[point, 1.0])[:3].tolist(),
            "closing": tick.closing,
            "gamma": float(self._gamma(tick.q_fingers, tick.x_true)),
            "tracker_error": float(np.linalg.norm(tick.x - tick.x_true)) if tick.seen else None,
            "object_speed": tick.speed,
            # the object's true orientation in {H} against ᴴR_d: its whole rotation and its axis [deg]
            **_orientation_errors(tick.hand[:3, :3].T @ tick.truth[:3, :3], self._desired),
        }

    def outcome(self, x_end: FloatArray, fell_off: bool) -> tuple[str, bool, bool]:
        """``(outcome, grasped, held)`` from the object's end position in ``{H}`` [m]."""
        confirmed = self.confirmed_at is not None
        grasped = confirmed and self.distance_at_confirm < HELD_DISTANCE
        held = grasped and float(np.linalg.norm(x_end - self.attractor)) < HELD_DISTANCE
        if held:
            return "success", grasped, held
        if confirmed:
            return ("dropped" if grasped else "false_confirmation"), grasped, held
        if self.touched_before_cage:
            return "finger_collision", grasped, held
        if self.fell or fell_off:
            return "knocked_away", grasped, held
        return ("lost_tracking" if self.lost_time > LOST_TRACKING_S else "timeout"), grasped, held

    def in_cage(self) -> str | None:
        if self.confirmed_at is None:
            return None
        turned = wrap_angle(self.spin_at_confirm - (self.spin_at_contact or 0.0))
        return "rolled" if abs(turned) > math.radians(30) else "slid"


class Recorder:
    """The trajectory at ``RECORD_RATE``: time, joints, object and hand poses, ``x``, the
    twist, the phase, ε, whether the grasp is engaged and the hand touches."""

    KEYS = ("t", "q", "object", "hand", "x", "twist", "phase", "closing", "engaged", "touching")

    def __init__(self) -> None:
        self.record: dict[str, list[Any]] = {k: [] for k in self.KEYS}
        self._next = 0.0

    def due(self, t: float) -> bool:
        """Whether a tick at ``t`` [s] is recorded (the loop reads the joints only then)."""
        return t >= self._next

    def see(self, tick: Tick, q: FloatArray, engaged: bool) -> None:
        """Record ``tick`` with the joints ``q`` after the plant's step (if :meth:`due`)."""
        if not self.due(tick.t):
            return
        self._next += 1.0 / RECORD_RATE
        values = (
            tick.t,
            q,
            tick.truth,
            tick.hand,
            tick.x_true,
            np.zeros(6) if tick.out is None else np.asarray(tick.out.hand_twist),
            tick.phase.value,
            tick.closing,
            engaged,
            tick.touch is not None,
        )
        for key, value in zip(self.KEYS, values, strict=True):
            self.record[key].append(value)

    def arrays(self) -> dict[str, Any]:
        return {k: np.asarray(v) for k, v in self.record.items()}


def _orientation_errors(rotation: FloatArray, desired: FloatArray) -> dict[str, float]:
    """``rotation_error_deg``, the angle of ``rotation desiredᵀ``, and ``axis_error_deg``, the
    angle between the two z axes (the cylinder's axis) [deg]."""
    cos = (float(np.trace(rotation @ desired.T)) - 1.0) / 2.0
    axis = float(rotation[:, 2] @ desired[:, 2])
    return {
        "rotation_error_deg": math.degrees(math.acos(min(1.0, max(-1.0, cos)))),
        "axis_error_deg": math.degrees(math.acos(min(1.0, max(-1.0, axis)))),
    }


def _spin(pose: FloatArray) -> float:
    """The object's rotation about its own axis (its x axis's heading in the plane normal to z)."""
    x_axis = pose[:3, 0]
    return float(math.atan2(x_axis[1], x_axis[0]))


def wrap_angle(a: float) -> float:
    """``a`` [rad] wrapped to [-π, π) (0 for a non-finite angle)."""
    return float((a + math.pi) % (2 * math.pi) - math.pi) if math.isfinite(a) else 0.0
