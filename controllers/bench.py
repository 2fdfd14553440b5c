"""``fingerflow bench ik``: the full control step (Finger Flow step + Pinocchio Jacobian +
IK solve) for each QP solver, and pink's ``solve_ik`` on the same model, frame and twist
targets, all in one run (this machine is noisy: compare within a run).

The states are drawn once: arm configurations uniform within the limits (kept 10 % of the
range away from them), objects uniform in a 0.3 m ball around ``x*`` outside the hull with
a random orientation, fingers in the hand cage. Each figure is a median (and p99) over all
calls of all repeats, in microseconds. Each loop runs on its own, one after the other; the
control step and pink are also timed interleaved, state by state, which evens out the
machine's drift but lets each evict the other's caches (both get slower).
"""

from __future__ import annotations

import dataclasses
import time
from typing import Any

import numpy as np
import pinocchio as pin
from fingerflow.controllers.ik import DifferentialIK
from fingerflow.controllers.params import IKParams
from fingerflow.controllers.qp import SOLVERS
from fingerflow.robots.load import load_spec
from fingerflow.robots.pinocchio_model import PinocchioRobot

from fingerflow.controller import FingerFlow
from fingerflow.kinematic import random_rotation


def _states(ff: FingerFlow, ik: DifferentialIK, n: int, rng: np.random.Generator) -> list[tuple[Any, ...]]:
    span = ik.arm.upper - ik.arm.lower
    cage = ff.params.hand_cage
    hull = ff.hull(cage)
    states: list[tuple[Any, ...]] = []
    while len(states) < n:
        x = ff.attractor + rng.uniform(-0.3, 0.3, 3)
        if np.linalg.norm(x - ff.attractor) > 0.3 or hull.contains(x[None])[0]:
            continue
        q = rng.uniform(ik.arm.lower + 0.1 * span, ik.arm.upper - 0.1 * span)
        states.append((q, x, random_rotation(rng), cage))
    return states


def bench_ik(robot_name: str = "neodavid", calls: int = 1000, repeats: int = 3, seed: int = 0) -> dict[str, Any]:
    import pink

    spec = load_spec(robot_name)
    robot = PinocchioRobot(spec)
    ff = FingerFlow(spec.finger_flow)
    base = IKParams.default()
    states = _states(ff, DifferentialIK(robot, base), calls, np.random.default_rng(seed))
    twists = [ff.step(x, r, f).hand_twist for _, x, r, f in states]
    # pink on the same arm model, frame and twist targets (pose advanced by the twist over dt)
    default_ik = DifferentialIK(robot, base)
    model, data = default_ik.arm.model, default_ik.arm.model.createData()
    frame = spec.frames["hand"]
    task = pink.FrameTask(frame, position_cost=1.0, orientation_cost=base.orientation_weight)
    pink_inputs = []
    for (q, _x, _r, _f), twist in zip(states, twists, strict=True):
        q_pin = default_ik.arm.model_configuration(q)
        configuration = pink.Configuration(model, data, q_pin)
        target = configuration.get_transform_frame_to_world(frame) * pin.exp6(pin.Motion(twist / default_ik.rate_hz))
        pink_inputs.append((q_pin, target))

    def control_loop(ik: DifferentialIK) -> tuple[list[float], float]:
        times, worst = [], 0.0
        for _ in range(repeats):
            for q, x, r, f in states:
                start = time.perf_counter()
                out = ff.step(x, r, f)
                res = ik.solve(q, out.hand_twist)
                times.append(time.perf_counter() - start)
                if res.mode in ("exact", "limited"):
                    worst = max(worst, res.translation_error)
        return times, worst

    def pink_solve(q_pin: Any, target: Any) -> float:
        configuration = pink.Configuration(model, data, q_pin)
        task.set_target(target)
        start = time.perf_counter()
        pink.solve_ik(configuration, [task], 1.0 / default_ik.rate_hz, solver="daqp", damping=base.damping)
        return time.perf_counter() - start

    control_loop(default_ik)  # warm up: caches, branch predictors, the CPU's clock
    default_ik.counts.clear()
    # each in its own loop, one after the other
    per_solver: dict[str, dict[str, Any]] = {}
    for name in SOLVERS:
        ik = default_ik if name == base.solver else DifferentialIK(robot, dataclasses.replace(base, solver=name))
        times, worst = control_loop(ik)
        per_solver[name] = {
            "median_us": float(np.median(times) * 1e6),
            "p99_us": float(np.percentile(times, 99) * 1e6),
            "modes": dict(ik.counts),
            "max_exact_translation_error": worst,
        }
    pink_times = [pink_solve(q_pin, target) for _ in range(repeats) for q_pin, target in pink_inputs]
    ff_only = []
    for _ in range(repeats):
        for _q, x, r, f in states:
            start = time.perf_counter()
            ff.step(x, r, f)
            ff_only.append(time.perf_counter() - start)
    # and interleaved state by state, so the machine's noise (and the caches) treat both alike
    mixed_control, mixed_pink = [], []
    for _ in range(repeats):
        for (q, x, r, f), (q_pin, target) in zip(states, pink_inputs, strict=True):
            start = time.perf_counter()
            default_ik.solve(q, ff.step(x, r, f).hand_twist)
            mixed_control.append(time.perf_counter() - start)
            mixed_pink.append(pink_solve(q_pin, target))
    default = per_solver[base.solver]["median_us"]
    pink_median = float(np.median(pink_times) * 1e6)
    return {
        "robot": spec.name,
        "active_joints": default_ik.n,
        "calls": calls * repeats,
        "default_solver": base.solver,
        "control_step_median_us": default,
        "control_step_p99_us": per_solver[base.solver]["p99_us"],
        "ff_step_median_us": float(np.median(ff_only) * 1e6),
        "pink_solve_ik_median_us": pink_median,
        "pink_over_control_step": pink_median / default,
        "ik_alone_median_us": default - float(np.median(ff_only) * 1e6),
        "interleaved_control_step_median_us": float(np.median(mixed_control) * 1e6),
        "interleaved_pink_solve_ik_median_us": float(np.median(mixed_pink) * 1e6),
        "interleaved_pink_over_control_step": float(np.median(mixed_pink) / np.median(mixed_control)),
        "per_solver": per_solver,
    }
