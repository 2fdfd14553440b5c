"""Reference trials for the trial loop's refactorings: rows and trajectory digests of a few
short trials of every kind, controller and carrier, written by the code of their day
(``python -m tests.scenarios.golden`` rewrites ``data/golden.json``; do that only when a
change is meant to alter the outcomes, and say so)."""

from __future__ import annotations

import json
import sys
import tempfile
from pathlib import Path
from typing import Any

import numpy as np
from fingerflow.scenarios.spec import scenario_from_dict
from fingerflow.scenarios.trial import run_trial

from fingerflow._yaml import deep_merge

FILE = Path(__file__).resolve().parent / "data" / "golden.json"
CASES: dict[str, dict[str, Any]] = {
    "tabletop": {"kind": "tabletop"},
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


def trials(name: str) -> tuple[int, ...]:
    return (0,) if name.startswith("long_") else TRIALS


def digest(arrays: Any) -> dict[str, list[float]]:
    """Per saved array: its sum, sum of squares, first and last rows (flattened)."""
    out: dict[str, list[float]] = {}
    for key in ("t", "q", "object", "hand", "x", "twist", "closing"):
        a = np.asarray(arrays[key], dtype=float)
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
            return {"row": json.loads(json.dumps(row)), "digest": digest(saved)}


def main() -> int:
    FILE.parent.mkdir(parents=True, exist_ok=True)
    out = {f"{name}/{trial}": run_case(name, trial) for name in CASES for trial in trials(name)}
    FILE.write_text(json.dumps(out, indent=1, sort_keys=True) + "\n")
    print(f"wrote {FILE} ({len(out)} trials)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
