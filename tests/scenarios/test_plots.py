"""Run and study plots (scenarios/plots.py) stay readable from 1 trial to 300."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from fingerflow.scenarios.plots import SPAN, plot_study, start_limits


def _rows(count: int, seed: int = 0) -> list[dict[str, object]]:
    rng = np.random.default_rng(seed)
    outcomes = ["success", "dropped", "finger_collision", "timeout"]
    return [
        {"trial": k, "outcome": outcomes[k % 4], "start_x": rng.uniform(-0.4, 0.4, 3).tolist()} for k in range(count)
    ]


def test_one_trial_and_three_hundred_draw_on_the_same_axes() -> None:
    """Issue 16: a study's outcomes.png with few trials had squashed axes."""
    assert start_limits(_rows(1)) == start_limits(_rows(300)) == SPAN
    far = _rows(2)
    far[0]["start_x"] = [0.9, 0.0, 0.0]
    assert start_limits(far) > 0.9
    assert start_limits([]) == SPAN


def test_a_study_plot_wraps_its_cells(tmp_path: Path) -> None:
    import matplotlib.image

    one = plot_study(tmp_path / "one.png", {"a": _rows(1)})
    many = plot_study(tmp_path / "many.png", {f"c{i}": _rows(300, i) for i in range(9)})
    h1, w1 = matplotlib.image.imread(one).shape[:2]
    h9, w9 = matplotlib.image.imread(many).shape[:2]
    assert w9 <= 4.5 * w1 and h9 >= 2.5 * h1  # four a row, three rows, not nine side by side
