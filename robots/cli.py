"""``fingerflow robot ...``: check, benchmark and list the robot models (an entry point of
the ``fingerflow.commands`` group, so the core CLI never imports this package)."""

from __future__ import annotations

import argparse
from typing import Any

import numpy as np
from fingerflow.robots.load import available, load_spec

from fingerflow import cli
from fingerflow.cli import add_command, closing_arguments, closing_command
from fingerflow.controller import FingerFlow


def cmd_check(args: argparse.Namespace) -> dict[str, Any]:
    from fingerflow.robots.check import closing_rule, hull_coverage, kinematics, orientation_rule

    spec = load_spec(args.name)
    seed = int(np.random.SeedSequence().generate_state(1)[0]) if args.seed is None else args.seed
    figures: dict[str, Any] = {"robot": spec.name, "seed": seed}
    # each part draws from its own stream of the seed, so each figure is reproducible alone
    figures.update(kinematics(spec, args.configurations, np.random.default_rng([seed, 0])))
    figures.update(hull_coverage(spec, np.random.default_rng([seed, 1]), between=args.between))
    figures.update(closing_rule(spec, args.starts, seed))
    figures.update(orientation_rule(spec))
    return figures


def cmd_closing(args: argparse.Namespace) -> dict[str, Any]:
    from fingerflow.robots.finger_clearance import FingerClearance

    spec = load_spec(args.name)
    ff = FingerFlow.from_yaml(args.params) if args.params else FingerFlow(spec.finger_flow)
    radius = ff.params.object_radius
    return closing_command(ff, args, "fingerflow robot closing", lambda half: FingerClearance(spec, radius, half))


def cmd_reach(args: argparse.Namespace) -> dict[str, Any]:
    from fingerflow.controllers.params import IKParams
    from fingerflow.robots.grasp_reach import grasp_posture, solver_starts
    from fingerflow.robots.pinocchio_model import PinocchioRobot

    spec = load_spec(args.name)
    margin = IKParams.for_robot(spec).limit_margin  # the IK never commands a joint nearer its limit
    params = FingerFlow.from_yaml(args.params).params if args.params else spec.finger_flow
    robot = PinocchioRobot(spec)
    starts = solver_starts(robot, args.starts)
    centre = np.asarray(args.centre, dtype=float)
    x_star = np.array([0.0, 0.0, params.flow.attractor_height])
    found = grasp_posture(robot, centre, np.array([0.0, 0.0, 1.0]), x_star, params.desired_rotation, starts, margin)
    figures: dict[str, Any] = {"robot": spec.name, "centre_m": centre.tolist(), "reached": found is not None}
    if found is not None:
        figures.update(
            {
                "posture_rad": dict(zip(spec.arm_active, np.round(found.q, 4).tolist(), strict=True)),
                "limit_margin_rad": round(found.margin, 4),
                "conditioning": round(found.conditioning, 4),
                "axis_error_deg": round(found.axis_error_deg, 3),  # off ᴴR_d's, within EXACT_AXIS_DEG
            }
        )
    return figures


def cmd_bench(args: argparse.Namespace) -> dict[str, Any]:
    from fingerflow.robots.bench import bench_robot

    return bench_robot(load_spec(args.name), steps=args.steps, calls=args.calls, repeats=args.repeats)


def cmd_list(args: argparse.Namespace) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for name in available():
        spec = load_spec(name)
        out[name] = f"{len(spec.arm_active)} active arm joints, {len(spec.finger_joints)} finger joints"
    return out


def register(sub: Any, bench: Any) -> None:
    robot = sub.add_parser("robot", help="robot models: check, bench, list")
    group = robot.add_subparsers(dest="robot_command", required=True)
    p = add_command(
        group,
        "check",
        "kinematics of the three loaders, the hull's coverage, the closing and orientation rules",
        cmd_check,
        params=False,
    )
    p.add_argument("name", help=f"robot name ({', '.join(available())}) or path of a robot.yaml")
    p.add_argument("--configurations", type=cli.count, default=1000, help="random configurations for the kinematics")
    p.add_argument("--between", type=cli.count, default=10, help="finger configurations between cage and power grasp")
    p.add_argument("--seed", type=cli.seed, default=None)
    p.add_argument("--starts", type=cli.count, default=100, help="starts of the closing rule's check (Q_f)")
    p = add_command(
        group,
        "closing",
        "the closing rule with this robot's fingers: caged before they close, by the hull and the real fingers",
        cmd_closing,
    )
    p.add_argument("name", help="robot name or path of a robot.yaml")
    closing_arguments(p)
    p = add_command(
        group,
        "reach",
        "can the arm hold an upright cylinder at CENTRE at the grasp pose (x*, R_d's axis), within its limits?",
        cmd_reach,
    )
    p.add_argument("name", help="robot name or path of a robot.yaml")
    p.add_argument(
        "--centre", type=float, nargs=3, required=True, metavar=("X", "Y", "Z"), help="object centre [m], world"
    )
    p.add_argument("--starts", type=cli.count, default=8, help="random starts of the solver besides home")
    p = add_command(group, "bench", "mj_step with table and bottle; Pinocchio FK + Jacobian", cmd_bench, params=False)
    p.add_argument("name", help="robot name or path of a robot.yaml")
    p.add_argument("--steps", type=cli.count, default=2000)
    p.add_argument("--calls", type=cli.count, default=2000)
    p.add_argument("--repeats", type=cli.count, default=5)
    add_command(group, "list", "the robots under robots/", cmd_list, params=False)
