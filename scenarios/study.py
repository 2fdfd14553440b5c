"""Studies of the paper (``fingerflow study NAME``): several scenarios, the *cells*, run on
the same trials and reported beside the paper's numbers.

A study file (``scenarios/studies/<name>.yaml``) names a scenario, the trials per cell and
each cell's changes to it::

    title: "Table 4: ..."
    scenario: roly_poly          # a shipped scenario, or a file relative to the study's
    trials: 102                  # per cell (``--trials`` shrinks it)
    overrides: {setup: {...}}    # over the scenario file, for every cell
    cells:
      thumb_partial:
        overrides: {...}         # over the scenario file, for this cell
        hull: {knots: {thumb: {lengths: [0.03, 0.03, 0.024]}}}  # over the robot's hull file
        paper: {rate: 0.64, difference: -0.34}   # or {dorsal: [s, n], palmar: ..., total: ...}

Mappings merge key by key; a hull's ``knots`` merge by knot name. Every cell is an ordinary
scenario run in ``<out>/<cell>``: it resumes, runs its trials on the chosen engine (local
processes or a Dask cluster) and keeps every finished trial. Trial ``k`` has the seed
``[seed, k]`` in every cell, so cells that differ only in the controller or the hull start
from the same poses (the paper's protocol for Tables 2 and 4).
"""

from __future__ import annotations

import json
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from fingerflow.scenarios.engine import Engine
from fingerflow.scenarios.results import ResultsFile, mcnemar, wilson_interval
from fingerflow.scenarios.run import run_scenario
from fingerflow.scenarios.spec import SHIPPED, Scenario, scenario_from_dict

from fingerflow._yaml import ConfigError, Fields, deep_merge, load_mapping

HERE = Path(__file__).resolve().parent / "studies"
STUDIES = {path.stem: path for path in sorted(HERE.glob("*.yaml"))}  # every file in studies/ is one
SIDES = ("dorsal", "palmar")


@dataclass(frozen=True)
class Cell:
    """One scenario of a study and the paper's result for it (``{side: (s, n)}`` counts,
    and/or ``rate`` and ``difference`` to a baseline cell, as the paper reports them)."""

    name: str
    scenario: Scenario
    paper: dict[str, Any]


@dataclass(frozen=True)
class Study:
    name: str
    title: str
    trials: int
    cells: tuple[Cell, ...]


def merge_hull(hull: dict[str, Any], over: dict[str, Any], where: str) -> dict[str, Any]:
    """A hull mapping with ``over``'s fields; ``over["knots"]`` maps knot names to fields."""
    out = deep_merge(hull, {k: v for k, v in over.items() if k != "knots"})
    knots = over.get("knots", {})
    if not isinstance(knots, dict):
        raise ConfigError(f"{where}.knots: must map knot names to fields, got {knots!r}")
    names = [k.get("name") for k in hull["knots"]]
    for name, fields in knots.items():
        if name not in names:
            raise ConfigError(f"{where}.knots.{name}: no such knot, the hull has {names}")
        if not isinstance(fields, dict):
            raise ConfigError(f"{where}.knots.{name}: must be a mapping, got {fields!r}")
    out["knots"] = [deep_merge(k, knots.get(k["name"], {})) for k in hull["knots"]]
    return dict(out)


def _paper(data: Any, where: str) -> dict[str, Any]:
    f = Fields(data if data is not None else {}, where)
    out: dict[str, Any] = {}
    for key in (*SIDES, "total"):
        if f.has(key):
            counts = f.vector(key, 2)
            if not 0 <= counts[0] <= counts[1] or counts[1] < 1:
                raise ConfigError(f"{f.where(key)}: must be [successes, trials], got {counts.tolist()}")
            out[key] = (int(counts[0]), int(counts[1]))
    if f.has("rate"):
        out["rate"] = f.number("rate", minimum=0.0, maximum=1.0)
    if f.has("difference"):
        out["difference"] = f.number("difference", minimum=-1.0, maximum=1.0)
    f.done()
    return out


def load_study(path: str | Path, trials: int | None = None, seed: int = 0) -> Study:
    """Read and validate a study file; every error names the field."""
    file = Path(path)
    f = Fields(load_mapping(file), "")
    name = file.stem
    title = str(f.raw("title", name))
    reference = str(f.raw("scenario"))
    scenario_file = SHIPPED.get(reference, file.parent / reference)
    if not scenario_file.exists():
        raise ConfigError(f"scenario: no such scenario {reference!r} (shipped: {list(SHIPPED)})")
    count = f.number("trials", minimum=1)
    if count != int(count):
        raise ConfigError(f"trials: must be a whole number, got {count!r}")
    per_cell = int(count) if trials is None else trials
    if per_cell < 1:
        raise ConfigError(f"trials: must be >= 1, got {per_cell}")
    base = deep_merge(load_mapping(scenario_file), _mapping(f, "overrides"))
    cells_data = _mapping(f, "cells")
    if not cells_data:
        raise ConfigError("cells: a study needs at least one cell")
    f.done()
    cells = []
    for cell_name, raw in cells_data.items():
        where = f"cells.{cell_name}"
        c = Fields(raw if raw is not None else {}, where)
        data = deep_merge(base, _mapping(c, "overrides"))
        hull = _mapping(c, "hull")
        paper = _paper(c.raw("paper", {}), f"{where}.paper")
        c.done()
        try:
            if hull:
                data = deep_merge(
                    data, {"controller": {"finger_flow": {"hull": _hull_over(data, hull, f"{where}.hull")}}}
                )
            scenario = scenario_from_dict(data, scenario_file.parent, f"{name}_{cell_name}")
        except ConfigError as error:
            raise ConfigError(f"{where}: {error}") from error
        cells.append(Cell(cell_name, scenario.with_trials(trials=per_cell, seed=seed), paper))
    return Study(name=name, title=title, trials=per_cell, cells=tuple(cells))


def _hull_over(scenario: dict[str, Any], over: dict[str, Any], where: str) -> dict[str, Any]:
    """The robot's hull file (or the scenario's hull mapping) with ``over`` applied."""
    from fingerflow.robots.load import load_spec

    robot_field = scenario.get("robot", "neodavid")
    robot = load_spec(str(robot_field.get("name", "neodavid") if isinstance(robot_field, dict) else robot_field))
    own = load_mapping(robot.finger_flow_file)
    hull = scenario.get("controller", {}).get("finger_flow", {}).get("hull", own.get("hull"))
    if isinstance(hull, str):
        hull = load_mapping(robot.folder / hull)
    if not isinstance(hull, dict):
        raise ConfigError(f"{where}: the robot's hull is not a file or a mapping, got {hull!r}")
    return merge_hull(hull, over, where)


def _mapping(f: Fields, key: str) -> dict[str, Any]:
    raw = f.raw(key, {})
    if raw is None:
        return {}
    if not isinstance(raw, dict):
        raise ConfigError(f"{f.where(key)}: must be a mapping, got {raw!r}")
    return dict(raw)


def cell_figures(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """A cell's successes (held grasps) and trials, overall and by start side, with the 95 %
    interval, and its grasps (confirmed within 8 cm of ``x*``, Table 2's criterion) the same way."""
    wins = sum(1 for r in rows if r["outcome"] == "success")
    grasped = sum(1 for r in rows if r.get("grasped"))
    failures: dict[str, int] = {}
    for r in rows:
        if r["outcome"] != "success":
            failures[r["outcome"]] = failures.get(r["outcome"], 0) + 1
    out: dict[str, Any] = {
        "successes": wins,
        "trials": len(rows),
        "success_rate": wins / len(rows) if rows else 0.0,
        "ci95": list(wilson_interval(wins, len(rows))),
        "grasped": grasped,
        "grasped_ci95": list(wilson_interval(grasped, len(rows))),
        "failures": dict(sorted(failures.items())),
    }
    for side in SIDES:
        chosen = [r for r in rows if r.get("side") == side]
        out[side] = {
            "successes": sum(1 for r in chosen if r["outcome"] == "success"),
            "grasped": sum(1 for r in chosen if r.get("grasped")),
            "trials": len(chosen),
        }
    return out


def paired_tests(first: list[dict[str, Any]], second: list[dict[str, Any]]) -> dict[str, Any]:
    """McNemar's test of two cells on the trials both ran, for grasps and held grasps."""
    a = {int(r["trial"]): r for r in first}
    b = {int(r["trial"]): r for r in second}
    common = sorted(set(a) & set(b))
    out: dict[str, Any] = {"pairs": len(common)}
    for key, won in (("grasped", lambda r: bool(r.get("grasped"))), ("held", lambda r: r["outcome"] == "success")):
        out[key] = mcnemar([won(a[k]) for k in common], [won(b[k]) for k in common])
    return out


def _count(cell: dict[str, Any]) -> str:
    return f"{cell['successes']}/{cell['trials']}"


def markdown_table(figures: dict[str, Any], cells: list[str]) -> str:
    """A study's cells beside the paper's: successes by side, rate and 95 % interval,
    failure classes (the table ``docs/results.md`` quotes)."""
    lines = [
        "| cell | dorsal | palmar | total | rate (95 % CI) | grasped (95 % CI): dorsal, palmar | "
        "McNemar p vs the cell above (grasped, held) | paper | failures |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for name in cells:
        c = figures[name]
        low, high = c["ci95"]
        paper = c["paper"]
        said = [f"{_count(paper[k])} {k}" for k in (*SIDES, "total") if k in paper]
        if "rate" in paper:
            said.append(f"{paper['rate']:.0%}")
        if "difference" in paper:
            said.append(f"{paper['difference']:+.0%} vs original")
        ours = f"{c['success_rate']:.1%} ({low:.0%}-{high:.0%})"
        if "difference" in c:
            ours += f", {c['difference']:+.1%}"
        failures = ", ".join(f"{k} {v}" for k, v in sorted(c["failures"].items(), key=lambda kv: -kv[1]))
        g_low, g_high = c["grasped_ci95"]
        grasped = (
            f"{c['grasped']}/{c['trials']} ({g_low:.0%}-{g_high:.0%}): "
            f"{c['dorsal']['grasped']}/{c['dorsal']['trials']}, {c['palmar']['grasped']}/{c['palmar']['trials']}"
        )
        paired = c.get("vs_previous")
        versus = f"{paired['grasped']['p']:.2g}, {paired['held']['p']:.2g}" if paired else ""
        lines.append(
            f"| {name} | {_count(c['dorsal'])} | {_count(c['palmar'])} | {_count(c)} | {ours} | {grasped} | "
            f"{versus} | {'; '.join(said)} | {failures} |"
        )
    return "\n".join(lines)


def run_study(
    name: str,
    out: Path,
    trials: int | None = None,
    seed: int = 0,
    workers: int = 1,
    progress: bool = True,
    engine: Engine | None = None,
    cells: Sequence[str] | None = None,
) -> dict[str, Any]:
    """Run (or resume) every cell of a study (``name``: a shipped one, or a study file), or
    the named ``cells`` in the file's order, each compared with the one before it among them,
    into ``out/<cell>``; return each cell's figures beside the paper's, and write them to
    ``out/study.json`` and ``out/study.md`` with a Fig. 28-style scatter of every cell
    (``out/outcomes.png``). A cell's ``wall_s`` is this call's time on it (a resumed cell
    counts only the trials run now)."""
    if name in STUDIES:
        path = STUDIES[name]
    elif Path(name).is_file():
        path = Path(name)
    else:
        raise ValueError(f"study {name!r}: no such file, nor a shipped study (shipped: {', '.join(STUDIES)})")
    study = load_study(path, trials, seed)
    name = study.name
    if cells is not None:
        names = [c.name for c in study.cells]
        unknown = [c for c in cells if c not in names]
        if unknown or not cells:
            raise ValueError(f"--cells: study {name!r} has the cells {names}, got {list(cells)}")
        study = replace(study, cells=tuple(c for c in study.cells if c.name in cells))
    figures: dict[str, Any] = {"study": name, "title": study.title, "seed": seed, "trials_per_cell": study.trials}
    all_rows: dict[str, list[dict[str, Any]]] = {}
    for cell in study.cells:
        if progress:
            sys.stderr.write(f"{name} / {cell.name}\n")
        started = time.perf_counter()
        scenario = cell.scenario.with_trials(output=out / cell.name)
        run_scenario(scenario, workers=workers, progress=progress, engine=engine)
        rows = [r for r in ResultsFile(scenario.output / "results.jsonl").rows() if r["trial"] < study.trials]
        all_rows[cell.name] = rows
        paper = {k: ({"successes": v[0], "trials": v[1]} if isinstance(v, tuple) else v) for k, v in cell.paper.items()}
        figures[cell.name] = {**cell_figures(rows), "paper": paper, "wall_s": time.perf_counter() - started}
    baseline = study.cells[0].name
    for before, cell in zip(study.cells, study.cells[1:], strict=False):  # each cell against the one before
        figures[cell.name]["vs_previous"] = {
            "cell": before.name,
            **paired_tests(all_rows[before.name], all_rows[cell.name]),
        }
    if any("difference" in c.paper for c in study.cells):  # Table 4: each hull against the first cell
        for cell in study.cells:
            figures[cell.name]["difference"] = figures[cell.name]["success_rate"] - figures[baseline]["success_rate"]
    out.mkdir(parents=True, exist_ok=True)
    (out / "study.json").write_text(json.dumps(figures, indent=2, sort_keys=True) + "\n")
    (out / "study.md").write_text(markdown_table(figures, [c.name for c in study.cells]) + "\n")
    from fingerflow.scenarios.plots import plot_study

    plot_study(out / "outcomes.png", all_rows, study.title)
    return figures
