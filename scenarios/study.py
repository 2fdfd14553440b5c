"""Studies: several scenarios (cells) run on the same starts and reported side by side with
the paper's numbers (``fingerflow study NAME``).

``table2`` (Sec. 6.4.1, Table 2): the roly-poly scenario with PBVS, open-loop FF and FF, the
same trials (so the same seeds and starts) for every method, split by the object's start
side. Each cell is an ordinary scenario run in its own folder, so a study resumes, runs in
parallel and keeps every finished trial like any ``fingerflow run``.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Any

from fingerflow.scenarios.run import run_scenario
from fingerflow.scenarios.spec import SHIPPED, Scenario, load_scenario

# The paper's Table 2: (successes, trials) by start side.
PAPER_TABLE2 = {
    "pbvs": {"dorsal": (0, 134), "palmar": (62, 160), "total": (62, 294)},
    "open_loop_ff": {"dorsal": (30, 134), "palmar": (49, 160), "total": (79, 294)},
    "ff": {"dorsal": (134, 134), "palmar": (159, 160), "total": (293, 294)},
}


def table2_cells(trials: int = 294, seed: int = 0) -> dict[str, Scenario]:
    """One roly-poly scenario per method, identical but for the controller."""
    base = load_scenario(SHIPPED["roly_poly"]).with_trials(trials=trials, seed=seed)
    return {kind: replace(base, controller=replace(base.controller, kind=kind)) for kind in PAPER_TABLE2}


STUDIES = {"table2": (table2_cells, PAPER_TABLE2)}


def run_study(
    name: str, out: Path, trials: int | None = None, seed: int = 0, workers: int = 1, progress: bool = True
) -> dict[str, Any]:
    """Run (or resume) every cell of a study into ``out/<cell>``; return each cell's
    successes and trials by side, with the paper's beside them."""
    if name not in STUDIES:
        raise ValueError(f"study must be one of {list(STUDIES)}, got {name!r}")
    make, paper = STUDIES[name]
    cells = make(seed=seed) if trials is None else make(trials=trials, seed=seed)
    figures: dict[str, Any] = {"study": name, "seed": seed}
    for cell, scenario in cells.items():
        summary = run_scenario(scenario.with_trials(output=out / cell), workers=workers, progress=progress)
        regions = summary["by_region"]
        figures[cell] = {
            "successes": summary["successes"],
            "trials": summary["trials"],
            "ci95": summary["ci95"],
            **{
                side: {
                    "successes": regions.get(side, {}).get("successes", 0),
                    "trials": regions.get(side, {}).get("trials", 0),
                }
                for side in ("dorsal", "palmar")
            },
            "paper": {side: {"successes": s, "trials": n} for side, (s, n) in paper[cell].items()},
        }
    return figures
