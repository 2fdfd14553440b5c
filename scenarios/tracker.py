"""A simulated visual tracker (the paper's M3T on an eye-to-hand RGB-D camera, Sec. 2, 6).

It samples the object's true pose in the camera frame ``{C}`` at ``rate_hz`` (30 Hz in the
paper), adds position and orientation noise, drops a sample with probability ``dropout``
or when less than ``min_visible`` of the object is in the camera's view (``visible``: the
share of its sight points whose line of sight is clear; M3T, region- and depth-based, keeps a
partly hidden object: a thumb across the bottle's middle does not lose it), and
delivers each sample ``latency`` seconds after it was taken. The controller sees only
:meth:`Tracker.estimate`: the newest delivered measurement, *held* (``status`` held) until the
next one arrives, as the paper's loop has it: M3T reports a pose at 30 Hz and the loop never
stops for the tracker (the camera is fixed, so a held pose in ``{C}`` is the object's last seen
pose in the world, and the hand keeps closing in on it). A finite ``hold_time`` makes the track
*lost* once the newest measurement is older than that (the loop then stops the arm until it
returns): on a dorsal start that policy deadlocks, the hand hiding the object from the head
camera and the stopped arm never uncovering it (docs/results.md, "The loop keeps the last
pose"). Every drop, occlusion and loss is counted.

Time is the simulation's; randomness comes from the generator handed in, so a trial is
reproducible from its seed.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from fingerflow._checks import FloatArray
from fingerflow._yaml import ConfigError, Fields, check_number


@dataclass(frozen=True)
class TrackerParams:
    """The tracker model. rate_hz [Hz]; latency [s]; position_noise [m] (σ per axis);
    orientation_noise_deg [deg] (σ of the angle of a random-axis rotation); dropout (share of
    samples lost); hold_time [s] (how long the last estimate is used before the track counts
    as lost; ``None``, the default: until the next measurement, never lost once seen);
    occlusion (whether the line of sight is tested); min_visible (the least share of
    the object in view for a sample to be taken, ours: the tracker keeps an object while at least
    half of it shows); perfect: the true pose at every
    control tick (no rate, latency, noise, dropout or occlusion: the ladder study's perfect
    perception)."""

    rate_hz: float = 30.0
    latency: float = 0.033
    position_noise: float = 0.002
    orientation_noise_deg: float = 1.0
    dropout: float = 0.0
    hold_time: float | None = None
    occlusion: bool = True
    min_visible: float = 0.5
    perfect: bool = False

    def __post_init__(self) -> None:
        """Every field's check, however the parameters are built: the same message for the
        same bad value. The defaults above are the one source (the loader leaves a field out
        to take its default)."""
        for name, (minimum, exclusive, maximum) in _BOUNDS.items():
            if name == "hold_time" and self.hold_time is None:
                continue
            object.__setattr__(self, name, check_number(name, getattr(self, name), minimum, exclusive, maximum))
        for name in ("occlusion", "perfect"):
            if not isinstance(getattr(self, name), bool):
                raise ConfigError(f"{name}: must be true or false, got {getattr(self, name)!r}")

    @staticmethod
    def from_dict(data: Any, where: str = "tracker") -> TrackerParams:
        """The fields a mapping gives, over the defaults; errors are named under ``where``."""
        f = Fields(data, where)
        given = {name: f.raw(name) for name in (*_BOUNDS, "occlusion", "perfect") if f.has(name)}
        f.done()
        try:
            return TrackerParams(**given)
        except ConfigError as error:
            raise ConfigError(f"{where}.{error}") from error


# (minimum, exclusive, maximum) of each number of TrackerParams
_BOUNDS: dict[str, tuple[float, bool, float | None]] = {
    "rate_hz": (0.0, True, 10000.0),
    "latency": (0.0, False, 10.0),
    "position_noise": (0.0, False, None),
    "orientation_noise_deg": (0.0, False, None),
    "dropout": (0.0, False, 1.0),
    "hold_time": (0.0, False, 3600.0),
    "min_visible": (0.0, True, 1.0),
}


@dataclass(frozen=True)
class Estimate:
    """What the controller gets: ``pose`` (4×4, object in ``{C}``) or ``None`` if the track is
    lost; ``age`` [s] since that measurement was taken; ``status`` fresh | held | lost;
    ``velocity`` (3,) [m/s], the object's linear velocity in ``{C}`` from the last two
    measurements (``None`` before the second), as noisy as their difference."""

    pose: FloatArray | None
    age: float
    status: str
    velocity: FloatArray | None = None


@dataclass
class TrackerCounts:
    samples: int = 0
    dropped: int = 0
    occluded: int = 0
    lost_ticks: int = 0  # control ticks spent without a usable estimate
    losses: int = 0  # times the track went from usable to lost


def _random_rotation(rng: np.random.Generator, sigma: float) -> FloatArray:
    """A rotation about a uniform random axis by an angle drawn from N(0, σ) [rad]."""
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    angle = rng.normal() * sigma
    k = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]])
    out: FloatArray = np.eye(3) + math.sin(angle) * k + (1.0 - math.cos(angle)) * (k @ k)
    return out


@dataclass
class Tracker:
    """Feed :meth:`observe` the true pose each tick; read :meth:`estimate`."""

    params: TrackerParams
    rng: np.random.Generator
    visible: Callable[[], float] | None = None  # the share of the object in view [0, 1], if tested
    counts: TrackerCounts = field(default_factory=TrackerCounts)

    def __post_init__(self) -> None:
        self._period = 1.0 / self.params.rate_hz
        self._next_sample = 0.0
        self._pending: deque[tuple[float, FloatArray]] = deque()  # (taken at, pose)
        self._latest: tuple[float, FloatArray] | None = None
        self._previous: tuple[float, FloatArray] | None = None  # the measurement before it
        self._was_usable = False

    def observe(self, t: float, true_pose_in_camera: FloatArray) -> None:
        """Advance to time ``t`` [s]; take a sample if one is due (object pose in ``{C}``)."""
        p = self.params
        if p.perfect:
            self.counts.samples += 1
            self._deliver((t, np.array(true_pose_in_camera, dtype=np.float64)))
            return
        while t + 1e-12 >= self._next_sample:
            taken = t  # the pose seen is the one at this tick
            self._next_sample += self._period
            self.counts.samples += 1
            if p.dropout and self.rng.random() < p.dropout:
                self.counts.dropped += 1
                continue
            if p.occlusion and self.visible is not None and self.visible() < p.min_visible:
                self.counts.occluded += 1
                continue
            pose = np.array(true_pose_in_camera, dtype=np.float64)
            pose[:3, 3] += self.rng.normal(size=3) * p.position_noise
            pose[:3, :3] = _random_rotation(self.rng, math.radians(p.orientation_noise_deg)) @ pose[:3, :3]
            self._pending.append((taken, pose))
        while self._pending and self._pending[0][0] + p.latency <= t + 1e-12:
            self._deliver(self._pending.popleft())

    def _deliver(self, measurement: tuple[float, FloatArray]) -> None:
        self._previous, self._latest = self._latest, measurement

    def estimate(self, t: float) -> Estimate:
        """The newest delivered measurement at ``t`` [s], or a lost track."""
        if self._latest is None:
            usable, age, pose = False, math.inf, None
        else:
            taken, pose = self._latest
            age = t - taken
            hold = self.params.hold_time
            usable = hold is None or age <= self.params.latency + self._period + hold
        if not usable:
            self.counts.lost_ticks += 1
            if self._was_usable:
                self.counts.losses += 1
            self._was_usable = False
            return Estimate(None, age, "lost")
        self._was_usable = True
        status = "fresh" if age <= self.params.latency + self._period else "held"
        velocity = None
        if self._previous is not None and self._latest is not None and self._latest[0] > self._previous[0]:
            (t0, p0), (t1, p1) = self._previous, self._latest
            velocity = (p1[:3, 3] - p0[:3, 3]) / (t1 - t0)
        return Estimate(pose, age, status, velocity)
