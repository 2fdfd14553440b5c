from __future__ import annotations

from pathlib import Path

import pytest
from fingerflow.scenarios.results import ResultsFile, summarise, wilson_interval


def test_rows_survive_a_reopen_and_a_cut_line_is_dropped(tmp_path: Path) -> None:
    path = tmp_path / "run" / "results.jsonl"
    results = ResultsFile(path)
    for trial in (2, 0, 1):  # finished out of order
        results.append({"trial": trial, "outcome": "success"})
    results.append({"trial": 1, "outcome": "timeout"})  # a duplicate is ignored
    with path.open("a") as file:
        file.write('{"trial": 3, "outc')  # killed mid-write
    again = ResultsFile(path)
    assert again.done == {0, 1, 2}
    assert [r["trial"] for r in again.rows()] == [0, 1, 2]
    assert again.rows()[1]["outcome"] == "success"
    again.append({"trial": 3, "outcome": "dropped"})
    assert ResultsFile(path).done == {0, 1, 2, 3}
    assert path.read_text().count("\n") == 4


def test_summary_counts_regions_and_failures() -> None:
    rows = [
        {"trial": 0, "outcome": "success", "side": "palmar"},
        {"trial": 1, "outcome": "success", "side": "dorsal"},
        {"trial": 2, "outcome": "knocked_away", "side": "dorsal"},
        {"trial": 3, "outcome": "timeout", "side": "dorsal"},
    ]
    summary = summarise(rows)
    assert summary["trials"] == 4 and summary["successes"] == 2 and summary["success_rate"] == 0.5
    assert summary["by_side"]["dorsal"] == {"trials": 3, "successes": 1, "success_rate": pytest.approx(1 / 3)}
    assert summary["failures"] == {"knocked_away": 1, "timeout": 1}
    low, high = summary["ci95"]
    assert low < 0.5 < high


def test_wilson_interval_matches_known_values() -> None:
    # 293 of 294 (the paper's FF in Table 2) and 0 of 134 (PBVS dorsal)
    low, high = wilson_interval(293, 294)
    assert low == pytest.approx(0.981, abs=1e-3) and high == pytest.approx(0.9994, abs=1e-3)
    low, high = wilson_interval(0, 134)
    assert low == 0.0 and high == pytest.approx(0.0279, abs=1e-3)
    assert wilson_interval(0, 0) == (0.0, 1.0)


def test_mcnemar_exact_p_values() -> None:
    from fingerflow.scenarios.results import mcnemar

    same = mcnemar([True, False, True], [True, False, True])
    assert same == {"only_first": 0, "only_second": 0, "p": 1.0}
    five = mcnemar([False] * 5 + [True] * 3, [True] * 5 + [True] * 3)  # 0 : 5 discordant pairs
    assert five["only_second"] == 5 and five["p"] == pytest.approx(2 / 32)
    ten = mcnemar([True] + [False] * 9, [False] + [True] * 9)  # 1 : 9
    assert ten["p"] == pytest.approx(2 * (1 + 10) / 1024)
    with pytest.raises(ValueError, match="equal lengths"):
        mcnemar([True], [True, False])


@pytest.mark.parametrize(
    "bad",
    [
        b"not json\n",
        b'{"outcome": "success"}\n',
        b'{"trial": 7}\n',
        b'{"trial": "7", "outcome": "success"}\n',
        b"[1, 2]\n",
        b"\xff\xfe\x00garbage\n",
    ],
)
def test_a_bad_line_in_the_middle_is_moved_aside_and_no_valid_row_is_lost(tmp_path: Path, bad: bytes) -> None:
    """Issue 16, item 2: the unreadable line goes to results.rejected.jsonl, every valid row
    before and after it stays, and the file is rewritten without it (its trial runs again)."""
    path = tmp_path / "results.jsonl"
    results = ResultsFile(path)
    results.append({"trial": 0, "outcome": "success"})
    with path.open("ab") as file:
        file.write(bad)
    results.append({"trial": 1, "outcome": "timeout"})  # a valid row after it
    reopened = ResultsFile(path)
    assert reopened.done == {0, 1} and reopened.rejected == 1
    assert (tmp_path / "results.rejected.jsonl").read_bytes() == bad
    assert bad not in path.read_bytes() and path.read_bytes().count(b"\n") == 2
    again = ResultsFile(path)  # stable: nothing more moves, nothing is lost
    assert again.done == {0, 1} and again.rejected == 0
    assert (tmp_path / "results.rejected.jsonl").read_bytes() == bad


def test_a_cut_last_line_is_kept_in_the_rejected_file(tmp_path: Path) -> None:
    path = tmp_path / "results.jsonl"
    ResultsFile(path).append({"trial": 0, "outcome": "success"})
    with path.open("a") as file:
        file.write('{"trial": 1, "outc')
    assert ResultsFile(path).done == {0}
    assert (tmp_path / "results.rejected.jsonl").read_text() == '{"trial": 1, "outc\n'
