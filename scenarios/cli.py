"""``fingerflow run SCENARIO.yaml`` (an entry point of the ``fingerflow.commands`` group)."""

from __future__ import annotations

import argparse
import os
from pathlib import Path
from typing import Any

from fingerflow.cli import add_command


def cmd_run(args: argparse.Namespace) -> dict[str, Any]:
    from fingerflow.scenarios.run import run_scenario
    from fingerflow.scenarios.spec import SHIPPED, load_scenario

    path = Path(args.scenario)
    if not path.exists() and args.scenario in SHIPPED:
        path = SHIPPED[args.scenario]
    scenario = load_scenario(path).with_trials(
        trials=args.trials, seed=args.seed, output=Path(args.out) if args.out else None
    )
    if args.trials is not None and args.trials < 1:
        raise SystemExit(f"fingerflow run: --trials must be >= 1, got {args.trials}")
    if args.workers < 1:
        raise SystemExit(f"fingerflow run: --workers must be >= 1, got {args.workers}")
    observer = None
    if args.viz:  # the live viewer: trials in this process, streamed to meshcat
        from fingerflow.viz.live import LiveView

        observer = LiveView(scenario.robot, rate=args.viz_rate)
        print(f"live view at {observer.url()}", flush=True)
    try:
        summary = run_scenario(scenario, workers=args.workers, progress=not args.no_progress, observer=observer)
    finally:
        if observer is not None:
            from fingerflow.viz.window import stop

            observer.finish()
            stop(observer.vis)
    if observer is not None:
        summary["viz_frames"] = observer.frames
        summary["viz_wall_share"] = observer.spent_total / max(observer.wall_total, 1e-9)
    return summary


def cmd_study(args: argparse.Namespace) -> dict[str, Any]:
    from fingerflow.scenarios.study import run_study

    if args.trials is not None and args.trials < 1:
        raise SystemExit(f"fingerflow study: --trials must be >= 1, got {args.trials}")
    if args.workers < 1:
        raise SystemExit(f"fingerflow study: --workers must be >= 1, got {args.workers}")
    out = Path(args.out) if args.out else Path("results") / f"study_{args.name}"
    return run_study(args.name, out, args.trials, args.seed, args.workers, progress=not args.no_progress)


def register(sub: Any, bench: Any) -> None:
    p = add_command(
        sub, "run", "run a scenario's trials in MuJoCo (resumable) and summarise them", cmd_run, params=False
    )
    p.add_argument("scenario", help="a scenario YAML, or a shipped one by name (tabletop, roly_poly, ...)")
    p.add_argument("--trials", type=int, default=None, help="override the file's number of trials")
    p.add_argument("--seed", type=int, default=None)
    p.add_argument(
        "--workers", type=int, default=os.cpu_count() or 1, help="parallel worker processes (default: every core)"
    )
    p.add_argument("--out", default=None, help="output folder (default: the file's)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    p.add_argument("--viz", action="store_true", help="stream the trials to a live meshcat viewer (prints its URL)")
    p.add_argument("--viz-rate", type=float, default=30.0, help="live frames per simulated second at most")
    p = add_command(
        sub, "study", "run a study of the paper (table2) on the same starts per cell", cmd_study, params=False
    )
    p.add_argument("name", choices=["table2"], help="table2: PBVS, open-loop FF and FF on the roly-poly (Table 2)")
    p.add_argument("--trials", type=int, default=None, help="trials per cell (default: the paper's, 294)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--workers", type=int, default=os.cpu_count() or 1, help="parallel worker processes")
    p.add_argument("--out", default=None, help="output folder (default: results/study_NAME)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
