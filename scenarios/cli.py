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
    return run_scenario(scenario, workers=args.workers, progress=not args.no_progress)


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
