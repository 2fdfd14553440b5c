"""Stream running trials to a live meshcat viewer (``fingerflow run SCENARIO --viz``).

A frame costs 15 ms (one ZMQ round trip per robot link) to 110 ms (with the hull's mesh and
the flow lines), far more than a control tick, so frames are sent on a budget: at most
``rate`` frames per simulated second, and only while the time spent drawing stays below
``budget`` of the wall time since the trial started. The simulation slows by about that
share plus each trial's set-up (its table and object; the robot is loaded once).
"""

from __future__ import annotations

import time
from typing import Any

import meshcat
from fingerflow.viz.scene import State, TrialScene
from fingerflow.viz.window import live


class LiveView:
    """An observer for :func:`fingerflow.scenarios.trial.run_trial`."""

    def __init__(
        self,
        spec: Any,
        rate: float = 30.0,
        budget: float = 0.04,
        shapes_every: int = 10,
        hidden: tuple[str, ...] = (),
        vis: meshcat.Visualizer | None = None,
    ) -> None:
        if not rate > 0 or not 0 < budget < 1 or shapes_every < 1:
            raise ValueError(
                f"live view needs rate > 0, 0 < budget < 1, shapes_every >= 1; got {rate}, {budget}, {shapes_every}"
            )
        self.spec, self.rate, self.budget, self.shapes_every, self.hidden = spec, rate, budget, shapes_every, hidden
        self.vis = vis if vis is not None else live()
        self.scene: TrialScene | None = None
        self.frames = 0
        self.spent = 0.0  # [s] of wall time spent drawing in this trial
        self.spent_total = 0.0  # [s] over every trial
        self.wall_total = 0.0  # [s] of wall time over every trial
        self._started = 0.0
        self._next = 0.0
        self._trial_frames = 0

    def url(self) -> str:
        return str(self.vis.url())

    def __call__(self, state: dict[str, Any]) -> None:
        t = float(state["t"])
        now = time.perf_counter()
        if self.scene is None or t == 0.0:  # a new trial: its own table and object
            if self.scene is not None:
                self.wall_total += now - self._started
            scene = state["scene"]
            if self.scene is None:  # the robot's visuals are loaded once, for every trial
                self.scene = TrialScene(
                    self.vis, self.spec, state["finger_flow"], scene.bottle, scene.table, self.hidden
                )
            else:
                self.scene.restart(state["finger_flow"], scene.bottle, scene.table)
            self.scene.draw_static()
            self.scene.look_at(state["object"][:3, 3])
            now = time.perf_counter()  # setting a trial up is not streaming
            self._started, self._next, self.spent, self._trial_frames = now, 0.0, 0.0, 0
        if t < self._next or self.spent > self.budget * (now - self._started):
            return
        self._next = t + 1.0 / self.rate
        drawn = State(state["q"], state["hand"], state["object"], state["x"], state["twist"])
        self.scene.place(self.vis, drawn)
        if self._trial_frames % self.shapes_every == 0:
            self.scene.draw_shapes(drawn)
        else:
            self.scene.extend_trail(drawn.x)
        self.frames += 1
        self._trial_frames += 1
        cost = time.perf_counter() - now
        self.spent += cost
        self.spent_total += cost

    def finish(self) -> None:
        """Count the last trial's wall time (call after the run)."""
        if self.scene is not None:
            self.wall_total += time.perf_counter() - self._started
