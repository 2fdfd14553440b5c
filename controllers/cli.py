"""``fingerflow bench ik`` (an entry point of the ``fingerflow.commands`` group)."""

from __future__ import annotations

import argparse
from typing import Any

from fingerflow.cli import add_command


def cmd_bench_ik(args: argparse.Namespace) -> dict[str, Any]:
    from fingerflow.controllers.bench import bench_ik

    return bench_ik(args.robot, calls=args.calls, repeats=args.repeats, seed=args.seed)


def register(sub: Any, bench: Any) -> None:
    p = add_command(
        bench,
        "ik",
        "full control step (FF + Jacobian + QP) per solver, and pink's solve_ik",
        cmd_bench_ik,
        params=False,
    )
    p.add_argument("--robot", default="neodavid")
    p.add_argument("--calls", type=int, default=1000)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--seed", type=int, default=0)
