from __future__ import annotations

import json
from pathlib import Path

import pytest

from fingerflow.cli import main


def _last_json(capsys: pytest.CaptureFixture[str]) -> dict:  # type: ignore[type-arg]
    lines = capsys.readouterr().out.strip().splitlines()
    data: dict = json.loads(lines[-1])  # type: ignore[type-arg]
    return data


def test_bench_step_json(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["bench", "step", "--repeats", "200", "--batch", "2000", "--json"]) == 0
    data = _last_json(capsys)
    for key in ("step_median_us", "step_p99_us", "flow_median_us", "batch_points_per_s"):
        assert data[key] > 0


def test_verify_json(capsys: pytest.CaptureFixture[str]) -> None:
    args = ["verify", "--configurations", "1", "--starts", "20", "--duration", "4", "--seed", "3", "--json"]
    assert main(args) == 0
    data = _last_json(capsys)
    assert data["trajectories"] == 20 and data["converged"] == 20 and data["penetrated"] == 0


def test_reach_json(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["reach", "--trials", "2", "--duration", "3", "--cage", "--json"]) == 0
    data = _last_json(capsys)
    assert data["trials"] == 2 and data["within_1cm"] == 2


def test_bad_parameter_file_is_a_clear_error(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["reach", "--params", str(tmp_path / "missing.yaml")]) == 2
    assert "missing.yaml" in capsys.readouterr().err


def test_closing_json(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["closing", "--starts", "2", "--json"]) == 0
    figures = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert figures["starts"] == 2 and figures["finger_gain"] == [80.0, 1.0, 260.0]
    assert figures["reached"] + figures["entered_before_caged"] >= 0 and isinstance(figures["passed"], bool)
    for flag, value in (("--starts", "0"), ("--object-height", "-0.2"), ("--seed", "-1"), ("--starts", "1e400")):
        with pytest.raises(SystemExit):
            main(["closing", flag, value])
        assert f"argument {flag}: must be" in capsys.readouterr().err


def test_reach_with_fingers_following_exactly(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["reach", "--trials", "1", "--duration", "1", "--finger-lag", "0", "--json"]) == 0
    assert json.loads(capsys.readouterr().out.strip().splitlines()[-1])["trials"] == 1


def test_cage_json(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["cage", "--object-height", "0.2", "--choose", "--json"]) == 0
    figures = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert not figures["own"]["passed"] and figures["chosen"]["passed"]
    assert figures["chosen"]["clearance"] >= 1.0 and len(figures["own"]["per_stage"]) == 5
    with pytest.raises(SystemExit, match="--object-height must be > 0"):
        main(["cage", "--object-height", "0"])
