"""Trial results: one JSON line per finished trial, appended as each trial ends, and the
summary of a run.

The file is the run's memory: a row is written and flushed to disk as soon as its trial
finishes, so a run that is killed loses only the trials still running, and a rerun skips
every trial already in the file. A line cut short by the kill, or any line that is not a row,
is moved to ``results.rejected.jsonl`` on reopening (its trial runs again). Rows are kept in
trial order when read, whatever order they finished in.
"""

from __future__ import annotations

import json
import math
import os
from collections import Counter
from pathlib import Path
from typing import Any

SUCCESS = "success"


def wilson_interval(successes: int, trials: int, z: float = 1.959964) -> tuple[float, float]:
    """95 % Wilson score interval of a success rate (sound for rates near 0 or 1)."""
    if trials == 0:
        return 0.0, 1.0
    p = successes / trials
    centre = (p + z * z / (2 * trials)) / (1 + z * z / trials)
    half = z * math.sqrt(p * (1 - p) / trials + z * z / (4 * trials * trials)) / (1 + z * z / trials)
    return max(0.0, centre - half), min(1.0, centre + half)


class ResultsFile:
    """Append-only JSON-lines file of trial rows, each with a unique integer ``trial``.

    On opening, a line that is not a row (cut short by a kill, corrupted, a row without
    ``trial`` or ``outcome``) is moved to ``<name>.rejected.jsonl`` beside the file, and the
    file is rewritten (atomically) with the valid rows only, so those trials run again and
    nothing valid is lost; ``rejected`` counts them."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self.rejected_path = self.path.with_name(self.path.stem + ".rejected.jsonl")
        self.rejected = 0
        self._rows: dict[int, dict[str, Any]] = {}
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            if self.path.exists():
                self._load()
        except OSError as error:
            raise ValueError(f"{self.path}: cannot be read or written ({error.strerror or error})") from error

    @staticmethod
    def _row(line: bytes) -> dict[str, Any] | None:
        """The row a line holds, or ``None`` if it holds none."""
        if not line.endswith(b"\n"):
            return None  # cut short by a kill
        try:
            row = json.loads(line)
        except (json.JSONDecodeError, UnicodeDecodeError):
            return None
        if not isinstance(row, dict) or "outcome" not in row:
            return None
        trial = row.get("trial")
        if not isinstance(trial, int) or isinstance(trial, bool) or trial < 0:
            return None
        return row

    def _load(self) -> None:
        text = self.path.read_bytes()
        good: list[bytes] = []
        bad: list[bytes] = []
        for line in text.splitlines(keepends=True):
            row = self._row(line)
            if row is None:
                if line.strip():
                    bad.append(line if line.endswith(b"\n") else line + b"\n")
                continue
            good.append(line)
            self._rows.setdefault(int(row["trial"]), row)
        if not bad and len(b"".join(good)) == len(text):
            return
        self.rejected = len(bad)
        if bad:  # kept, never deleted: first the rejected lines, then the file without them
            with self.rejected_path.open("ab") as file:
                file.write(b"".join(bad))
                file.flush()
                os.fsync(file.fileno())
        temporary = self.path.with_name(self.path.name + ".tmp")
        with temporary.open("wb") as file:
            file.write(b"".join(good))
            file.flush()
            os.fsync(file.fileno())
        os.replace(temporary, self.path)

    @property
    def done(self) -> set[int]:
        """Trials already in the file."""
        return set(self._rows)

    def rows(self) -> list[dict[str, Any]]:
        """All rows, in trial order."""
        return [self._rows[k] for k in sorted(self._rows)]

    def append(self, row: dict[str, Any]) -> None:
        """Write one finished trial (a second row for the same trial is ignored)."""
        trial = int(row["trial"])
        if trial in self._rows:
            return
        line = json.dumps(row, sort_keys=True) + "\n"
        with self.path.open("a") as file:
            file.write(line)
            file.flush()
            os.fsync(file.fileno())
        self._rows[trial] = row


def mcnemar(first: list[bool], second: list[bool]) -> dict[str, Any]:
    """Exact two-sided McNemar test of paired outcomes (the same starts under two conditions):
    ``b`` pairs only the first succeeded in, ``c`` only the second, and ``p``, the binomial
    probability of a split at least as uneven as ``b : c`` if either were as likely."""
    if len(first) != len(second):
        raise ValueError(f"paired outcomes need equal lengths, got {len(first)} and {len(second)}")
    b = sum(1 for x, y in zip(first, second, strict=True) if x and not y)
    c = sum(1 for x, y in zip(first, second, strict=True) if y and not x)
    n, k = b + c, min(b, c)
    p = 1.0 if n == 0 else min(1.0, 2.0 * sum(math.comb(n, i) for i in range(k + 1)) / 2.0**n)
    return {"only_first": b, "only_second": c, "p": p}


def summarise(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """Success rate with its 95 % interval, by start side and failure class.

    Rows need ``outcome`` (``success`` or a failure class) and may have ``side`` (the start side).
    """
    trials = len(rows)
    successes = sum(1 for r in rows if r["outcome"] == SUCCESS)
    low, high = wilson_interval(successes, trials)
    by_side: dict[str, dict[str, Any]] = {}
    for side in sorted({str(r.get("side", "all")) for r in rows}):
        chosen = [r for r in rows if str(r.get("side", "all")) == side]
        wins = sum(1 for r in chosen if r["outcome"] == SUCCESS)
        by_side[side] = {"trials": len(chosen), "successes": wins, "success_rate": wins / len(chosen)}
    failures = Counter(str(r["outcome"]) for r in rows if r["outcome"] != SUCCESS)
    return {
        "trials": trials,
        "successes": successes,
        "success_rate": successes / trials if trials else 0.0,
        "ci95": [low, high],
        "by_side": by_side,
        "failures": dict(sorted(failures.items())),
    }
