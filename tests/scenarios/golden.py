"""Reference trials for the trial loop's refactorings: rows and trajectory digests of a few
short trials of every kind, controller and carrier, written by the code of their day
(``python -m tests.scenarios.golden`` rewrites ``data/golden.json``; do that only when a
change is meant to alter the outcomes, and say so).

A trial with contacts is chaotic: rounding that differs between machines (another CPU's
numba code and BLAS kernels, another numpy) grows into other rows within seconds (an 8 s
trial's joints moved by O(1) between two machines, the same code and pins). So the file
also holds each trial's first ``EARLY`` seconds (before any contact), which every machine
must reproduce to ``EARLY_TOLERANCE``, and the fingerprint of the machine that wrote it, on
which alone the whole rows are compared (to 1e-12)."""

from __future__ import annotations

import json
import platform
import sys
import tempfile
from importlib.metadata import version
from pathlib import Path
from typing import Any

import numpy as np
from fingerflow.scenarios.spec import SHIPPED, scenario_from_dict
from fingerflow.scenarios.trial import run_trial

from fingerflow._yaml import deep_merge, load_mapping

FILE = Path(__file__).resolve().parent / "data" / "golden.json"
CASES: dict[str, dict[str, Any]] = {
    # the shipped tabletop's controller (its grasp pose): the robot's own, the roly-poly's, is held
    # nowhere on the table
    "tabletop": {"kind": "tabletop", "controller": load_mapping(SHIPPED["tabletop"])["controller"]},
    "swinging_bottle": {"kind": "swinging_bottle"},
    "handover": {"kind": "handover"},
    "handover_adversarial": {"kind": "handover", "setup": {"mode": "adversarial"}},
    "roly_poly": {"kind": "roly_poly"},
    "roly_poly_pbvs": {"kind": "roly_poly", "controller": {"kind": "pbvs"}},
    "roly_poly_open_loop": {"kind": "roly_poly", "controller": {"kind": "open_loop_ff"}},
    "roly_poly_floating": {"kind": "roly_poly", "robot": {"name": "neodavid", "mount": "floating"}},
    # long enough to grasp, pour or carry, and (handover) release
    "long_floating": {"kind": "roly_poly", "duration": 8.0, "robot": {"name": "neodavid", "mount": "floating"}},
    "long_arm": {"kind": "roly_poly", "duration": 8.0},
    "long_handover": {"kind": "handover", "duration": 8.0},
}
# the roly-poly's 6 cm cylinder rests on the palm with its centre at 3 cm (as roly_poly.yaml)
ROLY_POLY = {"controller": {"finger_flow": {"attractor": [0.0, 0.0, 0.03]}}}
DURATION = 2.0
TRIALS = (0, 1)
EARLY = 0.3  # [s]: the start of every trial, before any contact
EARLY_TOLERANCE = 1e-9  # relative, on any machine


def fingerprint() -> dict[str, str]:
    """What the rounding of a trial depends on: the CPU and the numerical libraries."""
    cpu = platform.processor()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return {"cpu": cpu, "machine": platform.machine()} | {
        name: version(name) for name in ("numpy", "numba", "mujoco", "pin", "daqp")
    }


def trials(name: str) -> tuple[int, ...]:
    return (0,) if name.startswith("long_") else TRIALS


def digest(arrays: Any, until: float | None = None) -> dict[str, list[float]]:
    """Per saved array (its samples up to ``until`` [s] if given): its sum, sum of squares,
    first and last rows (flattened)."""
    out: dict[str, list[float]] = {}
    keep = slice(None) if until is None else np.asarray(arrays["t"]) <= until + 1e-9
    for key in ("t", "q", "object", "hand", "x", "twist", "closing"):
        a = np.asarray(arrays[key], dtype=float)[keep]
        out[key] = [float(a.sum()), float((a * a).sum()), *a[0].ravel().tolist(), *a[-1].ravel().tolist()]
    return out


def run_case(name: str, trial: int) -> dict[str, Any]:
    data = {"duration": DURATION, "seed": 3, **CASES[name]}
    if data["kind"] == "roly_poly":
        data = deep_merge(data, ROLY_POLY)
    with tempfile.TemporaryDirectory() as folder:
        scenario = scenario_from_dict(data, Path(folder), name)
        row = dict(run_trial(scenario, trial, Path(folder)))
        row.pop("wall_s")
        with np.load(Path(folder) / f"trial_{trial:05d}.npz") as saved:
            return {"row": json.loads(json.dumps(row)), "digest": digest(saved), "early": digest(saved, EARLY)}


def main() -> int:
    FILE.parent.mkdir(parents=True, exist_ok=True)
    out = {f"{name}/{trial}": run_case(name, trial) for name in CASES for trial in trials(name)}
    FILE.write_text(json.dumps({"machine": fingerprint(), "trials": out}, indent=1, sort_keys=True) + "\n")
    print(f"wrote {FILE} ({len(out)} trials)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
