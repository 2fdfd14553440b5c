"""Running a scenario: every trial once, in parallel, resumable, with a summary.

Trials are numbered ``0 .. trials-1``; trial ``k`` draws everything from the seed
``[seed, k]``, so its row is the same whichever worker runs it and in whatever order. Rows
go to ``<output>/results.jsonl`` as trials finish (``ResultsFile``); a rerun skips the trials
already there. The summary goes to ``<output>/summary.json``; trajectories to
``<output>/trajectories/``.
"""

from __future__ import annotations

import json
import sys
import time
from collections.abc import Callable, Iterator
from typing import Any

from fingerflow.robots.pinocchio_model import PinocchioRobot
from fingerflow.scenarios.engine import Engine, LocalPool, TrialResult, trajectory_name, trial_task
from fingerflow.scenarios.folder import RunFolder
from fingerflow.scenarios.plots import plot_run
from fingerflow.scenarios.results import ResultsFile, summarise
from fingerflow.scenarios.spec import Scenario
from fingerflow.scenarios.start import draw_setup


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
    engine: Engine | None = None,
) -> dict[str, Any]:
    """Run the trials not yet in the results file; return the summary of all of them.

    The trials run on ``engine`` (default: a :class:`LocalPool` of ``workers`` processes;
    a :class:`~fingerflow.scenarios.engine.DaskCluster` runs them on a cluster). An
    ``observer`` (the live viewer) sees every tick of every trial, so trials then run in
    this process, one after another."""
    with RunFolder(scenario):
        return _run(scenario, workers, progress, plots, observer, engine)


def _run(
    scenario: Scenario,
    workers: int,
    progress: bool,
    plots: bool,
    observer: Callable[[dict[str, Any]], None] | None,
    engine: Engine | None,
) -> dict[str, Any]:
    results = ResultsFile(scenario.output / "results.jsonl")
    if results.rejected:
        sys.stderr.write(
            f"{results.path}: {results.rejected} unreadable line(s) moved to {results.rejected_path.name}; "
            "their trials run again\n"
        )
    done_before = {k for k in results.done if k < scenario.trials}
    pending = (k for k in range(scenario.trials) if k not in done_before)  # iterated, never a list
    first = next((k for k in range(scenario.trials) if k not in done_before), None)
    if first is not None:  # an impossible set-up (an object out of reach) fails here, before any trial
        draw_setup(scenario, first, PinocchioRobot(scenario.robot))
    started = time.perf_counter()
    stream = sys.stderr
    done = len(done_before)
    if progress:
        _progress(done, scenario.trials, started, stream)
    finished: Iterator[TrialResult]
    if observer is not None:
        finished = (trial_task(scenario, k, observer) for k in pending)
    else:
        if engine is None:
            engine = LocalPool(workers if scenario.trials - done > 1 else 1)
        finished = engine.run(scenario, pending)
    trajectories = scenario.output / "trajectories"
    trajectories.mkdir(parents=True, exist_ok=True)
    for row, trajectory in finished:
        (trajectories / trajectory_name(row["trial"])).write_bytes(trajectory)
        results.append(row)
        done += 1
        if progress:
            _progress(done, scenario.trials, started, stream)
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
