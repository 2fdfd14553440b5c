"""The studies of Tables 2-4 run from their command, reduced to a few trials per cell; a Dask
cluster on loopback gives the same rows as the local pool; bad study files are named."""

from __future__ import annotations

import itertools
import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from fingerflow.scenarios.engine import DaskCluster
from fingerflow.scenarios.results import ResultsFile
from fingerflow.scenarios.start import start_region_test
from fingerflow.scenarios.study import STUDIES, load_study, run_study

from fingerflow._yaml import ConfigError
from fingerflow.cli import main


def _rows(folder: Path) -> list[dict[str, Any]]:
    rows = ResultsFile(folder / "results.jsonl").rows()
    for row in rows:
        row.pop("wall_s")
    return rows


def _study(name: str, out: Path, trials: int, capsys: pytest.CaptureFixture[str], *extra: str) -> dict[str, Any]:
    command = ["study", name, "--trials", str(trials), "--out", str(out), "--json", "--no-progress", *extra]
    assert main(command) == 0
    figures: dict[str, Any] = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    return figures


@pytest.fixture(scope="module")
def table2(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict[str, Any]]:
    out = tmp_path_factory.mktemp("table2")
    return out, run_study("table2", out, trials=2, workers=2, progress=False)


def test_a_reduced_table2_runs_every_method_on_the_same_starts(
    table2: tuple[Path, dict[str, Any]], capsys: pytest.CaptureFixture[str]
) -> None:
    out, figures = table2
    assert figures["study"] == "table2"
    for method in ("pbvs", "open_loop_ff", "ff", "ff_7dof"):
        cell = figures[method]
        assert cell["trials"] == 2 and cell["dorsal"]["trials"] + cell["palmar"]["trials"] == 2
        assert (
            cell["paper"]["total"]["trials"] == 294 if method in ("pbvs", "open_loop_ff", "ff") else not cell["paper"]
        )
    starts = [[r["start_x"] for r in _rows(out / m)] for m in ("pbvs", "open_loop_ff", "ff", "ff_7dof")]
    assert all(s == starts[0] for s in starts)
    assert (out / "outcomes.png").stat().st_size > 0 and json.loads((out / "study.json").read_text())["ff"]
    table = (out / "study.md").read_text().splitlines()
    assert len(table) == 6 and table[2].startswith("| pbvs |") and "0/134 dorsal" in table[2]
    again = _study("table2", out, 2, capsys, "--workers", "1")  # resumes: nothing to run
    assert {m: again[m]["successes"] for m in ("pbvs", "ff")} == {m: figures[m]["successes"] for m in ("pbvs", "ff")}


def test_a_dask_cluster_on_loopback_gives_the_local_pool_rows(
    table2: tuple[Path, dict[str, Any]], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from distributed import LocalCluster

    local, _ = table2
    with LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None
    ) as cluster:
        figures = _study("table2", tmp_path, 2, capsys, "--cluster", cluster.scheduler_address)
    for method in ("pbvs", "open_loop_ff", "ff", "ff_7dof"):
        assert _rows(tmp_path / method) == _rows(local / method)
        assert figures[method]["trials"] == 2
        for row in _rows(tmp_path / method):  # the client wrote the workers' trajectories
            assert (tmp_path / method / "trajectories" / f"trial_{row['trial']:05d}.npz").stat().st_size > 0


def test_no_scheduler_at_the_address_is_named() -> None:
    study = load_study(STUDIES["table2"], trials=1)
    with pytest.raises(ValueError, match=r"no Dask scheduler answers at 'tcp://127\.0\.0\.1:9'"):
        next(DaskCluster("tcp://127.0.0.1:9").run(study.cells[0].scenario, [0]))


def test_a_reduced_table3_starts_in_the_cone_40_cm_out(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    figures = _study("table3", tmp_path, 1, capsys, "--workers", "2")
    study = load_study(STUDIES["table3"], trials=1)
    for cell in study.cells:
        assert figures[cell.name]["trials"] == 1 and figures[cell.name]["paper"]["rate"] > 0.5
        inside = start_region_test(cell.scenario)
        attractor = np.array(cell.scenario.controller.finger_flow.flow.attractor_height * np.array([0, 0, 1.0]))
        for row in _rows(tmp_path / cell.name):
            x = np.array(row["start_x"])
            assert inside(x) and np.linalg.norm(x - attractor) >= 0.4 - 1e-9
    small, large = study.cells[0].scenario, study.cells[2].scenario
    assert (small.bottle.radius, large.bottle.radius) == (0.025, 0.035)
    assert small.controller.finger_flow.object_radius == 0.025  # r_o follows the bottle
    assert (small.bottle.hand_friction, study.cells[1].scenario.bottle.hand_friction) == (0.6, 2.4)


def test_a_reduced_table4_gives_every_hull_the_same_thumb_side_starts(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    figures = _study("table4", tmp_path, 1, capsys, "--workers", "2")
    study = load_study(STUDIES["table4"], trials=1)
    starts = {c.name: [r["start_x"] for r in _rows(tmp_path / c.name)] for c in study.cells}
    # the same start relative to x* (the doubled hull's padded palm lifts its x* by 1 cm)
    lift = {c.name: c.scenario.controller.finger_flow.flow.attractor_height for c in study.cells}
    relative = {n: np.subtract(s, [0.0, 0.0, lift[n]]) for n, s in starts.items()}  # to the solver's 0.25 mm
    assert all(np.allclose(r, relative["original"], atol=1e-4) for r in relative.values()), relative
    assert all(starts[n] == starts["original"] for n in starts if lift[n] == lift["original"])
    thumb = next(k.alpha for k in study.cells[0].scenario.controller.finger_flow.hull.knots if k.name == "thumb")
    for x in starts["original"]:
        assert abs((math.atan2(x[1], x[0]) - thumb + math.pi) % (2 * math.pi) - math.pi) <= math.radians(45)
    base = figures["original"]["success_rate"]
    for cell in study.cells:
        assert figures[cell.name]["difference"] == figures[cell.name]["success_rate"] - base
    hulls = {c.name: c.scenario.controller.finger_flow.hull for c in study.cells}
    assert (hulls["thickness_double"].thickness, hulls["thickness_half"].thickness) == (0.04, 0.01)
    lengths = {n: next(k.lengths for k in h.knots if k.name == "thumb") for n, h in hulls.items()}
    assert lengths["thumb_partial"] == (0.03, 0.03, 0.024) and lengths["thumb_over"] == (0.07, 0.07, 0.056)
    assert lengths["original"] == (0.05, 0.05, 0.04) and hulls["thumb_over"].thickness == 0.02


def _write(tmp_path: Path, data: dict[str, Any]) -> Path:
    path = tmp_path / "study.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


@pytest.mark.parametrize(
    ("cells", "message"),
    [
        ({"a": {"overrides": {"object": {"hand_friction": -1}}}}, r"cells\.a: object\.hand_friction: .*-1"),
        ({"a": {"hull": {"knots": {"pinky": {"lengths": [0.1, 0.1, 0.1]}}}}}, r"cells\.a\.hull\.knots\.pinky: no such"),
        ({"a": {"hull": {"thickness": -0.02}}}, r"cells\.a: controller\.finger_flow\.hull\.thickness"),
        (
            {"a": {"paper": {"total": [5, 3]}}},
            r"cells\.a\.paper\.total: must be \[successes, trials\], got \[5\.0, 3\.0\]",
        ),
        ({"a": {"overrides": {"setup": {"start_region": "moon"}}}}, r"cells\.a: setup\.start_region.*'moon'"),
        ({"a": {"colour": "red"}}, r"cells\.a\.colour"),
    ],
)
def test_bad_study_fields_are_named(tmp_path: Path, cells: dict[str, Any], message: str) -> None:
    with pytest.raises(ConfigError, match=message):
        load_study(_write(tmp_path, {"scenario": "roly_poly", "trials": 2, "cells": cells}))


def test_an_unknown_study_or_scenario_is_named(tmp_path: Path) -> None:
    with pytest.raises(
        ValueError,
        match=r"study .table9.: no such file, nor a shipped study \(shipped: grasp_pose, ladder, ladder_tabletop, "
        r"perception, robots, table2, table3, table4, table4_paper_padding\)",
    ):
        run_study("table9", tmp_path)
    with pytest.raises(ConfigError, match=r"scenario: no such scenario 'moon'"):
        load_study(_write(tmp_path, {"scenario": "moon", "trials": 2, "cells": {"a": {}}}))


def test_the_ladder_runs_its_rungs_on_the_same_starts(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    figures = _study("ladder", tmp_path, 1, capsys, "--workers", "2")
    rungs = ["shipped", "perfect_perception", "exact_arm", "floating_hand", "floating_still_object"]
    assert [name for name in rungs if name in figures] == rungs
    starts = {name: ResultsFile(tmp_path / name / "results.jsonl").rows()[0]["start_x"] for name in rungs}
    assert all(start == starts["shipped"] for start in starts.values())
    for before, name in itertools.pairwise(rungs):
        paired = figures[name]["vs_previous"]
        assert paired["cell"] == before and paired["pairs"] == 1 and 0.0 < paired["grasped"]["p"] <= 1.0
        assert 0 <= figures[name]["grasped"] <= 1
    assert "McNemar p vs the cell above" in (tmp_path / "study.md").read_text()


def test_the_grasp_pose_study_adds_one_rule_per_cell(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    cells = ["paper_pose", "rule_pose", "closing_rule", "clearance_rule", "capsule", "finger_rule", "still", "shipped"]
    study = load_study(STUDIES["grasp_pose"])
    assert [c.name for c in study.cells] == cells
    ff = {c.name: c.scenario.controller.finger_flow for c in study.cells}
    assert not np.allclose(ff["paper_pose"].desired_rotation, ff["rule_pose"].desired_rotation)
    assert ff["closing_rule"].finger_gain.tolist() == [5120.0, 5120.0, 260.0]
    assert (ff["closing_rule"].hull.inflation, ff["clearance_rule"].hull.inflation) == (0.5, 1.0)
    assert (ff["clearance_rule"].object_extent, ff["capsule"].object_extent) == ("point", "capsule")
    assert ff["finger_rule"].finger_gain.tolist() == ff["still"].finger_gain.tolist() == [2560.0, 2560.0, 1040.0]
    assert all(c.scenario.robot.plant.mount == "floating" and c.scenario.tracker.perfect for c in study.cells)
    shipped, robot = ff["shipped"], study.cells[0].scenario.robot.finger_flow  # the last cell: the defaults
    assert (shipped.object_symmetry, shipped.stiffness.tolist()) == (robot.object_symmetry, robot.stiffness.tolist())
    assert np.allclose(shipped.desired_rotation, robot.desired_rotation) and shipped.hull.inflation == 1.0
    figures = _study("grasp_pose", tmp_path, 1, capsys, "--workers", "2", "--cells", "capsule,finger_rule")
    assert [name for name in cells if name in figures] == ["capsule", "finger_rule"]
    assert figures["finger_rule"]["vs_previous"]["cell"] == "capsule" and figures["capsule"]["trials"] == 1
    with pytest.raises(ValueError, match=r"--cells: study 'grasp_pose' has the cells \['paper_pose'"):
        run_study("grasp_pose", tmp_path, cells=["seated"])


def test_the_tabletop_ladder_removes_the_layers_of_the_experiment_on_the_same_starts() -> None:
    """Its rungs are the roly-poly ladder's first four, on the tabletop's own scenario."""
    tabletop, ladder = load_study(STUDIES["ladder_tabletop"], trials=1), load_study(STUDIES["ladder"], trials=1)
    assert [c.name for c in tabletop.cells] == [c.name for c in ladder.cells][:4]
    for ours, theirs in zip(tabletop.cells, ladder.cells, strict=False):
        assert ours.scenario.kind == "tabletop" and theirs.scenario.kind == "roly_poly"
        assert ours.scenario.tracker.perfect == theirs.scenario.tracker.perfect
        assert ours.scenario.robot.plant == theirs.scenario.robot.plant  # mount and arm tracking


def test_the_paper_padding_table4_changes_only_each_hulls_padding() -> None:
    """Each cell is table4.yaml's namesake with Eq. (A.13)'s r_o/2 padding, on the same starts."""
    from dataclasses import replace

    padded, shipped = load_study(STUDIES["table4_paper_padding"], trials=1), load_study(STUDIES["table4"], trials=1)
    assert [c.name for c in padded.cells] == [c.name for c in shipped.cells]
    for ours, theirs in zip(padded.cells, shipped.cells, strict=True):
        ff, paper_ff = ours.scenario.controller.finger_flow, theirs.scenario.controller.finger_flow
        assert (ff.hull.inflation, paper_ff.hull.inflation) == (0.5, 1.0)
        assert replace(ff.hull, inflation=1.0) == paper_ff.hull
        assert repr(replace(ff, hull=paper_ff.hull)) == repr(paper_ff)  # numpy fields: compared as text
        assert ours.scenario.setup == theirs.scenario.setup and ours.paper == theirs.paper
