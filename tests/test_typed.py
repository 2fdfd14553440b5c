"""PEP 561: a downstream project's mypy sees fingerflow's types (issue 18). The package is
installed as a user would get it (a wheel built from this tree, into a folder of its own) and
mypy checks a file outside the tree that uses FingerFlow.step and DifferentialIK.solve."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

DOWNSTREAM = """
import numpy as np
from fingerflow import FingerFlow
from fingerflow.controllers.ik import DifferentialIK

ff = FingerFlow.default()
out = ff.step(np.zeros(3), np.eye(3), np.zeros(20))
reveal_type(out.hand_twist)
reveal_type(DifferentialIK.solve)
wrong: int = out.hand_twist
"""


def _mypy(folder: Path, site: Path) -> str:
    env = {**os.environ, "PYTHONPATH": str(site)}
    command = [sys.executable, "-m", "mypy", "--no-incremental", "--cache-dir", os.devnull, "use.py"]
    return subprocess.run(command, cwd=folder, env=env, capture_output=True, text=True).stdout


def test_a_downstream_mypy_sees_the_types_of_step_and_solve(tmp_path: Path) -> None:
    site, source = tmp_path / "site", tmp_path / "source"  # a copy: the build leaves nothing in the tree
    skip = shutil.ignore_patterns(".*", "build", "results", "*.egg-info", "__pycache__", "tests", "docs")
    shutil.copytree(ROOT, source, ignore=skip)
    install = [sys.executable, "-m", "pip", "install", "--quiet", "--no-deps", "--target", str(site), str(source)]
    subprocess.run(install, check=True, capture_output=True)
    assert (site / "fingerflow" / "py.typed").is_file()
    (tmp_path / "use.py").write_text(DOWNSTREAM)
    report = _mypy(tmp_path, site)
    assert 'Revealed type is "numpy.ndarray[' in report, report
    # IKResult is a named tuple: mypy reveals its fields' tuple with the class as the fallback
    assert "fallback=fingerflow.controllers.ik.IKResult]" in report, report
    assert 'Incompatible types in assignment (expression has type "ndarray[' in report, report
    (site / "fingerflow" / "py.typed").unlink()  # without the marker a downstream mypy sees Any
    assert "missing library stubs or py.typed marker" in _mypy(tmp_path, site)
