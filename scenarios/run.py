"""Running a scenario: every trial once, in parallel, resumable, with a summary.

Trials are numbered ``0 .. trials-1``; trial ``k`` draws everything from the seed
``[seed, k]``, so its row is the same whichever worker runs it and in whatever order. Rows
go to ``<output>/results.jsonl`` as trials finish (``ResultsFile``); a rerun skips the trials
already there. The summary goes to ``<output>/summary.json``; trajectories to
``<output>/trajectories/``.
"""

from __future__ import annotations

import hashlib
import json
import sys
import time
from collections.abc import Callable, Iterator
from typing import Any

from fingerflow.robots.pinocchio_model import PinocchioRobot
from fingerflow.scenarios.engine import Engine, LocalPool, TrialResult, trajectory_name, trial_task
from fingerflow.scenarios.plots import plot_run
from fingerflow.scenarios.results import ResultsFile, summarise
from fingerflow.scenarios.spec import Scenario
from fingerflow.scenarios.trial import draw_setup


def _progress(done: int, total: int, started: float, stream: Any) -> None:
    width = 30
    filled = round(width * done / max(total, 1))
    elapsed = time.perf_counter() - started
    stream.write(f"\r[{'#' * filled}{'.' * (width - filled)}] {done}/{total} trials, {elapsed:.0f} s")
    stream.flush()


def manifest(scenario: Scenario) -> dict[str, Any]:
    """What a results folder holds a run of: the scenario's name, kind, seed, controller and
    robot, and a fingerprint of every setting a row depends on (not the number of trials, not
    the folder, not where the robot's files lie)."""
    settings = [
        scenario.name,
        scenario.kind,
        repr(scenario.seed),
        repr(scenario.duration),
        repr(scenario.controller),
        repr(scenario.bottle),
        repr(scenario.tracker),
        repr(scenario.sequence),
        json.dumps(scenario.setup, sort_keys=True, default=repr),
        scenario.torque_source,
        scenario.robot.name,
        repr(scenario.robot.plant),
    ]
    return {
        "scenario": scenario.name,
        "kind": scenario.kind,
        "seed": scenario.seed,
        "controller": scenario.controller.kind,
        "robot": scenario.robot.name,
        "fingerprint": hashlib.sha256("\n".join(settings).encode()).hexdigest(),
    }


def claim_folder(scenario: Scenario) -> None:
    """Write the folder's manifest, or check that its rows are this scenario's: a folder that
    holds another run (another scenario, seed, controller or setting) is an error, so runs
    never mix. A folder from before manifests is taken as it is."""
    path = scenario.output / "run.json"
    mine = manifest(scenario)
    if path.exists():
        theirs = json.loads(path.read_text())
        if theirs != mine:
            differ = [k for k in mine if theirs.get(k) != mine[k]]
            raise ValueError(
                f"{scenario.output}: holds a run of {theirs.get('scenario')!r} (seed {theirs.get('seed')}, "
                f"controller {theirs.get('controller')}), not of {mine['scenario']!r} (seed {mine['seed']}, "
                f"controller {mine['controller']}): {', '.join(differ)} differ; give another --out"
            )
        return
    scenario.output.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(mine, indent=2, sort_keys=True) + "\n")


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
    claim_folder(scenario)
    results = ResultsFile(scenario.output / "results.jsonl")
    pending = [k for k in range(scenario.trials) if k not in results.done]
    if pending:  # an impossible set-up (an object out of reach) fails here, before any trial
        draw_setup(scenario, pending[0], PinocchioRobot(scenario.robot))
    started = time.perf_counter()
    stream = sys.stderr
    done = scenario.trials - len(pending)
    if progress:
        _progress(done, scenario.trials, started, stream)
    finished: Iterator[TrialResult]
    if observer is not None:
        finished = (trial_task(scenario, k, observer) for k in pending)
    else:
        finished = (engine or LocalPool(workers)).run(scenario, pending)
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
