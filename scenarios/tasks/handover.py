"""Experiment 3 (Sec. 6.3): a human hands the bottle over (cooperative) or keeps it away
(adversarial); the human's hand is a mocap body holding the bottle by a weld."""

from __future__ import annotations

from dataclasses import replace
from typing import Any, ClassVar

import numpy as np
from fingerflow.scenarios.task import Draw, Episode, Placement, Task, object_in_world, register

from fingerflow._checks import FloatArray


@register
class Handover(Task):
    kind = "handover"
    setup_defaults: ClassVar[dict[str, Any]] = {
        "mode": "cooperative",  # cooperative | adversarial
        # the human lets go this long after the grasp is confirmed [s]: at once, as the pour starts
        # then. The human's hand is a weld on a mocap body, as stiff as the world: a pour begun
        # while it still holds pulls the bottle out of the robot's hand (0.2 s, before 0.19.0: 3
        # of the cooperative handover's 6 drops on seed 0, 2 of 4 on seed 1; docs/results.md)
        "release_delay": 0.0,
        "evasion_speed": 0.3,  # adversarial moves [m/s]
        "start_distance": [0.3, 0.45],
    }
    choices: ClassVar[dict[str, tuple[str, ...]]] = {"mode": ("cooperative", "adversarial")}

    def place(self, draw: Draw) -> Placement | str:
        scenario, rng, hand, centre, bottle = draw.scenario, draw.rng, draw.hand, draw.centre, draw.bottle
        setup = scenario.setup
        goal = object_in_world(hand, draw.attractor + np.array([0.0, 0.0, 0.08]))
        speed = 0.15 if setup["mode"] == "cooperative" else setup["evasion_speed"]
        path: list[tuple[float, FloatArray]] = []
        t, here = 0.0, centre.copy()
        while t < scenario.duration:
            spread = 0.01 if setup["mode"] == "cooperative" else 0.12
            target = goal + rng.normal(size=3) * spread
            t += max(0.3, float(np.linalg.norm(target - here)) / speed)
            path.append((t, target))
            here = target
        if not 0.7 < centre[2] < 1.5:
            return "object not 0.7-1.5 m above the floor (setup.start_distance)"
        return Placement(
            bottle=replace(bottle, position=tuple(centre)),
            holder_path=path,
            scene_options={"holder": True},
            also_held=((goal, "where the human brings it, 8 cm in front of the start hand's x*"),),
        )

    def disturb(self, episode: Episode, t: float, speed: float, confirmed: float | None) -> None:
        scenario = episode.scenario
        plant = episode.plant
        if confirmed is not None and not episode.released and t >= confirmed + scenario.setup["release_delay"]:
            plant.release("hold")
            episode.released = True
        while episode.holder_path and episode.holder_path[0][0] <= t:
            episode.holder_target = episode.holder_path.pop(0)[1]
        plant.move_mocap("holder", episode.holder_target, 0.3 * episode.dt)
