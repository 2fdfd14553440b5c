"""``fingerflow bench loop``: the closed loop's speed on a fixed trial, and where a tick goes.

The trial (a scenario's trial by index; roly-poly trial 0 by default) runs once to warm up
(the kernels' caches, the grasp pose's check) and then ``repeats`` times, each on the same
start. A run's ticks are split by timing four calls of the loop as it runs: the physics
(:meth:`Plant.physics`, ``mj_step``), Finger Flow (``FingerFlow.step``), the IK
(``DifferentialIK.solve``) and the rest (perception, the grasp sequence, the bookkeeping,
the recorder, Python around them). Each figure is the median over the repeats.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

import numpy as np
from fingerflow.scenarios.spec import Scenario
from fingerflow.scenarios.trial import Trial, run_loop


def _timed(call: Callable[..., Any], spent: list[float]) -> Callable[..., Any]:
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        start = time.perf_counter()
        try:
            return call(*args, **kwargs)
        finally:
            spent[0] += time.perf_counter() - start

    return wrapper


def _run(scenario: Scenario, trial: int) -> dict[str, float]:
    wall = time.perf_counter()
    run = Trial(scenario, trial)
    built = time.perf_counter()
    parts = {name: [0.0] for name in ("physics", "finger_flow", "ik")}
    run.plant.physics = _timed(run.plant.physics, parts["physics"])  # type: ignore[method-assign]
    run.ff.step = _timed(run.ff.step, parts["finger_flow"])  # type: ignore[method-assign]
    ik = getattr(run.carrier, "ik", None)
    if ik is not None:
        ik.solve = _timed(ik.solve, parts["ik"])
    row, _ = run_loop(run, wall)
    done = time.perf_counter()
    loop = done - built
    ticks = max(round(row.simulated_s / run.dt), 1)
    out = {
        "simulated_s": row.simulated_s,
        "setup_s": built - wall,
        "loop_s": loop,
        "simulated_per_wall_s": row.simulated_s / loop,
        "tick_us": loop / ticks * 1e6,
    }
    spent = sum(v[0] for v in parts.values())
    for name, value in parts.items():
        out[f"{name}_us"] = value[0] / ticks * 1e6
    out["rest_us"] = (loop - spent) / ticks * 1e6
    out["outcome_success"] = float(row.outcome == "success")
    return out


def bench_loop(scenario: Scenario, trial: int = 0, repeats: int = 3) -> dict[str, Any]:
    """Median figures of ``repeats`` runs of one trial (after one warm-up run): simulated
    seconds per wall second of the loop, the tick [µs] and its split, the setup [s]."""
    _run(scenario, trial)
    runs = [_run(scenario, trial) for _ in range(repeats)]
    figures: dict[str, Any] = {"scenario": scenario.name, "trial": trial, "repeats": repeats}
    figures["control_period_s"] = 1.0 / scenario.controller.rate_hz
    for key in runs[0]:
        figures[key] = float(np.median([r[key] for r in runs]))
    return figures
