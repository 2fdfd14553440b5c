"""A reduced Table 2 study runs from its command: every method on the same starts."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from fingerflow.scenarios.results import ResultsFile
from fingerflow.scenarios.study import PAPER_TABLE2, run_study

from fingerflow.cli import main


def test_a_reduced_table2_runs_every_method_on_the_same_starts(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert (
        main(["study", "table2", "--trials", "2", "--workers", "2", "--out", str(tmp_path), "--json", "--no-progress"])
        == 0
    )
    figures = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert figures["study"] == "table2"
    starts = []
    for method in PAPER_TABLE2:
        cell = figures[method]
        assert cell["trials"] == 2 and cell["dorsal"]["trials"] + cell["palmar"]["trials"] == 2
        assert cell["paper"]["total"]["trials"] == 294
        rows = sorted(ResultsFile(tmp_path / method / "results.jsonl").rows(), key=lambda r: r["trial"])
        starts.append([r["start_x"] for r in rows])
    assert starts[0] == starts[1] == starts[2]
    again = run_study("table2", tmp_path, trials=2, workers=1, progress=False)  # resumes: nothing to run
    assert {m: again[m]["successes"] for m in PAPER_TABLE2} == {m: figures[m]["successes"] for m in PAPER_TABLE2}


def test_an_unknown_study_is_named(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match=r"study must be one of \['table2'\], got 'table9'"):
        run_study("table9", tmp_path)
