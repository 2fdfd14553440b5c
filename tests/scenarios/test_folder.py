"""A run's folder (scenarios/folder.py): one run at a time (a lock), one run per folder (its
manifest), and starting over never deletes."""

from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path

import pytest
from fingerflow.scenarios.folder import LOCK, MANIFEST, RunFolder, package_version, start_over
from fingerflow.scenarios.spec import SHIPPED, load_scenario

from fingerflow.cli import main


def _scenario(tmp_path: Path, name: str = "out"):  # type: ignore[no-untyped-def]
    return load_scenario(SHIPPED["roly_poly"]).with_trials(trials=1, output=tmp_path / name)


def test_a_second_run_on_a_locked_folder_fails_at_once(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Issue 16, item 3: two runs on one --out both ran every trial and duplicated rows."""
    scenario = _scenario(tmp_path)
    with RunFolder(scenario):
        started = time.monotonic()
        assert main(["run", "roly_poly", "--out", str(scenario.output), "--no-progress", "--trials", "1"]) == 2
        assert time.monotonic() - started < 30
        err = capsys.readouterr().err
        assert f"--out {scenario.output}: another run is writing to this folder (pid " in err
        assert not (scenario.output / "results.jsonl").exists()
    with RunFolder(scenario):  # released when the block ends
        pass


def test_the_lock_of_a_killed_process_is_released(tmp_path: Path) -> None:
    scenario = _scenario(tmp_path)
    holder = (
        "import time\n"
        "from pathlib import Path\n"
        "from fingerflow.scenarios.folder import RunFolder\n"
        "from fingerflow.scenarios.spec import SHIPPED, load_scenario\n"
        f"out = Path({str(scenario.output)!r})\n"
        "s = load_scenario(SHIPPED['roly_poly']).with_trials(trials=1, output=out)\n"
        "with RunFolder(s):\n"
        "    print('locked', flush=True)\n"
        "    time.sleep(120)\n"
    )
    process = subprocess.Popen([sys.executable, "-c", holder], stdout=subprocess.PIPE, text=True)
    try:
        assert process.stdout is not None and process.stdout.readline().strip() == "locked"
        with pytest.raises(ValueError, match="another run is writing"):
            RunFolder(scenario).__enter__()
    finally:
        process.kill()
        process.wait()
    with RunFolder(scenario):  # SIGKILL leaves no stale lock
        pass


def test_the_manifest_names_the_version_and_a_mismatch_says_how_to_start_over(tmp_path: Path) -> None:
    scenario = _scenario(tmp_path)
    with RunFolder(scenario):
        pass
    written = json.loads((scenario.output / MANIFEST).read_text())
    assert written["version"] == package_version() and written["scenario"] == "roly_poly"
    with pytest.raises(ValueError, match=r"these differ: seed, .*give another --out, or --fresh"):
        RunFolder(scenario.with_trials(seed=4)).__enter__()
    (scenario.output / MANIFEST).write_text("{not json")
    with pytest.raises(ValueError, match="not a run manifest"):
        RunFolder(scenario).__enter__()


def test_fresh_moves_the_old_run_aside(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    folder = tmp_path / "out"
    folder.mkdir()
    (folder / "results.jsonl").write_text('{"trial": 0, "outcome": "success"}\n')
    moved = start_over(folder)
    assert moved is not None and not folder.exists()
    assert moved.name.startswith("out.replaced-") and (moved / "results.jsonl").exists()
    assert start_over(folder) is None
    folder.mkdir()
    (folder / "cell").mkdir()
    scenario = load_scenario(SHIPPED["roly_poly"]).with_trials(trials=1, output=folder / "cell")
    with RunFolder(scenario), pytest.raises(ValueError, match="--fresh: another run is writing to"):
        start_over(folder)  # a study's cell is being written
    assert (folder / "cell" / LOCK).exists()


@pytest.mark.parametrize("where", ["file", "under_file", "unwritable"])
def test_an_output_folder_that_cannot_be_made_is_one_line(
    tmp_path: Path, where: str, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    """Issue 16: --out a file (FileExistsError), under a file (NotADirectoryError), read-only
    (OSError) gave tracebacks."""
    (tmp_path / "a_file").write_text("x")
    out = {"file": tmp_path / "a_file", "under_file": tmp_path / "a_file" / "sub", "unwritable": tmp_path / "ro"}[where]
    if where == "unwritable":

        def refuse(self: Path, *args: object, **kwargs: object) -> None:
            raise PermissionError(13, "Permission denied", str(self))

        monkeypatch.setattr(Path, "mkdir", refuse)
    assert main(["run", "roly_poly", "--out", str(out), "--trials", "1", "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith(f"fingerflow: error: --out {out}: ")
    assert ("Permission denied" in err) if where == "unwritable" else ("a file is in the way" in err)


def test_rows_without_a_manifest_are_never_adopted(tmp_path: Path) -> None:
    """A folder written before manifests (or by hand) holds rows of a run nobody named: a run
    into it is refused, not resumed from them (its rows could be another scenario's, or of an
    older row format)."""
    scenario = _scenario(tmp_path)
    scenario.output.mkdir()
    (scenario.output / "results.jsonl").write_text('{"trial": 0, "outcome": "success", "region": "dorsal"}\n')
    with pytest.raises(ValueError, match=r"from before run manifests .* or --fresh"):
        RunFolder(scenario).__enter__()
    assert not (scenario.output / MANIFEST).exists()
    (scenario.output / "results.jsonl").write_text("")  # an empty file holds no run
    with RunFolder(scenario):
        pass
