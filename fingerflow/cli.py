"""The ``fingerflow`` command line. Every command that prints figures takes ``--json``:
its last stdout line is then one JSON object with those figures."""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from collections.abc import Callable, Sequence
from importlib.metadata import entry_points
from typing import Any

import numpy as np

from fingerflow._yaml import ConfigError
from fingerflow.controller import FingerFlow
from fingerflow.kinematic import FingerClearance

Command = Callable[[argparse.Namespace], dict[str, Any]]


def number_flag(kind: type, minimum: float, maximum: float, what: str) -> Callable[[str], Any]:
    def parse(text: str) -> Any:
        try:
            value = kind(text)
        except (ValueError, OverflowError):
            raise argparse.ArgumentTypeError(f"must be {what}, got {text!r}") from None
        if not (minimum <= value <= maximum):  # also rejects nan
            raise argparse.ArgumentTypeError(f"must be {what}, got {text!r}")
        return value

    parse.__name__ = what  # argparse names the type in its messages
    return parse


# Types of the command-line flags: argparse then names the flag in its one-line error.
count = number_flag(int, 1, 10**6, "a whole number in [1, 1e6]")  # counts are materialised: bounded
workers = number_flag(int, 1, 256, "a whole number of processes in [1, 256]")
seed = number_flag(int, 0, 2**63 - 1, "a whole number in [0, 2^63)")
positive = number_flag(float, 1e-12, 1e9, "a number in (0, 1e9]")
nonnegative = number_flag(float, 0.0, 1e9, "a number in [0, 1e9]")
seconds = number_flag(float, 1e-3, 3600.0, "a time in [0.001, 3600] s")
time_step = number_flag(float, 1e-6, 1.0, "a time step in [1e-6, 1] s")


def _controller(args: argparse.Namespace) -> FingerFlow:
    return FingerFlow.from_yaml(args.params) if args.params else FingerFlow.default()


def _flat(rows: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, value in rows.items():
        if isinstance(value, dict) and value:
            out.update(_flat(value, f"{prefix}{key}."))
        else:
            out[f"{prefix}{key}"] = value
    return out


def _table(figures: dict[str, Any]) -> str:
    """One line per figure; nested mappings become dotted keys (``per_solver.osqp.median_us``)."""
    rows = _flat(figures)
    width = max(len(k) for k in rows)
    lines = []
    for key, value in rows.items():
        text = f"{value:.6g}" if isinstance(value, float) else str(value)
        lines.append(f"{key:<{width}}  {text}")
    return "\n".join(lines)


def cmd_bench_step(args: argparse.Namespace) -> dict[str, Any]:
    from fingerflow.bench import bench_step

    given = {k: getattr(args, k) for k in ("repeats", "batch") if getattr(args, k) is not None}
    return bench_step(_controller(args), **given)


def cmd_verify(args: argparse.Namespace) -> dict[str, Any]:
    from fingerflow.verify import seam_jumps, sweep

    ff = _controller(args)
    started = time.perf_counter()

    def progress(done: int, total: int, converged: int, penetrated: int) -> None:
        if not args.no_progress:
            sys.stderr.write(
                f"\rverify: configuration {done}/{total}, {converged}/{done * args.starts} converged, "
                f"{penetrated} penetrations, {time.perf_counter() - started:.0f} s" + ("\n" if done == total else "")
            )
            sys.stderr.flush()

    report = sweep(
        ff,
        configurations=args.configurations,
        starts=args.starts,
        seed=args.seed,
        dt=args.dt,
        duration=args.duration,
        progress=progress,
    ).as_dict()
    failures = list(report.pop("failures"))  # type: ignore[call-overload]
    for failure in failures:
        print("failure:", json.dumps(failure))
    report["failures_listed"] = len(failures)
    seams = seam_jumps(ff, ff.params.hand_cage, 20000, np.random.default_rng(args.seed), step=1e-10)
    report.update({f"seam_{name}_rel": value for name, value in seams.items()})
    return report


def cmd_reach(args: argparse.Namespace) -> dict[str, Any]:
    from fingerflow.kinematic import random_rotation, reach

    ff = _controller(args)
    rng = np.random.default_rng(args.seed)
    distances, angles, fingers = [], [], []
    for _ in range(args.trials):
        while True:
            start = ff.attractor + rng.uniform(-0.35, 0.35, 3)
            if not ff.hull(ff.params.hand_cage).contains(start[None])[0]:
                break
        out = reach(
            ff,
            start,
            random_rotation(rng),
            duration=args.duration,
            close_fingers=not args.cage,
            finger_time_constant=args.finger_lag,
        )
        distances.append(out.position_error_m)
        angles.append(out.rotation_error_deg)
        fingers.append(out.finger_error_rad)
    d = np.array(distances)
    return {
        "trials": args.trials,
        "fingers": "cage" if args.cage else f"closing, lag {args.finger_lag} s",
        "within_1cm": int((d <= 0.01).sum()),
        "median_distance_m": float(np.median(d)),
        "max_distance_m": float(d.max()),
        "max_rotation_error_deg": float(max(angles)),
        "max_finger_to_power_grasp_rad": float(max(fingers)),
    }


def cmd_closing(args: argparse.Namespace) -> dict[str, Any]:
    return closing_command(_controller(args), args, "fingerflow closing")


def closing_command(
    ff: FingerFlow,
    args: argparse.Namespace,
    command: str,
    finger_clearance: Callable[[float], FingerClearance] | None = None,
) -> dict[str, Any]:
    """The closing rule's check (or ``--choose``) of ``ff`` with the arguments of
    :func:`closing_arguments`; ``finger_clearance(half_length)`` gives a robot's real fingers
    (``fingerflow robot closing``)."""
    from fingerflow.cage import cylinder_half_length
    from fingerflow.closing import choose_finger_gain, closing_check, closing_starts

    if args.caged_distance is not None and not args.caged_distance > 0.0:
        raise SystemExit(f"{command}: --caged-distance must be > 0 [m], got {args.caged_distance}")
    half_length = cylinder_half_length(args.object_height, ff.params.object_radius)
    clearance = None if finger_clearance is None else finger_clearance(half_length)
    starts = closing_starts(ff, args.starts, args.seed)
    options: dict[str, Any] = {
        "half_length": half_length,
        "finger_clearance": clearance,
        "caged_distance": args.caged_distance,
    }
    if not args.choose:
        report = closing_check(ff, starts, args.seed, **options)
        return closing_figures(report)
    try:
        gain, reports = choose_finger_gain(ff, starts, args.seed, **options)
    except ValueError as error:
        raise SystemExit(f"{command}: {error}") from error
    out: dict[str, Any] = {"chosen_finger_gain": [float(g) for g in gain]}
    for report in reports:
        key = "x".join(f"{g:g}" for g in report.finger_gain)
        out[key] = closing_figures(report)
    return out


def closing_arguments(p: argparse.ArgumentParser) -> None:
    """The arguments of the closing rule's commands."""
    p.add_argument("--starts", type=count, default=100, help="starts of the verify sweep")
    p.add_argument("--seed", type=seed, default=0)
    p.add_argument("--choose", action="store_true", help="try the paper's Q_f, then larger gains")
    p.add_argument(
        "--object-height",
        type=nonnegative,
        default=0.0,
        help="a cylinder's height h [m]: check its axis, not its centre",
    )
    p.add_argument(
        "--caged-distance",
        type=nonnegative,
        default=None,
        help="how near x* the object counts as caged [m] (default r_o)",
    )


def cmd_cage(args: argparse.Namespace) -> dict[str, Any]:
    from fingerflow.cage import cage_fit, choose_desired_rotation, cylinder_half_length
    from fingerflow.orientation import rotation_vector

    if not args.object_height > 0.0:
        raise SystemExit(f"fingerflow cage: --object-height must be > 0 [m], got {args.object_height}")
    ff = _controller(args)
    half_length = cylinder_half_length(args.object_height, ff.params.object_radius)
    own = cage_fit(ff, ff.params.desired_rotation, half_length)
    out: dict[str, Any] = {"half_length_m": half_length, "own": cage_figures(own)}
    if args.choose:
        rotation, fit = choose_desired_rotation(ff, half_length)
        vector = rotation_vector(rotation)
        angle = float(np.linalg.norm(vector))
        out["chosen"] = {
            **cage_figures(fit),
            "desired_rotation": {
                "axis": (vector / angle).tolist() if angle > 0 else [1.0, 0.0, 0.0],
                "angle_deg": float(np.degrees(angle)),
            },
        }
    return out


def cage_figures(fit: Any) -> dict[str, Any]:
    """A :class:`~fingerflow.cage.CageFit` as printed figures."""
    return {
        "spin_deg": float(fit.spin_deg),
        "clearance": fit.clearance,
        "per_stage": list(fit.per_stage),
        "passed": fit.passed,
    }


def closing_figures(report: Any) -> dict[str, Any]:
    """A :class:`~fingerflow.closing.ClosingReport` as printed figures."""
    return {
        "finger_gain": list(report.finger_gain),
        "starts": report.starts,
        "run": report.run,
        "reached": report.reached,
        "entered_before_caged": report.entered,
        "min_gamma_uncaged": report.min_gamma_uncaged,
        "touched_before_caged": report.touched,
        "open_hand_touched": report.open_touched,
        "min_finger_clearance_uncaged_m": (
            report.min_finger_clearance_uncaged_m if np.isfinite(report.min_finger_clearance_uncaged_m) else None
        ),
        "failed_start": report.failed_start,
        "passed": report.passed,
    }


def add_command(parent: Any, name: str, help_text: str, func: Command, params: bool = True) -> argparse.ArgumentParser:
    """Add a subcommand that prints figures: it gets ``--json`` (and ``--params``)."""
    p: argparse.ArgumentParser = parent.add_parser(name, help=help_text, description=help_text)
    p.add_argument("--json", action="store_true", help="end with one JSON line of the figures")
    p.add_argument("--debug", action="store_true", default=argparse.SUPPRESS, help="show the traceback of a failure")
    if params:
        p.add_argument("--params", help="Finger Flow parameter YAML (default: the paper's)")
    p.set_defaults(func=func)
    return p


def _plugins(sub: Any, bench: Any) -> None:
    """Commands of the stack's other packages, registered under the entry-point group
    ``fingerflow.commands`` as ``register(commands, bench)`` (top-level subcommands and the
    ``bench`` group), so the method itself imports none of them."""
    for entry in entry_points(group="fingerflow.commands"):
        try:
            register = entry.load()
        except ImportError as error:  # that package's dependencies are not installed
            sub.add_parser(entry.name, help=f"unavailable: {error}")
            continue
        register(sub, bench)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="fingerflow", description=__doc__)
    parser.add_argument("--debug", action="store_true", help="show the traceback of a failure")
    sub = parser.add_subparsers(dest="command", required=True)

    def add(name: str, help_text: str, func: Command, parent: Any = sub) -> argparse.ArgumentParser:
        return add_command(parent, name, help_text, func)

    bench = sub.add_parser("bench", help="timing benchmarks").add_subparsers(dest="bench", required=True)
    p = add("step", "time ff.step, ff.object_flow and the batch flow", cmd_bench_step, bench)
    p.add_argument("--repeats", type=count, help="timed calls of ff.step (default 5000)")
    p.add_argument("--batch", type=count, help="points of the batch flow (default 200000)")

    p = add("verify", "O1/O2 sweep: integrate the flow from random starts (Theorems 1-2)", cmd_verify)
    p.add_argument("--configurations", type=count, default=20)
    p.add_argument("--starts", type=count, default=2000)
    p.add_argument("--seed", type=seed, default=None)
    p.add_argument("--dt", type=time_step, default=2e-3)
    p.add_argument("--no-progress", action="store_true", help="no progress line on stderr")
    p.add_argument("--duration", type=seconds, default=10.0)

    p = add("reach", "kinematic closed loop: a free-flying hand grasps a stationary object", cmd_reach)
    p.add_argument("--trials", type=count, default=20)
    p.add_argument("--seed", type=seed, default=0)
    p.add_argument("--duration", type=seconds, default=5.0)
    p.add_argument("--finger-lag", type=nonnegative, default=0.05, help="finger time constant [s] (0: exact)")
    p.add_argument("--cage", action="store_true", help="hold the fingers in the hand cage")

    p = add("closing", "the paper's rule for Q_f: the object is caged before the fingers close", cmd_closing)
    closing_arguments(p)

    p = add(
        "cage", "the grasp pose's rule: a cylinder held at x* with R_d fits the cage at every closing stage", cmd_cage
    )
    p.add_argument(
        "--object-height", type=nonnegative, required=True, help="the cylinder's height h [m] (its radius is r_o)"
    )
    p.add_argument("--choose", action="store_true", help="if R_d fails, the spin about x3 with the largest clearance")
    _plugins(sub, bench)
    return parser


def _one_line(error: BaseException) -> str:
    """A failure as one line: an OS error names its file and cause, anything else its text."""
    if isinstance(error, OSError) and error.filename is not None:
        text = f"{error.filename}: {error.strerror or error}"
    else:
        text = str(error) or type(error).__name__
    return " ".join(text.split())


def main(argv: Sequence[str] | None = None) -> int:
    """Run one command; a failure is one line on stderr (exit 2 for bad input or an OS
    error, 1 for an internal error), with the traceback only under ``--debug`` (or the
    environment variable ``FINGERFLOW_DEBUG=1``)."""
    args = build_parser().parse_args(argv)
    debug = bool(getattr(args, "debug", False)) or os.environ.get("FINGERFLOW_DEBUG", "") not in ("", "0")
    if not hasattr(args, "func"):
        print(f"fingerflow: error: command {args.command!r} is unavailable (see fingerflow --help)", file=sys.stderr)
        return 2
    try:
        figures = args.func(args)
    except KeyboardInterrupt:
        print("fingerflow: interrupted (finished trials are saved; rerun to resume)", file=sys.stderr)
        return 130
    except (ConfigError, ValueError, OSError) as error:
        if debug:
            raise
        print(f"fingerflow: error: {_one_line(error)}", file=sys.stderr)
        return 2
    except Exception as error:
        if debug:
            raise
        print(
            f"fingerflow: internal error: {type(error).__name__}: {_one_line(error)} (rerun with --debug for the "
            "traceback, and please report it)",
            file=sys.stderr,
        )
        return 1
    print(_table(figures))
    if args.json:
        print(json.dumps(figures))
    return 0


if __name__ == "__main__":
    sys.exit(main())
