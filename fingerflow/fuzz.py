"""Fuzzing the controller's contract: :meth:`FingerFlow.step` on inputs of every magnitude
returns a finite, bounded command, and on every malformed input raises ``ValueError``
naming the argument (``fingerflow fuzz``; a small fixed-seed run is a test).

The draws (:func:`magnitude_vector`, :func:`any_matrix`, :data:`BAD_INPUTS`) are shared with
the IK's fuzz (``fingerflow.controllers.fuzz``).
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from fingerflow._checks import FloatArray
from fingerflow.controller import FingerFlow

TOLERANCE = 1e-9  # relative slack on the speed limits


def magnitude_vector(rng: np.random.Generator, size: int) -> FloatArray:
    """A vector of ``size`` with a random direction and a norm of ``10^u``, ``u`` uniform in
    [-320, 307] (subnormal to near the float range), or one of the edge cases (0, ±1e308 per
    element, one huge element among small ones)."""
    kind = rng.integers(8)
    if kind == 0:
        return np.zeros(size)
    if kind == 1:
        return np.asarray(rng.choice([-1.0, 1.0], size), dtype=np.float64) * 1e308
    if kind == 2:
        spiked: FloatArray = rng.normal(size=size) * 0.1
        spiked[rng.integers(size)] = float(rng.choice([-1.0, 1.0])) * 10.0 ** float(rng.uniform(0, 307))
        return spiked
    direction: FloatArray = rng.normal(size=size)
    norm = 10.0 ** float(rng.uniform(-320, 307))
    scaled: FloatArray = direction * (norm / float(np.linalg.norm(direction)))
    return scaled


def any_matrix(rng: np.random.Generator) -> FloatArray:
    """A 3x3 matrix: a rotation, a rotation with noise, a singular, zero or huge matrix."""
    kind = rng.integers(5)
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    rotation = q * np.sign(np.linalg.det(q))
    if kind == 0:
        return np.asarray(rotation)
    if kind == 1:
        return np.asarray(rotation + rng.normal(size=(3, 3)) * 10.0 ** rng.uniform(-12, 0))
    if kind == 2:
        return np.zeros((3, 3))
    if kind == 3:
        return np.outer(rng.normal(size=3), rng.normal(size=3))  # rank 1
    return np.asarray(rng.normal(size=(3, 3)) * 10.0 ** rng.uniform(-300, 300))


def bad_inputs(shape: tuple[int, ...]) -> list[Any]:
    """Malformed values for an argument of ``shape``: every non-numeric kind, complex,
    ragged, the wrong shape, non-finite, integers beyond the float range."""
    good = np.zeros(shape)
    nan = good.copy()
    nan.flat[-1] = math.nan
    inf = good.copy()
    inf.flat[0] = math.inf
    ragged: list[Any] = [[0.0, 0.0], [0.0]]
    return [
        None,
        "text",
        b"bytes",
        {"x": 1.0},
        {1.0, 2.0},
        object(),
        ragged,
        good.astype(complex) + 1j,
        [1j] * int(np.prod(shape)),
        np.zeros(tuple(s + 1 for s in shape)),
        np.zeros(()),
        np.zeros((0,)),
        nan,
        inf,
        -inf,
        np.full(shape, 10**400, dtype=object),
        np.full(shape, "1.0"),
        np.full(shape, True),
    ]


@dataclass
class FuzzReport:
    """Counts of a fuzz run: calls, what raised (by exception type), NaN and unbounded outputs."""

    calls: int = 0
    bad_calls: int = 0
    raised: Counter[str] = field(default_factory=Counter)
    wrong_error: Counter[str] = field(default_factory=Counter)  # a bad input not refused as promised
    nan: int = 0
    unbounded: int = 0
    examples: list[str] = field(default_factory=list)

    def note(self, what: str) -> None:
        if len(self.examples) < 5:
            self.examples.append(what)

    def as_dict(self) -> dict[str, Any]:
        return {
            "calls": self.calls,
            "bad_calls": self.bad_calls,
            "raised": sum(self.raised.values()),
            "raised_by_type": dict(self.raised),
            "bad_not_refused": sum(self.wrong_error.values()),
            "nan": self.nan,
            "unbounded": self.unbounded,
            "examples": self.examples,
        }


def _finger_range(ff: FingerFlow) -> tuple[FloatArray, FloatArray]:
    p = ff.params
    low = np.minimum(p.hand_cage, p.power_grasp)
    high = np.maximum(p.hand_cage, p.power_grasp)
    return low, high


def fuzz_step(ff: FingerFlow, calls: int, bad_calls: int, rng: np.random.Generator) -> FuzzReport:
    """``calls`` steps on finite inputs of any magnitude: each must return a finite twist
    within the speed limits and finger targets between the hand cage and the power grasp;
    then ``bad_calls`` steps with one malformed argument each: each must raise
    ``ValueError`` naming that argument."""
    report = FuzzReport()
    p = ff.params
    n = p.hull.n_finger_joints
    low, high = _finger_range(ff)
    near = np.array([0.0, 0.0, p.flow.attractor_height])
    for i in range(calls):
        kind = i % 4  # a quarter near the hand at realistic scales, the rest any magnitude
        if kind == 0:
            x = near + rng.normal(size=3) * 0.1
            q = low + (high - low) * rng.uniform(size=n)
        else:
            x = magnitude_vector(rng, 3)
            q = magnitude_vector(rng, n) if kind == 3 else low + (high - low) * rng.uniform(size=n)
        rotation = any_matrix(rng)
        twist = magnitude_vector(rng, 6) if kind == 2 else None
        report.calls += 1
        try:
            out = ff.step(x, rotation, q, twist)
        except Exception as error:
            report.raised[type(error).__name__] += 1
            report.note(f"step raised {type(error).__name__}: {error} (x={x.tolist()})")
            continue
        values = np.concatenate([out.hand_twist, out.finger_targets, [out.closing]])
        if not np.isfinite(values).all():
            report.nan += 1
            report.note(f"step returned non-finite values for x={x.tolist()}")
            continue
        linear = float(np.linalg.norm(out.hand_twist[:3]))
        angular = float(np.linalg.norm(out.hand_twist[3:]))
        fingers_ok = bool(np.all(out.finger_targets >= low - 1e-9) and np.all(out.finger_targets <= high + 1e-9))
        if (
            linear > p.max_linear_speed * (1 + TOLERANCE)
            or angular > p.max_angular_speed * (1 + TOLERANCE)
            or not fingers_ok
            or not 0.0 <= out.closing <= 1.0
        ):
            report.unbounded += 1
            report.note(f"step returned |v| {linear:.3g}, |w| {angular:.3g} for x={x.tolist()}")
    good: dict[str, Callable[[], Any]] = {
        "object_position": lambda: near.copy(),
        "object_rotation": lambda: np.eye(3),
        "q_fingers": lambda: low.copy(),
        "object_twist": lambda: np.zeros(6),
    }
    shapes = {"object_position": (3,), "object_rotation": (3, 3), "q_fingers": (n,), "object_twist": (6,)}
    names = list(good)
    for i in range(bad_calls):
        name = names[i % len(names)]
        candidates = bad_inputs(shapes[name])
        if name == "object_twist":
            candidates = [c for c in candidates if c is not None]  # None: no feed-forward, allowed
        args = {k: make() for k, make in good.items()}
        args[name] = candidates[(i // len(names)) % len(candidates)]
        report.bad_calls += 1
        try:
            ff.step(args["object_position"], args["object_rotation"], args["q_fingers"], args["object_twist"])
        except ValueError as error:
            if name not in str(error):
                report.wrong_error["unnamed"] += 1
                report.note(f"step's error does not name {name}: {error}")
            continue
        except Exception as error:
            report.wrong_error[type(error).__name__] += 1
            report.note(f"step raised {type(error).__name__} for a bad {name}: {error}")
            continue
        report.wrong_error["accepted"] += 1
        report.note(f"step accepted {name}={args[name]!r}")
    return report
