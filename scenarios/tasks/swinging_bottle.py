"""Experiment 2 (Sec. 6.2): a bottle swinging on a rope, pushed at random times until the
grasp is confirmed; then the pushes stop and, ``release_delay`` later, the rope is unhooked.

The experiment ends in the grasp (the paper restarts after each one, Sec. 6.2); the pour that
follows checks the grip, and a rope still hooked to its anchor 0.5 m above the bottle would
pull the bottle out of a hand moving to the pouring posture (docs/results.md, version 0.8.0),
as the handover's human lets go of the bottle (scenarios/tasks/handover.py).

The bottle starts where the arm can hold it at the grasp pose, and so does its rest under the
anchor, about which it swings (``Placement.also_held``; Sec. 6: "always within the reachable
space of the robot")."""

from __future__ import annotations

from dataclasses import replace
from typing import Any, ClassVar

import numpy as np
from fingerflow.scenarios.task import Draw, Episode, Placement, Task, register

from fingerflow._checks import FloatArray


@register
class SwingingBottle(Task):
    kind = "swinging_bottle"
    setup_defaults: ClassVar[dict[str, Any]] = {
        "rope_length": 0.5,  # [m]
        "max_speed": 0.8,  # disturbances keep the bottle below this speed [m/s]
        "push_interval": [0.5, 1.5],  # time between pushes [s]
        "start_distance": [0.3, 0.45],
        "release_delay": 0.2,  # the rope is unhooked this long after the grasp is confirmed [s]
    }

    def place(self, draw: Draw) -> Placement | str:
        scenario, rng, centre, bottle = draw.scenario, draw.rng, draw.centre, draw.bottle
        setup = scenario.setup
        top = centre + np.array([0, 0, bottle.height / 2])
        anchor = top + np.array([*rng.normal(size=2) * 0.1, setup["rope_length"]])
        pushes: list[tuple[float, FloatArray]] = []
        t = 0.0
        while t < scenario.duration:
            t += rng.uniform(*setup["push_interval"])
            kick = rng.normal(size=3) * np.array([1.0, 1.0, 0.2])
            pushes.append((t, kick / np.linalg.norm(kick) * rng.uniform(0.2, 1.0) * setup["max_speed"]))
        if not 0.7 < centre[2] < 1.5:
            return "object not 0.7-1.5 m above the floor (setup.start_distance)"
        length = float(np.linalg.norm(anchor - top))
        hung = replace(bottle, position=tuple(centre), rope_anchor=tuple(anchor), rope_length=length)
        # the middle of its swing: the rest under the anchor, where the rope hangs straight
        rest = anchor - np.array([0.0, 0.0, length + bottle.height / 2])
        return Placement(bottle=hung, pushes=pushes, also_held=((rest, "where it hangs at rest: setup.rope_length"),))

    def disturb(self, episode: Episode, t: float, speed: float, confirmed: float | None) -> None:
        scenario = episode.scenario
        if confirmed is not None:  # the grasp ends the disturbances; then the rope lets go
            if not episode.released and t >= confirmed + scenario.setup["release_delay"]:
                episode.plant.unhook("rope")
                episode.released = True
            return
        pushes = episode.pushes
        while pushes and pushes[0][0] <= t:  # a push due while the bottle is at its top speed is skipped
            kick = pushes.pop(0)[1]
            if speed < scenario.setup["max_speed"]:
                episode.plant.push(kick)
