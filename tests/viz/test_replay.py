"""Trial files are checked on load; a replay is written as a self-contained page."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from fingerflow.viz import replay

from fingerflow.cli import main


def test_a_missing_or_corrupt_trial_file_is_a_clear_error(tmp_path: Path, trial_file: Path) -> None:
    with pytest.raises(ValueError, match=r"trial file '.*nothing.npz' does not exist"):
        replay.load(tmp_path / "nothing.npz")
    junk = tmp_path / "junk.npz"
    junk.write_bytes(b"not a zip file at all")
    with pytest.raises(ValueError, match=r"is not a trial file \(.npz, a zip archive\)"):
        replay.load(junk)
    as_json = tmp_path / "summary.json"
    as_json.write_text('{"trials": 1}')
    with pytest.raises(ValueError, match=r"summary.json' is not a trial file"):  # issue 16: not "pickled data"
        replay.load(as_json)
    with pytest.raises(ValueError, match=r"is a folder; give one of its trajectories"):
        replay.load(tmp_path)
    cut = tmp_path / "cut.npz"
    cut.write_bytes(trial_file.read_bytes()[:200])
    with pytest.raises(ValueError, match=r"is not a readable trial file"):
        replay.load(cut)
    with np.load(trial_file) as data:
        arrays = {k: data[k] for k in data.files}
    partial = tmp_path / "partial.npz"
    np.savez(partial, **{k: v for k, v in arrays.items() if k != "hand"})
    with pytest.raises(ValueError, match=r"lacks \['hand'\]"):
        replay.load(partial)
    arrays["x"] = arrays["x"][:, :2]
    bent = tmp_path / "bent.npz"
    np.savez(bent, **arrays)
    with pytest.raises(ValueError, match=r"x has shape .*, expected"):
        replay.load(bent)
    assert main(["replay", str(tmp_path / "nothing.npz")]) == 2


def test_the_html_page_is_self_contained(tmp_path: Path, trial_file: Path) -> None:
    out = replay.write_html(replay.load(trial_file), tmp_path / "trial.html")
    text = out.read_text()
    assert "MeshCat.Viewer" in text and "handle_command_bytearray" in text
    assert "<script src" not in text and "<link" not in text  # nothing to fetch
    assert main(["replay", str(trial_file), "--html", str(tmp_path / "cli.html"), "--json"]) == 0
    assert (tmp_path / "cli.html").stat().st_size > 1e5


def test_a_page_that_cannot_be_written_is_one_line(
    trial_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    """Issue 16: ``replay --html`` into a read-only place gave a traceback."""

    def refuse(self: Path, *args: object, **kwargs: object) -> None:
        raise PermissionError(13, "Permission denied", str(self))

    monkeypatch.setattr(Path, "write_text", refuse)
    out = tmp_path / "page.html"
    assert main(["replay", str(trial_file), "--html", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"--html {out}: cannot write the page there (Permission denied)" in err
