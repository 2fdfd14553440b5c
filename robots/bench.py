"""``fingerflow robot bench``: the cost of one plant step and of the controller's kinematics.

* ``mj_step`` of the robot with a table and a bottle standing on it (the contacts of
  Exp. 1), at the robot's plant timestep;
* Pinocchio forward kinematics of every frame plus the ``{H}`` frame Jacobian on the
  reduced model (what the differential IK needs every tick).

Each figure is the median over ``repeats`` batches, in microseconds per call.
"""

from __future__ import annotations

import time
from typing import Any

import mujoco
import numpy as np
from fingerflow.robots.check import random_configurations
from fingerflow.robots.pinocchio_model import PinocchioRobot
from fingerflow.robots.plant import Plant
from fingerflow.robots.scene import GraspObject, Scene, Table
from fingerflow.robots.spec import RobotSpec


def bench_robot(spec: RobotSpec, steps: int = 2000, calls: int = 2000, repeats: int = 5) -> dict[str, Any]:
    hand = PinocchioRobot(spec).frame_pose(spec.home(), "hand")
    table = Table(position=(float(hand[0, 3]) + 0.35, float(hand[1, 3])), height=float(hand[2, 3]) - 0.2)
    bottle = GraspObject(position=(table.position[0], table.position[1], table.height + 0.15 + 1e-4))
    plant = Plant(spec, Scene(table=table, bottle=bottle))
    zero = np.zeros(len(spec.arm_active))
    cage = spec.finger_configuration("hand_cage")
    plant.step(zero, cage, steps=200)  # let the bottle settle on the table, clear of the hand
    step_us = []
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(steps):
            mujoco.mj_step(plant.model, plant.data)
        step_us.append((time.perf_counter() - start) / steps * 1e6)
    contacts = int(plant.data.ncon)
    standing = abs(float(plant.body_pose("bottle")[2, 3]) - bottle.position[2]) < 0.01

    robot = PinocchioRobot(spec)
    qs = [robot.to_reduced(q) for q in random_configurations(robot, calls, np.random.default_rng(0))]
    kin_us = []
    for _ in range(repeats):
        start = time.perf_counter()
        for q in qs:
            robot.forward(q, reduced=True)
            robot.jacobian(q, "hand", reduced=True)
        kin_us.append((time.perf_counter() - start) / calls * 1e6)
    return {
        "robot": spec.name,
        "timestep_s": plant.timestep,
        "mj_step_us_median": float(np.median(step_us)),
        "mj_step_realtime_factor": float(plant.timestep * 1e6 / np.median(step_us)),
        "contacts": contacts,
        "bottle_standing": standing,
        "bodies": int(plant.model.nbody),
        "geoms": int(plant.model.ngeom),
        "pinocchio_fk_jacobian_us_median": float(np.median(kin_us)),
        "repeats": repeats,
    }
