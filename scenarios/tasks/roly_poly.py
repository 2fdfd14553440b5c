"""The simulation study (Sec. 6.4): a roly-poly cylinder on a small pedestal, given a random
horizontal velocity, rocking and righting itself."""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any, ClassVar

import numpy as np
from fingerflow.robots.scene import Table
from fingerflow.scenarios.task import Draw, Placement, Task, register, upright

from fingerflow._checks import FloatArray


@register
class RolyPoly(Task):
    kind = "roly_poly"
    setup_defaults: ClassVar[dict[str, Any]] = {
        "side": "both",  # palmar | dorsal | both (the hand's side facing the object at the start)
        "initial_speed": [0.1, 0.4],  # horizontal speed given to the cylinder [m/s]
        "start_distance": [0.25, 0.4],
        # where in {H} the object starts: anywhere on the chosen side; "cone": in D_0, the cone
        # above the palm where the flow is linear (Table 3); "thumb": outside D_0 within
        # thumb_sector [deg] of the hull's thumb knot, where the reach risks a thumb
        # collision (Table 4). Both are judged on the robot's own hull in the hand cage.
        "start_region": "any",
        "thumb_sector": 45.0,
        # a pedestal under the cylinder, at the height of its base [m], twice the cylinder's
        # radius: the arm holding the grasp pose must clear it (scenarios/start.py checks
        # SUPPORT_CLEARANCE). At 0.1 m the forearm at the grasp posture passed 2.4 mm above its
        # rim and the servo arm ran into it on the way in every sampled failure (docs/results.md)
        "table_radius": 0.06,
        # where the cylinder's centre stands [m] (world): "a cylindrical object is placed on a
        # tabletop ... we initialize the robot hand at various positions around" it (Sec. 6.4);
        # a place where the arm holds it at the grasp pose well inside its joint limits
        "object_centre": [0.35, -0.45, 1.34],
    }
    choices: ClassVar[dict[str, tuple[str, ...]]] = {
        "side": ("palmar", "dorsal", "both"),
        "start_region": ("any", "cone", "thumb"),
    }
    # a cylinder on a hemispherical base with its centre of mass below the hemisphere's centre
    # (1.5 cm above its bottom), so a push makes it rock and it rights itself instead of
    # toppling (the paper gives no dimensions; these are ours)
    object_defaults: ClassVar[dict[str, float]] = {
        "radius": 0.03,
        "height": 0.2,
        "mass": 0.4,
        "friction": 0.8,
        "com_offset": -0.085,
        "round_base": 1,
    }

    def place(self, draw: Draw) -> Placement | str:
        scenario, rng, centre, bottle = draw.scenario, draw.rng, draw.centre, draw.bottle
        table = self.support(scenario, centre)
        if not 0.6 < table.height < 1.3:
            return "object's base not 0.6-1.3 m above the floor (setup.start_distance)"
        angle = rng.uniform(0, 2 * np.pi)
        speed = rng.uniform(*scenario.setup["initial_speed"])
        velocity = speed * np.array([math.cos(angle), math.sin(angle), 0.0])
        placed = replace(bottle, position=tuple(centre + np.array([0, 0, 1e-4])))
        return Placement(bottle=placed, table=table, velocity=velocity)

    def object_centre(self, scenario: Any) -> FloatArray | None:
        return np.asarray(scenario.setup["object_centre"], dtype=float)

    def support(self, scenario: Any, centre: FloatArray) -> Table:
        """The pedestal: centred under the cylinder, its top at the cylinder's base."""
        height = float(centre[2] - scenario.bottle.height / 2)
        radius = scenario.setup["table_radius"]
        return Table(position=(float(centre[0]), float(centre[1])), height=height, radius=radius)

    def knocked_over(self, pose: FloatArray) -> bool:
        return not upright(pose)
