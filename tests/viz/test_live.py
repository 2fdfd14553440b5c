"""The live view's frame budget, on a fake clock and a fake scene (no meshcat, no timing of
this machine): frames at most ``rate`` per simulated second, and drawing at most ``budget``
of the wall time since the trial started (give or take the one frame that crossed it)."""

from __future__ import annotations

from types import SimpleNamespace
from typing import Any

import numpy as np
import pytest
from fingerflow.viz import live


class _Clock:
    def __init__(self) -> None:
        self.now = 0.0

    def __call__(self) -> float:
        return self.now


class _Scene:
    """Stands in for the trial's meshcat scene: each placed frame costs ``cost`` seconds of the clock."""

    cost = 0.0
    clock: _Clock

    def __init__(self, *args: Any) -> None:
        pass

    def restart(self, *args: Any) -> None:
        pass

    def draw_static(self) -> None:
        pass

    def look_at(self, where: Any) -> None:
        pass

    def place(self, vis: Any, state: Any) -> None:
        self.clock.now += self.cost

    def draw_shapes(self, state: Any) -> None:
        pass

    def extend_trail(self, x: Any) -> None:
        pass


@pytest.mark.parametrize(("cost", "tick_wall"), [(0.05, 0.001), (0.0005, 0.001), (0.5, 0.0002)])
def test_frames_keep_to_the_rate_and_the_budget(monkeypatch: pytest.MonkeyPatch, cost: float, tick_wall: float) -> None:
    clock = _Clock()
    monkeypatch.setattr("fingerflow.viz.live.time.perf_counter", clock)
    monkeypatch.setattr(live, "TrialScene", _Scene)
    _Scene.cost, _Scene.clock = cost, clock
    view = live.LiveView(spec=None, rate=30.0, budget=0.04, vis=SimpleNamespace())
    scene = SimpleNamespace(bottle=None, table=None)
    for trial in range(2):
        start_frames = view.frames
        for k in range(3000):  # 3 simulated seconds at 1 kHz, each tick tick_wall of wall time
            t = k * 0.001
            clock.now += tick_wall
            state = {"t": t, "q": np.zeros(3), "hand": np.eye(4), "object": np.eye(4), "x": np.zeros(3),
                     "twist": None, "scene": scene, "finger_flow": None}  # fmt: skip
            view(state)
            elapsed = clock.now - view._started
            assert view.spent <= view.budget * elapsed + cost + 1e-12  # one frame may cross the budget
        frames = view.frames - start_frames
        assert 1 <= frames <= 30 * 3 + 1, (trial, frames)
    view.finish()
    assert view.spent_total <= view.budget * view.wall_total + 2 * cost + 1e-9
    if cost <= view.budget / 30.0 * 0.5:  # cheap frames: the rate alone limits them
        assert view.frames >= 2 * 30 * 3 - 2
