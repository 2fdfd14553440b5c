"""A run's output folder: what it holds (``run.json``), who writes to it (a lock), and
starting over without losing anything (``--fresh``).

* The manifest, ``run.json``, is written before the first trial: the scenario's name, kind,
  seed, controller, robot, the package version and a fingerprint of every setting a row
  depends on (not the number of trials, so a run can be extended). A folder whose manifest
  differs is refused, naming what differs, so two runs' rows never mix; so is a folder that
  holds rows but no manifest (a run nobody named, or of an older row format).
* The lock is an OS file lock (``flock``) on ``.lock``, held while the run writes: a second
  run on the same folder fails at once, naming the process that holds it. The OS drops the
  lock when that process dies, however it dies (SIGKILL included), so a killed run never
  leaves a stale lock.
* ``start_over`` moves a folder aside to ``<folder>.replaced-<time>`` (never deletes it).
"""

from __future__ import annotations

import hashlib
import json
import os
import time
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path
from types import TracebackType
from typing import IO, Any

try:
    import fcntl
except ImportError:  # pragma: no cover - not POSIX: runs are not locked
    fcntl = None  # type: ignore[assignment]

from fingerflow.scenarios.spec import Scenario

MANIFEST = "run.json"
LOCK = ".lock"


def package_version() -> str:
    try:
        return version("fingerflow")
    except PackageNotFoundError:  # pragma: no cover - run from a source tree
        return "unknown"


def manifest(scenario: Scenario) -> dict[str, Any]:
    """What a results folder holds a run of: the scenario's name, kind, seed, controller,
    robot, the package version, and a fingerprint of every setting a row depends on (not the
    number of trials, not the folder, not where the robot's files lie)."""
    settings = [
        scenario.name,
        scenario.kind,
        repr(scenario.seed),
        repr(scenario.duration),
        repr(scenario.controller),
        repr(scenario.bottle),
        repr(scenario.tracker),
        repr(scenario.sequence),
        json.dumps(scenario.setup, sort_keys=True, default=repr),
        scenario.torque_source,
        scenario.robot.name,
        repr(scenario.robot.plant),
    ]
    return {
        "scenario": scenario.name,
        "kind": scenario.kind,
        "seed": scenario.seed,
        "controller": scenario.controller.kind,
        "robot": scenario.robot.name,
        "version": package_version(),
        "fingerprint": hashlib.sha256("\n".join(settings).encode()).hexdigest(),
    }


def _folder_error(folder: Path, error: OSError) -> ValueError:
    if isinstance(error, (FileExistsError, NotADirectoryError)):
        return ValueError(f"--out {folder}: a file is in the way (not a folder); give another --out")
    return ValueError(f"--out {folder}: cannot write there ({error.strerror or error}); give another --out")


class RunFolder:
    """``with RunFolder(scenario):`` the run's folder, created, locked and claimed for its
    manifest, for as long as the block runs (see the module docstring)."""

    def __init__(self, scenario: Scenario) -> None:
        self.folder = scenario.output
        self.manifest = manifest(scenario)
        self._lock: IO[str] | None = None

    def __enter__(self) -> RunFolder:
        try:
            self.folder.mkdir(parents=True, exist_ok=True)
            self._lock = (self.folder / LOCK).open("a+")
        except OSError as error:
            raise _folder_error(self.folder, error) from error
        if fcntl is not None:
            try:
                fcntl.flock(self._lock.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                self._lock.seek(0)
                holder = self._lock.read().strip() or "another process"
                self._lock.close()
                self._lock = None
                raise ValueError(
                    f"--out {self.folder}: another run is writing to this folder ({holder}); "
                    "wait for it to finish or give another --out"
                ) from None
        self._lock.seek(0)
        self._lock.truncate()
        self._lock.write(f"pid {os.getpid()}\n")
        self._lock.flush()
        try:
            self._claim()
        except BaseException:
            self.__exit__(None, None, None)
            raise
        return self

    def _claim(self) -> None:
        path = self.folder / MANIFEST
        if path.exists():
            try:
                theirs = json.loads(path.read_text())
            except (json.JSONDecodeError, UnicodeDecodeError) as error:
                raise ValueError(f"{path}: not a run manifest ({error}); give another --out or --fresh") from error
            mine = self.manifest
            if theirs != mine:
                differ = [k for k in mine if theirs.get(k) != mine[k]]
                raise ValueError(
                    f"--out {self.folder}: holds a run of {theirs.get('scenario')!r} (seed {theirs.get('seed')}, "
                    f"controller {theirs.get('controller')}, version {theirs.get('version')}), not of "
                    f"{mine['scenario']!r} (seed {mine['seed']}, controller {mine['controller']}, version "
                    f"{mine['version']}); these differ: {', '.join(differ)}; give another --out, or --fresh to "
                    "move the old run aside and start over"
                )
            return
        rows = self.folder / "results.jsonl"
        if rows.exists() and rows.stat().st_size > 0:  # rows of a run that named nothing
            raise ValueError(
                f"--out {self.folder}: holds results of a run from before run manifests (no {MANIFEST}), which "
                "cannot be told apart from this one; give another --out, or --fresh to move it aside and start over"
            )
        try:
            path.write_text(json.dumps(self.manifest, indent=2, sort_keys=True) + "\n")
        except OSError as error:
            raise _folder_error(self.folder, error) from error

    def __exit__(
        self, kind: type[BaseException] | None, error: BaseException | None, trace: TracebackType | None
    ) -> None:
        if self._lock is not None:
            self._lock.close()  # closing the file drops the lock
            self._lock = None


def start_over(folder: Path) -> Path | None:
    """Move ``folder`` aside to ``<folder>.replaced-<time>`` so a run can start afresh there;
    return where it went (``None`` if there was nothing). Nothing is deleted."""
    if not folder.exists():
        return None
    stamp = time.strftime("%Y%m%d-%H%M%S")
    target = folder.with_name(f"{folder.name}.replaced-{stamp}")
    n = 1
    while target.exists():
        target = folder.with_name(f"{folder.name}.replaced-{stamp}-{n}")
        n += 1
    locks = []
    try:
        for path in [folder / LOCK, *folder.glob(f"*/{LOCK}")]:  # a run's folder, or a study's cells
            if fcntl is None or not path.exists():
                continue
            lock = path.open("a+")
            locks.append(lock)
            try:
                fcntl.flock(lock.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                raise ValueError(f"--fresh: another run is writing to {path.parent}; wait for it to finish") from None
        folder.rename(target)
    except OSError as error:
        raise ValueError(f"--fresh: cannot move {folder} aside ({error.strerror or error})") from error
    finally:
        for lock in locks:
            lock.close()
    return target
