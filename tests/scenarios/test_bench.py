from __future__ import annotations

from pathlib import Path

from fingerflow.scenarios.bench import bench_loop
from fingerflow.scenarios.spec import scenario_from_dict


def test_the_loop_benchmark_splits_the_tick(tmp_path: Path) -> None:
    scenario = scenario_from_dict({"kind": "roly_poly", "duration": 0.3, "seed": 3}, tmp_path, "short")
    figures = bench_loop(scenario, trial=0, repeats=1)
    assert figures["simulated_s"] > 0.29 and figures["simulated_per_wall_s"] > 0.0
    parts = [figures[k] for k in ("physics_us", "finger_flow_us", "ik_us", "rest_us")]
    assert all(p > 0.0 for p in parts)
    assert abs(sum(parts) - figures["tick_us"]) < 1e-6 * figures["tick_us"]
