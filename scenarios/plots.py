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


def plot_run(folder: Path, rows: list[dict[str, Any]], attractor_height: float = 0.02) -> list[Path]:
    """Write the run's plots into ``folder``; return their paths."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    written = []
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.5))
    for outcome, colour in COLOURS.items():
        chosen = np.array([r["start_x"] for r in rows if r["outcome"] == outcome]).reshape(-1, 3)
        if len(chosen):
            axes[0].scatter(chosen[:, 0], chosen[:, 2], s=14, c=colour, label=f"{outcome} ({len(chosen)})")
            axes[1].scatter(chosen[:, 0], chosen[:, 1], s=14, c=colour)
    for ax, (a, b) in zip(axes, (("x1", "x3"), ("x1", "x2")), strict=True):
        ax.plot([0], [attractor_height if b == "x3" else 0.0], "k*", markersize=10)
        ax.axhline(0.0, color="k", lw=0.5)
        ax.set_xlabel(f"{a} [m]")
        ax.set_ylabel(f"{b} [m]")
        ax.set_aspect("equal")
    axes[0].set_title("object start in {H} (x3 > 0: palmar)")
    axes[0].legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    path = folder / "outcomes.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    written.append(path)

    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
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
        top.plot(t, distance, color=colour, lw=0.8, alpha=0.7)
        bottom.plot(t, speed, color=colour, lw=0.8, alpha=0.7)
    top.set_ylabel("|x - x*| [m]")
    bottom.set_ylabel("object speed [m/s]")
    bottom.set_xlabel("time from grasp confirmation [s] (from the start if none)")
    fig.tight_layout()
    path = folder / "distance.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    written.append(path)
    return written


def plot_study(path: Path, cells: dict[str, list[dict[str, Any]]], title: str = "") -> Path:
    """One Fig. 28-style panel per cell: each trial's object start in the start hand frame
    (x1-x3 plane, x3 > 0 palmar), coloured by outcome."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = max(len(cells), 1)
    fig, axes = plt.subplots(1, n, figsize=(3.6 * n, 3.9), sharex=True, sharey=True, squeeze=False)
    for ax, (name, rows) in zip(axes[0], cells.items(), strict=False):
        wins = sum(1 for r in rows if r["outcome"] == "success")
        for outcome, colour in COLOURS.items():
            chosen = np.array([r["start_x"] for r in rows if r["outcome"] == outcome]).reshape(-1, 3)
            if len(chosen):
                ax.scatter(chosen[:, 0], chosen[:, 2], s=10, c=colour, label=f"{outcome} ({len(chosen)})")
        ax.plot([0], [0], "k+", markersize=8)
        ax.axhline(0.0, color="k", lw=0.5)
        ax.set_title(f"{name}: {wins}/{len(rows)}", fontsize=9)
        ax.set_xlabel("x1 [m]")
        ax.set_aspect("equal")
        ax.legend(fontsize=6, loc="lower left")
    axes[0][0].set_ylabel("x3 [m]")
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
