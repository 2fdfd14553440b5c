"""The method imports and runs where numba can write no cache (a read-only install)."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np

from fingerflow import FingerFlow

SCRIPT = """
import json, numpy as np
from fingerflow import FingerFlow, kernel
ff = FingerFlow.default()
out = ff.step(np.array([0.08, -0.03, 0.1]), np.eye(3), ff.params.hand_cage)
print(json.dumps({"twist": out.hand_twist.tolist(), "cache": type(kernel.step._cache).__name__}))
"""


def test_the_method_runs_without_a_writable_cache(tmp_path: Path) -> None:
    """The package copied where its ``__pycache__`` cannot be made (a file of that name) and
    the user's cache under a file: the kernels compile in the process and give the same step."""
    package = tmp_path / "site" / "fingerflow"
    shutil.copytree(Path(__file__).parents[1] / "fingerflow", package, ignore=shutil.ignore_patterns("__pycache__"))
    (package / "__pycache__").write_text("not a folder")
    blocked = tmp_path / "blocked"
    blocked.write_text("not a folder")
    env = {k: v for k, v in os.environ.items() if not k.startswith("NUMBA_")}
    env.update(
        PYTHONPATH=str(package.parent), HOME=str(blocked / "home"), XDG_CACHE_HOME=str(blocked / "cache"),
        PYTHONDONTWRITEBYTECODE="1",
    )  # fmt: skip
    done = subprocess.run(
        [sys.executable, "-c", SCRIPT], env=env, cwd=tmp_path, capture_output=True, text=True, timeout=600
    )
    assert done.returncode == 0, done.stderr
    result = json.loads(done.stdout.strip().splitlines()[-1])
    assert result["cache"] == "NullCache"  # compiled in the process, nothing written
    got = result["twist"]
    ff = FingerFlow.default()
    want = ff.step(np.array([0.08, -0.03, 0.1]), np.eye(3), ff.params.hand_cage).hand_twist
    assert np.array_equal(got, want)
    assert not any(package.glob("*.nbi"))


CALLEE = "from fingerflow._jit import jit\n\n\n@jit\ndef value() -> int:\n    return {}\n"
CALLER = "import callee\nfrom fingerflow._jit import jit\n\n\n@jit\ndef value() -> int:\n    return callee.value()\n"


def test_an_edit_to_a_called_kernel_recompiles_its_cached_callers(tmp_path: Path) -> None:
    """numba checks a cache against the function's own file only; a caller cached with the
    machine code of a callee in another file must compile anew when that file changes."""
    (tmp_path / "caller.py").write_text(CALLER)
    env = {k: v for k, v in os.environ.items() if not k.startswith("NUMBA_")}
    env.update(PYTHONPATH=str(tmp_path), PYTHONDONTWRITEBYTECODE="1")

    def run() -> str:
        done = subprocess.run(
            [sys.executable, "-c", "import caller; print(caller.value())"],
            env=env, cwd=tmp_path, capture_output=True, text=True, timeout=300,
        )  # fmt: skip
        assert done.returncode == 0, done.stderr
        return done.stdout.strip()

    (tmp_path / "callee.py").write_text(CALLEE.format(1))
    assert run() == "1"
    assert any((tmp_path / "__pycache__").glob("caller.value-*.nbi"))  # the caller was cached
    (tmp_path / "callee.py").write_text(CALLEE.format(22))
    assert run() == "22"
