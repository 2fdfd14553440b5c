from __future__ import annotations

import json

import pytest

from fingerflow.cli import main


def test_robot_check_prints_the_figures_as_json(capsys: pytest.CaptureFixture[str]) -> None:
    args = ["robot", "check", "neodavid", "--configurations", "20", "--between", "1", "--seed", "3"]
    assert main([*args, "--starts", "4", "--json"]) == 0
    figures = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    for key in ("coverage_cage", "void_cage", "coverage_power", "fk_max_error_m"):
        assert isinstance(figures[key], float)
    assert figures["fk_max_error_m"] < 1e-6
    assert figures["closing_finger_gain"] == [2560.0, 2560.0, 1040.0] and figures["closing_starts"] == 4
    assert isinstance(figures["closing_passed"], bool) and 0 <= figures["closing_reached"] <= 4
    assert 0 <= figures["closing_touched_before_caged"] <= 4
    assert figures["orientation_stiffness"] == [20.0, 20.0, 20.0]
    assert figures["orientation_speed_up"] == 2.0 and figures["orientation_passed"] is True


def test_robot_bench_and_list(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["robot", "bench", "neodavid", "--steps", "50", "--calls", "20", "--repeats", "1", "--json"]) == 0
    figures = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert figures["mj_step_us_median"] > 0 and figures["pinocchio_fk_jacobian_us_median"] > 0
    assert figures["contacts"] >= 1 and figures["bottle_standing"]  # the bottle stands on the table
    assert main(["robot", "list", "--json"]) == 0
    assert "allegro_xarm7" in json.loads(capsys.readouterr().out.strip().splitlines()[-1])


def test_an_unknown_robot_is_a_clear_error(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["robot", "check", "nao"]) == 2
    assert "robot 'nao' is unknown" in capsys.readouterr().err


def test_robot_closing_adds_the_real_fingers(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["robot", "closing", "neodavid", "--starts", "2", "--seed", "3", "--json"]) == 0
    figures = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert figures["starts"] == figures["run"] == 2 and 0 <= figures["touched_before_caged"] <= 2
    assert isinstance(figures["min_finger_clearance_uncaged_m"], float)
    with pytest.raises(SystemExit):
        main(["robot", "closing", "neodavid", "--object-height", "-1"])
    assert "fingerflow robot closing: error: argument --object-height: must be" in capsys.readouterr().err


def test_robot_closing_names_a_bad_cage(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit, match=r"fingerflow robot closing: --caged-distance must be > 0 \[m\], got 0.0"):
        main(["robot", "closing", "neodavid", "--caged-distance", "0"])
    with pytest.raises(SystemExit):
        main(["robot", "closing", "neodavid", "--caged-distance", "-0.01"])
    assert "argument --caged-distance: must be" in capsys.readouterr().err
