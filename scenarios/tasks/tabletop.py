"""Experiment 1 (Sec. 6.1): a bottle standing on a table, on a 9 x 9 grid at three heights."""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any, ClassVar

import numpy as np
from fingerflow.robots.scene import Table
from fingerflow.scenarios.task import Draw, Placement, Task, register, upright

from fingerflow._checks import FloatArray


@register
class Tabletop(Task):
    kind = "tabletop"
    setup_defaults: ClassVar[dict[str, Any]] = {
        "table_heights": [0.9, 1.0, 1.1],  # Sec. 6.1
        "grid": 9,  # 9 x 9 positions on the table
        "grid_span": 0.3,  # half-width of the grid [m]
        "table_centre": [0.45, 0.05],  # [m] in the world, in reach of the right arm
        "start_distance": [0.25, 0.45],  # hand-object distance at the start [m]
    }

    def place(self, draw: Draw) -> Placement | str:
        scenario, rng, hand, centre, bottle = draw.scenario, draw.rng, draw.hand, draw.centre, draw.bottle
        setup = scenario.setup
        heights = setup["table_heights"]
        height = float(heights[draw.trial % len(heights)])
        cells, span = setup["grid"], setup["grid_span"]
        i, j = rng.integers(cells), rng.integers(cells)
        grid = np.linspace(-span, span, cells)
        cx, cy = setup["table_centre"]
        centre = np.array([cx + grid[i], cy + grid[j], height + bottle.height / 2])
        table = Table(position=(float(cx), float(cy)), height=height)
        # the square grid's corners lie off the round top from grid_span 0.265 m (before 0.26.0 a
        # bottle drawn there stood with its centre past the table's edge)
        if math.hypot(grid[i], grid[j]) > table.radius - bottle.radius:
            return "grid cell off the round table's top (setup.grid_span)"
        x_hand = hand[:3, :3].T @ (centre - hand[:3, 3])
        low, high = setup["start_distance"]
        if not low <= float(np.linalg.norm(x_hand - draw.attractor)) <= high:
            return (
                "hand-object distance outside setup.start_distance (object placed by setup.table_centre and "
                "setup.grid_span)"
            )
        if not 0.6 < table.height < 1.3:
            return "table not 0.6-1.3 m high (setup.table_heights)"
        side = "palmar" if x_hand[2] > 0 else "dorsal"
        return Placement(
            bottle=replace(bottle, position=tuple(centre + np.array([0, 0, 1e-4]))), table=table, side=side
        )

    def knocked_over(self, pose: FloatArray) -> bool:
        return not upright(pose)
