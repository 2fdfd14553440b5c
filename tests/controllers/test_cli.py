from __future__ import annotations

import json

import pytest

from fingerflow.cli import main


def test_bench_ik_prints_its_figures_as_json(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["bench", "ik", "--calls", "30", "--repeats", "1", "--json"]) == 0
    figures = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert figures["control_step_median_us"] > 0 and figures["pink_solve_ik_median_us"] > 0
    ratio = figures["interleaved_pink_solve_ik_median_us"] / figures["interleaved_control_step_median_us"]
    assert figures["interleaved_pink_over_control_step"] == pytest.approx(ratio)
    assert {"active_set", "daqp", "osqp", "qpsolvers:quadprog"} <= set(figures["per_solver"])
    assert figures["per_solver"]["daqp"]["max_exact_translation_error"] < 1e-6
    assert figures["per_solver"]["active_set"]["max_exact_translation_error"] < 1e-9
