#!/usr/bin/env python3
"""Set-up and entry points for a fresh machine with only python3.

    python3 dev.py run    # create .venv, install fingerflow[sim], run the main job (headless)
    python3 dev.py test   # create .venv, install fingerflow[sim,cluster,dev] (and Debian's chromium for the
                          # browser tests), run ruff, mypy and pytest on every core

Extra arguments after the command go to the main job or to pytest.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import venv
from pathlib import Path

ROOT = Path(__file__).resolve().parent
VENV = ROOT / ".venv"
BIN = VENV / ("Scripts" if os.name == "nt" else "bin")
MAIN_JOB = ["fingerflow", "run", "roly_poly"]  # the simulation study (Sec. 6.4), its defaults
# Top-level folders that install as `fingerflow.<name>` (see pyproject.toml).
STACK = ("robots", "controllers", "scenarios", "viz")


def sh(*args: str) -> None:
    print("+", " ".join(args), flush=True)
    subprocess.run(args, cwd=ROOT, check=True)


def ensure_venv(extras: str) -> None:
    if not (BIN / "python").exists():
        venv.EnvBuilder(with_pip=True).create(VENV)
    stamp = VENV / f".installed-{extras or 'base'}"
    inputs = [ROOT / "pyproject.toml"]
    if not stamp.exists() or any(p.stat().st_mtime > stamp.stat().st_mtime for p in inputs):
        sh(str(BIN / "python"), "-m", "pip", "install", "--quiet", "--upgrade", "pip")
        target = f".[{extras}]" if extras else "."
        sh(str(BIN / "python"), "-m", "pip", "install", "--quiet", "-e", target)
        stamp.touch()


def typecheck_tree() -> None:
    """Lay the sources out as installed (``fingerflow/robots`` ...) in ``.typecheck`` for mypy."""
    tree = ROOT / ".typecheck" / "fingerflow"
    if tree.parent.exists():
        shutil.rmtree(tree.parent)
    tree.mkdir(parents=True)
    for entry in (ROOT / "fingerflow").iterdir():
        if entry.name != "__pycache__":
            (tree / entry.name).symlink_to(entry)
    for name in STACK:
        (tree / name).symlink_to(ROOT / name)


BROWSER = "/usr/bin/chromium"  # Debian's chromium: the browser tests drive it through Playwright


def ensure_browser() -> None:
    """Install Debian's chromium for the browser tests if it is missing (as root, or through
    sudo); never Playwright's own download."""
    if Path(BROWSER).exists():
        return
    apt = ["apt-get", "install", "-y", "-q", "--no-install-recommends", "chromium"]
    if os.geteuid() != 0:
        if shutil.which("sudo") is None:
            raise SystemExit(f"the browser tests need chromium at {BROWSER}: run `apt-get install chromium` as root")
        apt = ["sudo", *apt]
    env = {**os.environ, "DEBIAN_FRONTEND": "noninteractive"}
    print("+", " ".join(apt), flush=True)
    if subprocess.run(apt, env=env).returncode != 0:  # the package lists may be stale or absent
        subprocess.run([*apt[: apt.index("apt-get")], "apt-get", "update", "-q"], env=env, check=True)
        subprocess.run(apt, env=env, check=True)


def main(argv: list[str]) -> int:
    if not argv or argv[0] not in ("run", "test"):
        print(__doc__)
        return 2
    command, rest = argv[0], argv[1:]
    try:
        if command == "run":
            ensure_venv("sim")
            sh(str(BIN / MAIN_JOB[0]), *MAIN_JOB[1:], *rest)
        else:
            ensure_venv("sim,cluster,dev")
            ensure_browser()
            sh(str(BIN / "ruff"), "check", ".")
            sh(str(BIN / "ruff"), "format", "--check", ".")
            typecheck_tree()
            sh(str(BIN / "mypy"))
            # on every core (pytest-xdist), each test file on one worker so that its module
            # fixtures run once; `-n 0` after the command runs it in one process
            sh(str(BIN / "python"), "-m", "pytest", "-n", "auto", "--dist", "loadfile", *rest)
    except subprocess.CalledProcessError as error:
        return error.returncode or 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
