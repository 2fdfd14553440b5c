"""Running a scenario: every trial once, in parallel, resumable, with a summary.

Trials are numbered ``0 .. trials-1``; trial ``k`` draws everything from the seed
``[seed, k]``, so its row is the same whichever worker runs it and in whatever order. Rows
go to ``<output>/results.jsonl`` as trials finish (``ResultsFile``); a rerun skips the trials
already there. The summary goes to ``<output>/summary.json``; trajectories to
``<output>/trajectories/``.
"""

from __future__ import annotations

import json
import multiprocessing
import sys
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

from fingerflow.robots.pinocchio_model import PinocchioRobot
from fingerflow.scenarios.plots import plot_run
from fingerflow.scenarios.results import ResultsFile, summarise
from fingerflow.scenarios.spec import Scenario
from fingerflow.scenarios.trial import draw_setup, run_trial

_SCENARIO: Scenario | None = None  # the worker processes' copy


def _init(scenario: Scenario) -> None:
    global _SCENARIO
    _SCENARIO = scenario


def _one(trial: int, observer: Callable[[dict[str, Any]], None] | None = None) -> dict[str, Any]:
    assert _SCENARIO is not None
    return run_trial(_SCENARIO, trial, _SCENARIO.output / "trajectories", observer)


def _progress(done: int, total: int, started: float, stream: Any) -> None:
    width = 30
    filled = round(width * done / max(total, 1))
    elapsed = time.perf_counter() - started
    stream.write(f"\r[{'#' * filled}{'.' * (width - filled)}] {done}/{total} trials, {elapsed:.0f} s")
    stream.flush()


def run_scenario(
    scenario: Scenario,
    workers: int = 1,
    progress: bool = True,
    plots: bool = True,
    observer: Callable[[dict[str, Any]], None] | None = None,
) -> dict[str, Any]:
    """Run the trials not yet in the results file; return the summary of all of them. An
    ``observer`` (the live viewer) sees every tick of every trial, so trials then run in
    this process, one after another."""
    results = ResultsFile(scenario.output / "results.jsonl")
    pending = [k for k in range(scenario.trials) if k not in results.done]
    if pending:  # an impossible set-up (an object out of reach) fails here, before any trial
        draw_setup(scenario, pending[0], PinocchioRobot(scenario.robot))
    started = time.perf_counter()
    stream = sys.stderr
    done = scenario.trials - len(pending)
    if progress:
        _progress(done, scenario.trials, started, stream)
    rows: Iterator[dict[str, Any]]
    if workers > 1 and len(pending) > 1 and observer is None:
        context = multiprocessing.get_context("spawn")  # no fork of MuJoCo/Pinocchio state
        pool = context.Pool(workers, initializer=_init, initargs=(scenario,))
        rows = pool.imap_unordered(_one, pending)
    else:
        pool = None
        _init(scenario)
        rows = (_one(k, observer) for k in pending)
    try:
        for row in rows:
            results.append(row)
            done += 1
            if progress:
                _progress(done, scenario.trials, started, stream)
    finally:
        if pool is not None:
            pool.terminate()
            pool.join()
    if progress:
        stream.write("\n")
    all_rows = [r for r in results.rows() if r["trial"] < scenario.trials]
    summary = summarise(all_rows)
    simulated = sum(r["simulated_s"] for r in all_rows)
    wall = sum(r["wall_s"] for r in all_rows)
    summary["realtime_factor"] = simulated / wall if wall else 0.0
    summary["scenario"] = scenario.name
    summary["kind"] = scenario.kind
    summary["controller"] = scenario.controller.kind
    times = [r["time_to_grasp"] for r in all_rows if r["time_to_grasp"] is not None]
    summary["time_to_grasp_median_s"] = sorted(times)[len(times) // 2] if times else None
    (scenario.output / "summary.json").write_text(json.dumps(summary, indent=2, sort_keys=True) + "\n")
    if plots and all_rows:
        plot_run(scenario.output, all_rows, scenario.controller.finger_flow.flow.attractor_height)
    return summary


def output_for(scenario: Scenario, out: str | None) -> Path:
    return Path(out) if out else scenario.output
