from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

NUMPY_INTERNALS = {"cython_runtime"}


def _run(code: str, cwd: Path) -> str:
    return subprocess.run(
        [sys.executable, "-I", "-c", code], capture_output=True, text=True, check=True, cwd=cwd
    ).stdout


def test_the_method_imports_numpy_yaml_and_numba_only(tmp_path: Path) -> None:
    """The method's imports are numpy, PyYAML and numba (with what numba itself imports where
    it is installed: llvmlite, scipy's LAPACK if present)."""
    code = (
        "import sys, json; before = set(sys.modules); import {}; "
        "print(json.dumps(sorted({{m.split('.')[0] for m in set(sys.modules) - before}})))"
    )
    new = set(json.loads(_run(code.format("fingerflow, fingerflow.cli, fingerflow.verify"), tmp_path)))
    compiler = set(json.loads(_run(code.format("numba"), tmp_path)))
    allowed = set(sys.stdlib_module_names) | {"fingerflow", "numpy", "yaml", "_yaml"} | NUMPY_INTERNALS | compiler
    third_party = {m for m in new - allowed if not m.startswith("_cython")}
    assert not third_party, third_party
    assert {"numba", "llvmlite"} <= compiler


def test_the_stack_installs_inside_the_fingerflow_namespace(tmp_path: Path) -> None:
    """Outside the source tree (as users run it), the stack's packages import as
    ``fingerflow.<name>`` and never under a bare name."""
    code = (
        "import importlib, json; out = {}\n"
        "for n in ('robots', 'controllers', 'scenarios', 'viz'):\n"
        "    out[n] = bool(importlib.import_module('fingerflow.' + n).__doc__)\n"
        "    try:\n"
        "        importlib.import_module(n); out[n + ' bare'] = True\n"
        "    except ImportError:\n"
        "        out[n + ' bare'] = False\n"
        "print(json.dumps(out))"
    )
    result = json.loads(_run(code, tmp_path))
    for name in ("robots", "controllers", "scenarios", "viz"):
        assert result[name] and not result[f"{name} bare"], result


def test_every_folder_of_the_stack_is_a_package_of_the_build() -> None:
    """Issue 16: ``pip install`` warned that ``fingerflow.scenarios.studies`` was absent from
    ``packages`` (a data folder inside a package must be one too)."""
    tomllib = pytest.importorskip("tomllib")  # Python 3.11+
    root = Path(__file__).resolve().parents[1]
    config = tomllib.loads((root / "pyproject.toml").read_text())["tool"]["setuptools"]
    packages, dirs = set(config["packages"]), config["package-dir"]
    for name, folder in dirs.items():
        for sub in (root / folder).rglob("*"):
            if sub.is_dir() and sub.name != "__pycache__" and any(p.is_file() for p in sub.iterdir()):
                dotted = ".".join([name, *sub.relative_to(root / folder).parts])
                assert dotted in packages, f"{sub} holds files but {dotted} is not in pyproject's packages"
