"""Running a scenario: parallel = serial, a killed run resumes with every trial once."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pytest
import yaml
from fingerflow.scenarios.results import ResultsFile
from fingerflow.scenarios.run import run_scenario
from fingerflow.scenarios.spec import SHIPPED, load_scenario

from fingerflow.cli import main

SHORT = {"duration": 0.4}


def _scenario_file(tmp_path: Path, kind: str = "roly_poly", **changes: object) -> Path:
    data = yaml.safe_load(SHIPPED[kind].read_text())
    data.update(SHORT, **changes)
    path = tmp_path / f"{kind}.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def _rows(folder: Path) -> list[dict[str, object]]:
    rows = ResultsFile(folder / "results.jsonl").rows()
    for row in rows:
        row.pop("wall_s")
    return rows


def _kill_when(argv: list[str], results: Path, rows: int) -> None:
    """Run ``fingerflow ARGV`` in a process group and SIGKILL it once ``results`` holds ``rows``."""
    command = [sys.executable, "-m", "fingerflow.cli", *argv]
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    deadline = time.monotonic() + 180
    while time.monotonic() < deadline and (not results.exists() or results.read_text().count("\n") < rows):
        time.sleep(0.05)
    os.killpg(process.pid, signal.SIGKILL)
    process.wait()


def test_every_shipped_scenario_loads() -> None:
    for kind, path in SHIPPED.items():
        assert load_scenario(path).kind == kind


def test_parallel_workers_give_the_same_rows_as_one(tmp_path: Path) -> None:
    scenario = load_scenario(_scenario_file(tmp_path))
    one = scenario.with_trials(trials=4, output=tmp_path / "one")
    two = scenario.with_trials(trials=4, output=tmp_path / "two")
    run_scenario(one, workers=1, progress=False)
    run_scenario(two, workers=2, progress=False)
    assert _rows(tmp_path / "one") == _rows(tmp_path / "two")
    assert [r["trial"] for r in _rows(tmp_path / "one")] == [0, 1, 2, 3]


def test_a_worker_killed_mid_run_loses_no_trial(tmp_path: Path) -> None:
    """A pool worker SIGKILLed while the run goes on (out of memory, a native crash): its
    trials go to a fresh pool and the rows are those of one worker."""
    import multiprocessing
    import threading

    scenario = load_scenario(_scenario_file(tmp_path))
    serial = scenario.with_trials(trials=6, output=tmp_path / "serial")
    pooled = scenario.with_trials(trials=6, output=tmp_path / "pooled")
    run_scenario(serial, workers=1, progress=False)
    killed: list[int] = []

    def kill_one() -> None:
        results = tmp_path / "pooled" / "results.jsonl"
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and not (results.exists() and results.read_text().count("\n") >= 1):
            time.sleep(0.02)
        workers = multiprocessing.active_children()
        if workers:
            os.kill(workers[0].pid, signal.SIGKILL)  # type: ignore[arg-type]
            killed.append(1)

    killer = threading.Thread(target=kill_one)
    killer.start()
    run_scenario(pooled, workers=2, progress=False)
    killer.join()
    assert killed and _rows(tmp_path / "pooled") == _rows(tmp_path / "serial")


def test_a_killed_run_resumes_with_every_trial_once(tmp_path: Path) -> None:
    path = _scenario_file(tmp_path, output=str(tmp_path / "killed"))
    results = tmp_path / "killed" / "results.jsonl"
    _kill_when(["run", str(path), "--trials", "6", "--no-progress"], results, 2)
    before = results.read_text().count("\n")
    assert 2 <= before < 6
    assert main(["run", str(path), "--trials", "6", "--no-progress"]) == 0
    rows = _rows(tmp_path / "killed")
    assert [r["trial"] for r in rows] == list(range(6))
    fresh = load_scenario(path).with_trials(trials=6, output=tmp_path / "fresh")
    run_scenario(fresh, progress=False)
    assert rows == _rows(tmp_path / "fresh")


def test_run_prints_the_summary_as_json(tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    path = _scenario_file(tmp_path, "tabletop", output=str(tmp_path / "out"))
    assert main(["run", str(path), "--trials", "2", "--json", "--no-progress"]) == 0
    summary = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    for key in ("trials", "successes", "success_rate", "ci95", "by_side", "failures", "realtime_factor"):
        assert key in summary
    assert summary["trials"] == 2 and (tmp_path / "out" / "summary.json").exists()
    assert (tmp_path / "out" / "outcomes.png").stat().st_size > 1000
    assert (tmp_path / "out" / "distance.png").stat().st_size > 1000


def test_a_bad_scenario_fails_before_any_trial(tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    path = _scenario_file(tmp_path, object={"mass": -1.0}, output=str(tmp_path / "bad"))
    assert main(["run", str(path)]) == 2
    assert "object.mass" in capsys.readouterr().err
    assert not (tmp_path / "bad").exists()


def test_an_object_out_of_reach_fails_before_any_trial(tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    path = _scenario_file(tmp_path, setup={"start_distance": [3.0, 4.0]}, output=str(tmp_path / "far"))
    assert main(["run", str(path)]) == 2
    assert "found no start within the arm's reach" in capsys.readouterr().err
    assert not (tmp_path / "far" / "results.jsonl").exists() or not (tmp_path / "far" / "results.jsonl").read_text()


def test_grip_command_reports_every_gravity_direction(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["grip", "roly_poly", "--json"]) == 0
    figures = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert figures["robot"] == "neodavid" and 0 <= figures["held"] <= 4
    assert all(figures[g]["total_normal_force_n"] > 0 for g in ("axial", "out_of_palm", "into_palm", "across"))
    directions = ("axial", "out_of_palm", "into_palm", "across")
    assert figures["confirmable"] == sum(figures[g]["engaged_joints"] >= 6 for g in directions)


def test_grip_choose_reports_the_depth_rule_and_its_power_grasp(capsys: pytest.CaptureFixture[str]) -> None:
    """On a 7 cm roly-poly the robot's own grasp already engages n_c + 2: depth 0, as the
    robot's grasp_depth table says for that radius."""
    assert main(["grip", "roly_poly", "--choose", "--radius", "0.035", "--json"]) == 0
    figures = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert figures["object_radius_m"] == 0.035 and figures["depth_0.0"]["engaged_joints"] >= 8
    assert figures["chosen_depth_rad"] == figures["robot_depth_rad"] == 0.0 and figures["margin_joints"] == 2
    assert figures["power_grasp"]["index"] == [0.0, 1.0, 1.0, 0.8] and next(iter(figures["power_grasp"])) == "thumb"


def test_grip_choose_margin_trades_the_confirmation_against_the_hulls_coverage(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """A margin of n_c (0.13.0's rule) deepens the 6 cm roly-poly's grasp one step past the
    table's pick, and that step takes more of the closed hand out of the hull."""
    assert main(["grip", "roly_poly", "--choose", "--margin", "6", "--json"]) == 0
    figures = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert figures["chosen_depth_rad"] == pytest.approx(0.1) and figures["robot_depth_rad"] == 0.0
    shallow, deep = figures["depth_0.0"], figures["depth_0.1"]
    assert shallow["engaged_joints"] < 12 <= deep["engaged_joints"]
    assert deep["hull_coverage_closed"] < shallow["hull_coverage_closed"] - 0.03


def test_pose_reports_the_spins_the_cage_admits_and_the_arms_pick(capsys: pytest.CaptureFixture[str]) -> None:
    """The roly-poly stands at one place, where the rule keeps the robot's own spin (40°)."""
    assert main(["pose", "roly_poly", "--places", "1", "--step", "15", "--json"]) == 0
    figures = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert figures["scenario"] == "roly_poly" and figures["places"] == 1 and figures["seed"] == 1
    assert figures["own_admissible"] and figures["chosen_spin_deg"] == 0.0 and "spin_-90" not in figures
    assert figures["own_conditioning"] == figures["spin_+0"]["conditioning"] > 0.1
    assert all(v["cage_clearance"] >= 1.0 for k, v in figures.items() if k.startswith("spin_"))


def test_pose_weighs_the_spins_over_the_places_the_kind_puts_the_object(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The places are the kind's, not only those the scenario's own pose is held at (which the
    trials' draw keeps): a tabletop with the robot's pose, held nowhere over the table, still
    gets its spins weighed, the own one reaching no place."""
    data = yaml.safe_load(SHIPPED["tabletop"].read_text())
    del data["controller"]  # the robot's grasp pose, the roly-poly's
    path = tmp_path / "tabletop.yaml"
    path.write_text(yaml.safe_dump(data))
    assert main(["pose", str(path), "--places", "2", "--step", "45", "--json"]) == 0
    figures = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert figures["places"] == 2 and figures["spin_+0"]["reached"] == 0.0


def test_a_folder_holding_another_run_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Issue 16, item 1: another scenario, seed or controller into the same --out never
    resumes from the other run's rows; more trials of the same run do."""
    out = tmp_path / "out"
    roly = _scenario_file(tmp_path, "roly_poly", trials=1)
    assert main(["run", str(roly), "--out", str(out), "--workers", "1", "--no-progress"]) == 0
    before = (out / "results.jsonl").read_bytes()
    tabletop = _scenario_file(tmp_path, "tabletop", trials=1)
    for args in ([str(tabletop)], [str(roly), "--seed", "5"]):
        assert main(["run", *args, "--out", str(out), "--workers", "1", "--no-progress"]) == 2
        assert "holds a run of" in capsys.readouterr().err
    assert (out / "results.jsonl").read_bytes() == before
    assert json.loads((out / "run.json").read_text())["scenario"] == "roly_poly"
    assert main(["run", str(roly), "--out", str(out), "--trials", "2", "--workers", "1", "--no-progress"]) == 0
    assert ResultsFile(out / "results.jsonl").done == {0, 1}


def test_a_study_killed_and_corrupted_resumes_with_every_trial_once(tmp_path: Path) -> None:
    """Issue 16: a SIGKILL during a study and a corrupted results line end with every
    finished trial present and none duplicated."""
    study = tmp_path / "mini.yaml"
    study.write_text(
        yaml.safe_dump(
            {
                "title": "a two-cell study",
                "scenario": "roly_poly",
                "trials": 4,
                "overrides": SHORT,
                "cells": {"shipped": {}, "perfect": {"overrides": {"tracker": {"perfect": True}}}},
            },
            sort_keys=False,  # the cells run in the file's order
        )
    )
    out = tmp_path / "study"
    second = out / "perfect" / "results.jsonl"
    _kill_when(["study", str(study), "--out", str(out), "--workers", "1", "--no-progress"], second, 1)
    first = out / "shipped" / "results.jsonl"
    lines = first.read_text().splitlines(keepends=True)
    assert len(lines) == 4 and 1 <= second.read_text().count("\n") < 4
    first.write_text(lines[0] + "garbage that is no row\n" + "".join(lines[1:]))
    assert main(["study", str(study), "--out", str(out), "--workers", "1", "--no-progress"]) == 0
    for cell in ("shipped", "perfect"):
        trials = [json.loads(line)["trial"] for line in (out / cell / "results.jsonl").read_text().splitlines()]
        assert sorted(trials) == [0, 1, 2, 3]
    assert (out / "shipped" / "results.rejected.jsonl").read_text() == "garbage that is no row\n"
    assert main(["study", str(study), "--out", str(out), "--workers", "2", "--no-progress"]) == 0  # nothing reruns
    assert [r["trial"] for r in _rows(out / "perfect")] == [0, 1, 2, 3]


def test_run_says_where_its_results_are(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = _scenario_file(tmp_path, output=str(tmp_path / "here"))
    assert main(["run", str(path), "--trials", "1", "--no-progress", "--json"]) == 0
    out = capsys.readouterr().out
    assert json.loads(out.strip().splitlines()[-1])["output"] == str(tmp_path / "here")
    assert any(line.startswith("output") and str(tmp_path / "here") in line for line in out.splitlines())


def test_user_errors_are_one_line_naming_the_cause(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Issue 16's list of raw tracebacks: each is now one line on stderr, exit 2."""
    utf16 = tmp_path / "utf16.yaml"
    utf16.write_bytes("kind: roly_poly\n".encode("utf-16"))
    twice = tmp_path / "twice.yaml"
    twice.write_text("kind: roly_poly\ntrials: 2\ntrials: 3\n")
    cases = [
        (["run", str(utf16)], "utf16.yaml: not a UTF-8 text file"),
        (["run", str(twice)], "key 'trials' given twice"),
        (["run", str(tmp_path)], "is a folder, not a YAML file"),
        (["run", "roly-poly"], "no such file, nor a shipped scenario (shipped: tabletop, swinging_bottle"),
        (["study", "tabel2"], "no such file, nor a shipped study (shipped: "),
        (["replay", str(tmp_path)], "is a folder; give one of its trajectories"),
    ]
    for argv, message in cases:
        assert main(argv) == 2, argv
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and message in err and "Traceback" not in err, (argv, err)
    for argv, flag in (
        (["run", "roly_poly", "--seed", "-1"], "--seed"),
        (["run", "roly_poly", "--trials", "0"], "--trials"),
        (["grip", "roly_poly", "--choose", "--margin", "-1"], "--margin"),
        (["pose", "roly_poly", "--step", "0"], "--step"),
    ):
        with pytest.raises(SystemExit):
            main(argv)
        assert f"argument {flag}: must be" in capsys.readouterr().err


def test_debug_shows_the_traceback(tmp_path: Path) -> None:
    command = [sys.executable, "-m", "fingerflow.cli", "run", str(tmp_path / "none.yaml")]
    quiet = subprocess.run(command, capture_output=True, text=True)
    loud = subprocess.run([*command[:3], "--debug", *command[3:]], capture_output=True, text=True)
    assert quiet.returncode == 2 and "Traceback" not in quiet.stderr and quiet.stderr.count("\n") == 1
    assert "Traceback" in loud.stderr and "none.yaml" in loud.stderr


def test_run_help_lists_every_shipped_scenario(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit):
        main(["run", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert all(kind in text for kind in SHIPPED)


def test_the_pool_draws_trials_as_it_runs_them(tmp_path: Path) -> None:
    """Issue 16, item 4: trials are iterated in a bounded window, never materialised."""
    from fingerflow.scenarios.engine import LocalPool

    scenario = load_scenario(_scenario_file(tmp_path)).with_trials(trials=6, output=tmp_path / "w")
    drawn: list[int] = []

    def trials() -> Iterator[int]:
        for k in range(6):
            drawn.append(k)
            yield k

    seen_at_first = None
    finished = []
    for row, _ in LocalPool(2).run(scenario, trials()):
        seen_at_first = len(drawn) if seen_at_first is None else seen_at_first
        finished.append(row["trial"])
    assert sorted(finished) == list(range(6)) and seen_at_first is not None and seen_at_first <= 4
