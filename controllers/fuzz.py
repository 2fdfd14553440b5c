"""Fuzzing the IK's contract: :meth:`DifferentialIK.solve` never raises, and returns a finite
command inside the joint limits' box for finite inputs of any magnitude, and ``bad_input``
with a zero command for every malformed one (``fingerflow fuzz``).
"""

from __future__ import annotations

import numpy as np
from fingerflow.controllers.ik import DifferentialIK, velocity_bounds

from fingerflow.fuzz import FuzzReport, bad_inputs, magnitude_vector

TOLERANCE = 1e-9  # [rad/s] slack on the box


def fuzz_solve(ik: DifferentialIK, calls: int, bad_calls: int, rng: np.random.Generator) -> FuzzReport:
    """``calls`` solves on finite inputs (joints inside and far outside their limits, twists
    and points of any magnitude, with and without a point), then ``bad_calls`` with one
    malformed argument each."""
    report = FuzzReport()
    arm, n = ik.arm, ik.n
    for i in range(calls):
        kind = i % 4  # a quarter at realistic scales, the rest any magnitude
        q = arm.lower + (arm.upper - arm.lower) * rng.uniform(size=n)
        if kind == 3:
            q = magnitude_vector(rng, n)
        twist = rng.normal(size=6) * 0.3 if kind == 0 else magnitude_vector(rng, 6)
        point = None if i % 2 else (rng.normal(size=3) * 0.1 if kind == 0 else magnitude_vector(rng, 3))
        report.calls += 1
        try:
            out = ik.solve(q, twist, point)
        except Exception as error:
            report.raised[type(error).__name__] += 1
            report.note(f"solve raised {type(error).__name__}: {error}")
            continue
        if not np.isfinite(out.velocity).all():
            report.nan += 1
            report.note(f"solve returned non-finite q̇ (mode {out.mode})")
            continue
        with np.errstate(over="ignore"):  # q far beyond its limits: the box saturates, as it should
            lower, upper = velocity_bounds(arm, q, ik.params, ik.rate_hz)
        if (
            out.velocity.shape != (n,)
            or (out.velocity < lower - TOLERANCE).any()
            or (out.velocity > upper + TOLERANCE).any()
        ):
            report.unbounded += 1
            report.note(f"solve's q̇ leaves the box (mode {out.mode})")
    good = {"q": arm.home.copy(), "twist": np.zeros(6), "point": np.zeros(3)}
    shapes = {"q": (n,), "twist": (6,), "point": (3,)}
    names = list(good)
    for i in range(bad_calls):
        name = names[i % len(names)]
        candidates = [c for c in bad_inputs(shapes[name]) if not (name == "point" and c is None)]
        args = dict(good)
        args[name] = candidates[(i // len(names)) % len(candidates)]
        report.bad_calls += 1
        try:
            out = ik.solve(args["q"], args["twist"], args["point"])
        except Exception as error:
            report.raised[type(error).__name__] += 1
            report.note(f"solve raised {type(error).__name__} for a bad {name}: {error}")
            continue
        if out.mode != "bad_input" or np.any(out.velocity != 0.0):
            report.wrong_error["accepted"] += 1
            report.note(f"solve took a bad {name} ({args[name]!r}) as mode {out.mode}")
    return report
