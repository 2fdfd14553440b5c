"""Plots of a run (matplotlib, files only):

* ``outcomes.png``: each trial's start position of the object in the start hand frame
  (x1-x3 and x1-x2 planes), coloured by outcome, as the paper's Fig. 28;
* ``distance.png``: object-attractor distance and object speed over time for every trial,
  aligned at the grasp confirmation where there is one, as the paper's Fig. 24.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

COLOURS = {
    "success": "tab:green",
    "dropped": "tab:orange",
    "false_confirmation": "tab:olive",
    "finger_collision": "tab:red",
    "knocked_away": "tab:purple",
    "lost_tracking": "tab:gray",
    "timeout": "tab:brown",
}


SPAN = 0.5  # [m] the least half-width of a start panel: the starts' shell (setup.start_distance)


def start_limits(rows: list[dict[str, Any]]) -> float:
    """Half-width [m] of the start panels: at least ``SPAN``, so that 1 trial or 300 draw on
    the same axes, wider only if a start lies beyond it."""
    starts = np.array([r["start_x"] for r in rows], dtype=float).reshape(-1, 3)
    far = float(np.abs(starts).max()) + 0.05 if len(starts) else 0.0
    return max(SPAN, far)


def _start_panel(ax: Any, rows: list[dict[str, Any]], plane: tuple[int, int], limit: float, size: float = 14) -> None:
    """Each trial's object start in the start hand frame on ``plane`` (indices of x), coloured
    by outcome, with x* and the palm plane; fixed limits and at most 5 ticks per axis."""
    from matplotlib.ticker import MaxNLocator

    a, b = plane
    for outcome, colour in COLOURS.items():
        chosen = np.array([r["start_x"] for r in rows if r["outcome"] == outcome], dtype=float).reshape(-1, 3)
        if len(chosen):
            ax.scatter(chosen[:, a], chosen[:, b], s=size, c=colour, label=f"{outcome} ({len(chosen)})")
    ax.plot([0], [0], "k+", markersize=8)
    ax.axhline(0.0, color="k", lw=0.5)
    ax.set_xlim(-limit, limit)
    ax.set_ylim(-limit, limit)
    ax.set_aspect("equal")
    ax.xaxis.set_major_locator(MaxNLocator(5))
    ax.yaxis.set_major_locator(MaxNLocator(5))
    ax.set_xlabel(f"x{a + 1} [m]")
    ax.set_ylabel(f"x{b + 1} [m]")


def plot_run(folder: Path, rows: list[dict[str, Any]], attractor_height: float = 0.02) -> list[Path]:
    """Write the run's plots into ``folder``; return their paths."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D

    written = []
    limit = start_limits(rows)
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.8))
    for ax, plane in zip(axes, ((0, 2), (0, 1)), strict=True):
        _start_panel(ax, rows, plane, limit)
    axes[0].plot([0], [attractor_height], "k*", markersize=10, label="x*")
    axes[0].set_title("object start in {H} (x3 > 0: palmar)")
    axes[1].set_title("seen from the palm")
    axes[0].legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    path = folder / "outcomes.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    written.append(path)

    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
    counts: dict[str, int] = {}
    for row in rows:
        file = folder / "trajectories" / f"trial_{row['trial']:05d}.npz"
        if not file.exists():
            continue
        data = np.load(file)
        t = data["t"] - (row["time_to_grasp"] or 0.0)
        x = data["x"]
        distance = np.linalg.norm(x - np.array([0.0, 0.0, attractor_height]), axis=1)
        positions = data["object"][:, :3, 3]
        speed = np.linalg.norm(np.gradient(positions, data["t"], axis=0), axis=1) if len(t) > 2 else np.zeros(len(t))
        colour = COLOURS.get(row["outcome"], "k")
        counts[row["outcome"]] = counts.get(row["outcome"], 0) + 1
        top.plot(t, distance, color=colour, lw=0.8, alpha=0.7)
        bottom.plot(t, speed, color=colour, lw=0.8, alpha=0.7)
    for ax in (top, bottom):
        ax.axvline(0.0, color="k", lw=0.6, ls="--")
    handles = [
        Line2D([], [], color=COLOURS.get(outcome, "k"), lw=1.5, label=f"{outcome} ({n})")
        for outcome, n in sorted(counts.items())
    ]
    handles.append(Line2D([], [], color="k", lw=0.6, ls="--", label="grasp confirmed (t = 0)"))
    top.legend(handles=handles, fontsize=7, loc="upper right")
    top.set_ylabel("|x - x*| [m]")
    top.set_title("object to x* in {H}, and the object's speed, per trial")
    bottom.set_ylabel("object speed [m/s]")
    bottom.set_xlabel("time from grasp confirmation [s] (from the start if none)")
    fig.tight_layout()
    path = folder / "distance.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    written.append(path)
    return written


def plot_study(path: Path, cells: dict[str, list[dict[str, Any]]], title: str = "") -> Path:
    """One Fig. 28-style panel per cell (up to 4 a row): each trial's object start in the
    start hand frame (x1-x3 plane, x3 > 0 palmar), coloured by outcome."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = max(len(cells), 1)
    columns = min(n, 4)
    lines = -(-n // columns)
    limit = max([start_limits(rows) for rows in cells.values()] + [SPAN])
    fig, axes = plt.subplots(lines, columns, figsize=(3.8 * columns, 4.0 * lines), squeeze=False)
    flat = list(axes.flat)
    for ax, (name, rows) in zip(flat, cells.items(), strict=False):
        wins = sum(1 for r in rows if r["outcome"] == "success")
        _start_panel(ax, rows, (0, 2), limit, size=10)
        ax.set_title(f"{name}: {wins}/{len(rows)} held", fontsize=9)
        ax.legend(fontsize=6, loc="lower left")
    for ax in flat[len(cells) :]:
        ax.set_visible(False)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
