"""``fingerflow run SCENARIO`` and ``fingerflow study NAME`` (entry points of the
``fingerflow.commands`` group)."""

from __future__ import annotations

import argparse
import os
from pathlib import Path
from typing import Any

from fingerflow import cli
from fingerflow.cli import add_command

# the studies are the files in scenarios/studies/ (read here without importing the simulation)
STUDY_NAMES = tuple(sorted(p.stem for p in (Path(__file__).resolve().parent / "studies").glob("*.yaml")))
SCENARIO_NAMES = tuple(sorted(p.stem for p in Path(__file__).resolve().parent.glob("*.yaml")))  # one per kind


def _scenario_path(name: str) -> Path:
    """A scenario's YAML: the path itself, or a shipped scenario's by name."""
    from fingerflow.scenarios.spec import SHIPPED

    path = Path(name)
    if not path.exists() and name in SHIPPED:
        return SHIPPED[name]
    if not path.exists():
        raise ValueError(f"scenario {name!r}: no such file, nor a shipped scenario (shipped: {', '.join(SHIPPED)})")
    return path


def _scenario(name: str) -> Any:
    """A scenario from a YAML path, or a shipped one by name."""
    from fingerflow.scenarios.spec import load_scenario

    return load_scenario(_scenario_path(name))


def cmd_bench_loop(args: argparse.Namespace) -> dict[str, Any]:
    from fingerflow.scenarios.bench import bench_loop

    given = {k: getattr(args, k) for k in ("trial", "repeats") if getattr(args, k) is not None}
    return bench_loop(_scenario(args.scenario), **given)


def cmd_run(args: argparse.Namespace) -> dict[str, Any]:
    from fingerflow.scenarios.run import run_scenario

    scenario = _scenario(args.scenario).with_trials(
        trials=args.trials, seed=args.seed, output=Path(args.out) if args.out else None
    )
    if args.fresh:
        _start_over(scenario.output)
    if args.viz and args.cluster is not None:
        raise SystemExit("fingerflow run: --viz runs the trials in this process, it cannot take --cluster")
    engine = _engine(args, "fingerflow run")
    observer = None
    if args.viz:  # the live viewer: trials in this process, streamed to meshcat
        from fingerflow.viz.live import LiveView

        observer = LiveView(scenario.robot, rate=args.viz_rate)
        print(f"live view at {observer.url()}", flush=True)
    try:
        summary = run_scenario(scenario, progress=not args.no_progress, observer=observer, engine=engine)
    finally:
        if observer is not None:
            from fingerflow.viz.window import stop

            observer.finish()
            stop(observer.vis)
    summary["output"] = str(scenario.output)  # where the rows, summary and plots are
    if observer is not None:
        summary["viz_frames"] = observer.frames
        summary["viz_wall_share"] = observer.spent_total / max(observer.wall_total, 1e-9)
    return summary


def _with_radius(name: str, scenario: Any, radius: float) -> Any:
    """``scenario`` with its object's radius set to ``radius`` [m] and ``x*3`` lifted to it if
    lower (Table 3's convention: the bottle rests on the palm at ``x*``)."""
    from fingerflow.scenarios.spec import scenario_from_dict

    from fingerflow._yaml import deep_merge, load_mapping

    path = _scenario_path(name)
    height = max(scenario.controller.finger_flow.flow.attractor_height, radius)
    over = {"object": {"radius": radius}, "controller": {"finger_flow": {"attractor": [0.0, 0.0, height]}}}
    return scenario_from_dict(deep_merge(load_mapping(path), over), path.parent, path.stem)


def cmd_grip(args: argparse.Namespace) -> dict[str, Any]:
    from fingerflow.robots.coverage import power_grasp_coverage
    from fingerflow.robots.grip import CONFIRMATION_MARGIN, GRAVITY_DIRECTIONS, choose_power_grasp_depth, grip_check

    scenario = _scenario(args.scenario)
    if scenario.bottle is None:
        raise SystemExit(f"fingerflow grip: scenario {args.scenario!r} has no object")
    if args.radius is not None:
        scenario = _with_radius(args.scenario, scenario, args.radius)
    robot = scenario.robot
    out: dict[str, Any] = {"robot": robot.name, "scenario": scenario.name, "object_radius_m": scenario.bottle.radius}
    if args.choose:
        # the rule deepens the robot's own power grasp, not the one already deepened for r_o
        base = scenario.controller.finger_flow.with_changes(power_grasp=robot.finger_flow.power_grasp)
        margin = CONFIRMATION_MARGIN if args.margin is None else args.margin
        seq = scenario.sequence
        choice = choose_power_grasp_depth(
            robot, scenario.bottle, base, seq.torque_min, seq.joints_min, margin, seq.torque_direction
        )
        out["margin_joints"] = margin
        for depth, engaged, held in zip(choice.depths, choice.engaged, choice.held, strict=True):
            closed = robot.deepened(base.power_grasp, depth)
            out[f"depth_{depth:.1f}"] = {
                "engaged_joints": engaged,
                "held": held,
                "hull_coverage_closed": power_grasp_coverage(robot, closed),
            }
        out["chosen_depth_rad"] = choice.depth
        out["robot_depth_rad"] = robot.grasp_depth_for(scenario.bottle.radius)  # robot.yaml's grasp_depth
        by_finger = {f: choice.power_grasp[robot.finger_mask(f)] for f in robot.fingers}
        out["power_grasp"] = {f: [round(float(v), 6) for v in q] for f, q in by_finger.items()}
        return out
    for gravity in GRAVITY_DIRECTIONS:
        report = grip_check(
            robot, scenario.bottle, scenario.controller.finger_flow, gravity,
            torque_min=scenario.sequence.torque_min, torque_direction=scenario.sequence.torque_direction,
        )  # fmt: skip
        out[gravity] = {
            "held": report.held,
            "engaged_joints": report.engaged,
            "confirmable": report.engaged >= scenario.sequence.joints_min,
            "closing_shift_m": report.closing_shift_m,
            "carry_shift_m": report.carry_shift_m,
            "final_distance_m": report.final_distance_m,
            "fingers_touching": sorted(report.forces),
            "total_normal_force_n": sum(report.forces.values()),
        }
    out["held"] = sum(out[g]["held"] for g in GRAVITY_DIRECTIONS)
    out["confirmable"] = sum(out[g]["confirmable"] for g in GRAVITY_DIRECTIONS)
    return out


def cmd_pose(args: argparse.Namespace) -> dict[str, Any]:
    import numpy as np
    from fingerflow.robots.grasp_reach import choose_grasp_spin, solver_starts, spin_reach
    from fingerflow.robots.pinocchio_model import PinocchioRobot
    from fingerflow.scenarios.start import draw_setup

    from fingerflow.controller import FingerFlow

    scenario = _scenario(args.scenario)
    if scenario.bottle is None:
        raise SystemExit(f"fingerflow pose: scenario {args.scenario!r} has no object")
    robot = PinocchioRobot(scenario.robot)
    # the object's start places of trials the scenario's own seed does not draw: the rule is not set on
    # them; as the kind places them, not only where the scenario's own pose is held (hold_check)
    drawing = scenario.with_trials(trials=args.places, seed=args.seed)
    centres = []
    for k in range(args.places):
        placed = draw_setup(drawing, k, robot, hold_check=False).scene.bottle
        assert placed is not None  # the scenario has an object
        centres.append(np.asarray(placed.position))
    spins = sorted({0.0, *(float(s) for s in np.arange(-90.0, 90.0, args.step))})  # the scenario's own among them
    ff = FingerFlow(scenario.controller.finger_flow)
    reaches = spin_reach(robot, ff, centres, spins, solver_starts(robot, 6), scenario.controller.ik.limit_margin)
    out: dict[str, Any] = {
        "robot": robot.spec.name,
        "scenario": scenario.name,
        "places": args.places,
        "seed": args.seed,
    }
    for r in reaches:
        if r.admissible:
            out[f"spin_{r.spin_deg:+.0f}"] = {
                "cage_clearance": round(r.cage_clearance, 3),
                "reached": round(r.reached, 3),
                "conditioning": round(r.conditioning, 4),
            }
    own = next(r for r in reaches if r.spin_deg == 0.0)
    out["own_admissible"], out["own_conditioning"] = own.admissible, round(own.conditioning, 4)
    chosen = choose_grasp_spin(reaches)
    out["chosen_spin_deg"] = None if chosen is None else chosen.spin_deg
    return out


def _engine(args: argparse.Namespace, command: str) -> Any:
    from fingerflow.scenarios.engine import engine_for

    return engine_for(args.workers, args.cluster)


def cmd_study(args: argparse.Namespace) -> dict[str, Any]:
    from fingerflow.scenarios.study import run_study

    engine = _engine(args, "fingerflow study")
    out = Path(args.out) if args.out else Path("results") / f"study_{Path(args.name).stem}"
    if args.fresh:
        _start_over(out)
    cells = None if args.cells is None else [c.strip() for c in args.cells.split(",") if c.strip()]
    return run_study(args.name, out, args.trials, args.seed, progress=not args.no_progress, engine=engine, cells=cells)


def _start_over(folder: Path) -> None:
    from fingerflow.scenarios.folder import start_over

    moved = start_over(folder)
    if moved is not None:
        print(f"--fresh: moved the previous {folder} to {moved}", flush=True)


def _add_engine(p: Any) -> None:
    p.add_argument(
        "--workers",
        type=cli.workers,
        default=min(os.cpu_count() or 1, 256),
        help="parallel worker processes (default: every core)",
    )
    p.add_argument(
        "--cluster",
        default=None,
        metavar="ADDRESS",
        help="run the trials on the Dask scheduler at ADDRESS (tcp://host:8786) instead of local workers",
    )


def _add_fresh(p: Any) -> None:
    p.add_argument(
        "--fresh",
        action="store_true",
        help="move a previous run in the output folder aside (to FOLDER.replaced-TIME) and start over",
    )


def register(sub: Any, bench: Any) -> None:
    p = add_command(
        bench,
        "loop",
        "the closed loop on a fixed trial: simulated s per wall s, the tick split into physics, FF, IK, rest",
        cmd_bench_loop,
        params=False,
    )
    p.add_argument("scenario", nargs="?", default="roly_poly", help="a scenario YAML or a shipped name (roly_poly)")
    p.add_argument("--trial", type=cli.seed, help="the trial's index (default 0)")
    p.add_argument("--repeats", type=cli.count, help="timed runs after a warm-up (default 3)")
    p = add_command(
        sub, "run", "run a scenario's trials in MuJoCo (resumable) and summarise them", cmd_run, params=False
    )
    p.add_argument("scenario", help=f"a scenario YAML, or a shipped one by name: {', '.join(SCENARIO_NAMES)}")
    p.add_argument("--trials", type=cli.count, default=None, help="override the file's number of trials")
    p.add_argument("--seed", type=cli.seed, default=None)
    _add_engine(p)
    p.add_argument("--out", default=None, help="output folder (default: the file's)")
    _add_fresh(p)
    p.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    p.add_argument("--viz", action="store_true", help="stream the trials to a live meshcat viewer (prints its URL)")
    p.add_argument("--viz-rate", type=cli.positive, default=30.0, help="live frames per simulated second at most")
    p = add_command(
        sub,
        "grip",
        "the grip alone: the power grasp on the scenario's object held at x* and R_d, released, lifted, carried",
        cmd_grip,
        params=False,
    )
    p.add_argument("scenario", help="a scenario YAML, or a shipped one by name (its robot, object, Finger Flow)")
    p.add_argument(
        "--choose",
        action="store_true",
        help="the power grasp's depth rule: deepen the fingers' metacarpal flexion until n_c + margin joints engage",
    )
    p.add_argument(
        "--margin",
        type=cli.number_flag(int, 0, 20, "a whole number of joints in [0, 20]"),
        default=None,
        help="with --choose: the joints engaged beyond n_c the rule asks for (default: robots/grip.py's 2)",
    )
    p.add_argument(
        "--radius",
        type=cli.positive,
        default=None,
        help="the object with this radius [m] (x* lifted to it if lower, as in Table 3)",
    )
    p = add_command(
        sub,
        "pose",
        "the grasp pose's spin about the palm normal: the spins the cage rule admits for the scenario's object, "
        "and how the arm holds each over the object's places (the turn of the scenario's R_d it holds best)",
        cmd_pose,
        params=False,
    )
    p.add_argument("scenario", help="a scenario YAML, or a shipped one by name (its robot, object, Finger Flow)")
    p.add_argument("--places", type=cli.count, default=20, help="object places drawn, one per trial (default 20)")
    p.add_argument("--seed", type=cli.seed, default=1, help="their seed (default 1: not the scenarios' 0)")
    p.add_argument(
        "--step",
        type=cli.number_flag(float, 1.0, 45.0, "a step in [1, 45] deg"),
        default=5.0,
        help="the spins tried, every STEP deg over a half turn (default 5)",
    )
    p = add_command(
        sub, "study", "run a study of the paper (Tables 2-4): its cells on the same starts", cmd_study, params=False
    )
    p.add_argument(
        "name",
        help=f"a study file, or a shipped study by name: {', '.join(STUDY_NAMES)} (table2: PBVS, open-loop FF "
        "and FF, 294 trials; table3: bottle diameter x friction, 60; table4: hull thickness and thumb coverage, 102)",
    )
    p.add_argument("--trials", type=cli.count, default=None, help="trials per cell (default: the paper's)")
    p.add_argument("--seed", type=cli.seed, default=0)
    _add_engine(p)
    p.add_argument("--out", default=None, help="output folder (default: results/study_NAME)")
    _add_fresh(p)
    p.add_argument("--cells", default=None, help="run only these cells (comma-separated), in the file's order")
    p.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
