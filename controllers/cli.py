"""``fingerflow bench ik`` and ``fingerflow fuzz`` (entry points of the ``fingerflow.commands``
group)."""

from __future__ import annotations

import argparse
from typing import Any

from fingerflow import cli
from fingerflow.cli import add_command


def cmd_bench_ik(args: argparse.Namespace) -> dict[str, Any]:
    from fingerflow.controllers.bench import bench_ik

    return bench_ik(args.robot, calls=args.calls, repeats=args.repeats, seed=args.seed)


def cmd_fuzz(args: argparse.Namespace) -> dict[str, Any]:
    import numpy as np
    from fingerflow.controllers.fuzz import fuzz_solve
    from fingerflow.controllers.ik import DifferentialIK
    from fingerflow.robots.load import load_spec
    from fingerflow.robots.pinocchio_model import PinocchioRobot

    from fingerflow.controller import FingerFlow
    from fingerflow.fuzz import fuzz_step

    spec = load_spec(args.robot)
    rng = np.random.default_rng(args.seed)
    out: dict[str, Any] = {"robot": spec.name, "seed": args.seed}
    point = spec.finger_flow_with({})
    capsule = spec.finger_flow_with({"object_extent": "capsule", "object_half_length": 0.07})
    for name, params in (("step_point", point), ("step_capsule", capsule)):
        report = fuzz_step(FingerFlow(params), args.steps // 2, args.bad // 2, rng)
        out[name] = report.as_dict()
    ik = DifferentialIK(PinocchioRobot(spec))
    out["solve"] = fuzz_solve(ik, args.solves, args.bad, rng).as_dict()
    parts = [out["step_point"], out["step_capsule"], out["solve"]]
    out["failures"] = sum(r["raised"] + r["nan"] + r["unbounded"] + r["bad_not_refused"] for r in parts)
    for part in parts:
        examples = part.pop("examples")
        for example in examples:
            print("failure:", example)
    return out


def register(sub: Any, bench: Any) -> None:
    p = add_command(
        sub,
        "fuzz",
        "the controller's contract on inputs of every magnitude and kind: FingerFlow.step and "
        "DifferentialIK.solve never NaN, never unbounded, bad input refused",
        cmd_fuzz,
        params=False,
    )
    p.add_argument("--robot", default="neodavid")
    p.add_argument("--steps", type=cli.count, default=100_000, help="FingerFlow.step calls (half with the capsule)")
    p.add_argument("--solves", type=cli.count, default=10_000, help="DifferentialIK.solve calls")
    p.add_argument("--bad", type=cli.count, default=1000, help="calls with a malformed argument, per function")
    p.add_argument("--seed", type=cli.seed, default=0)
    p = add_command(
        bench,
        "ik",
        "full control step (FF + Jacobian + QP) per solver, and pink's solve_ik",
        cmd_bench_ik,
        params=False,
    )
    p.add_argument("--robot", default="neodavid")
    p.add_argument("--calls", type=cli.count, default=1000)
    p.add_argument("--repeats", type=cli.count, default=3)
    p.add_argument("--seed", type=cli.seed, default=0)
