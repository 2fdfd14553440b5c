"""A scenario kind as a task with hooks (after dm_control's composer ``Task``): what differs
between the tabletop, the swinging bottle, the handover and the roly-poly, and nothing else.

The trial's loop (``scenarios/trial.py``) is one for every kind; a kind only

* declares its ``setup`` fields and defaults (``setup_defaults``, ``choices`` for the text
  ones) and its object's defaults (``object_defaults``);
* places the object for a drawn start (:meth:`Task.place`): the table, the bottle, its
  initial velocity and the kind's scripted disturbances, or why the draw fails; a kind whose
  object stands at one place (:meth:`Task.object_centre`) has the hand drawn around it;
* disturbs the scene every control tick (:meth:`Task.disturb`: pushes, the human's hand);
* says whether the object was knocked over (:meth:`Task.knocked_over`).

A new kind is one new file: a subclass registered with :func:`register` (the shipped kinds are
in ``scenarios/tasks/``). Every hook draws from the trial's own generator, in a fixed order,
so a trial's row is the same whichever worker runs it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np

from fingerflow._checks import FloatArray

if TYPE_CHECKING:
    from fingerflow.robots.plant import Plant
    from fingerflow.robots.scene import GraspObject, Table
    from fingerflow.scenarios.spec import Scenario


@dataclass
class Placement:
    """Where a kind puts the object for a drawn start: ``bottle`` posed in the world, on
    ``table`` (if any), with its initial velocity [m/s], the scripted pushes ``(t [s], Δv
    [m/s])``, the holder's waypoints ``(t [s], position [m])``, extra scene options, and the
    start side when the kind decides it (the tabletop: the hand's side facing the table's
    object), and ``also_held``: other centres [m] (world) the object moves about at which the
    arm must be able to hold it too (the swinging bottle's rest under its anchor, the middle of
    its swing), each with the fields that put it there."""

    bottle: GraspObject
    table: Table | None = None
    velocity: FloatArray = field(default_factory=lambda: np.zeros(3))
    pushes: list[tuple[float, FloatArray]] = field(default_factory=list)
    holder_path: list[tuple[float, FloatArray]] = field(default_factory=list)
    scene_options: dict[str, Any] = field(default_factory=dict)
    side: str | None = None
    also_held: tuple[tuple[FloatArray, str], ...] = ()


def object_in_world(hand: FloatArray, x_hand: FloatArray) -> FloatArray:
    """A point ``x_hand`` [m] of the hand frame ``{H}`` at pose ``hand`` (4×4), in the world."""
    out: FloatArray = hand[:3, :3] @ x_hand + hand[:3, 3]
    return out


@dataclass(frozen=True)
class Draw:
    """A drawn start for a kind to place the object in: the scenario, the trial, its generator
    (draw from it in a fixed order), the start hand pose (4×4, world), the object's drawn
    centre [m] (world), the scenario's object and the attractor ``x*`` [m] in ``{H}``."""

    scenario: Scenario
    trial: int
    rng: np.random.Generator
    hand: FloatArray
    centre: FloatArray
    bottle: GraspObject
    attractor: FloatArray


@dataclass
class Episode:
    """What a kind's hooks may change during a trial: the plant, the pushes and the holder's
    waypoints still to come, where the holder is headed, whether it let go; with the scenario
    and the control period ``dt`` [s]."""

    scenario: Scenario
    plant: Plant
    dt: float
    pushes: list[tuple[float, FloatArray]]
    holder_path: list[tuple[float, FloatArray]]
    holder_target: FloatArray
    released: bool = False


# Every kind's start rule (scenarios/start.py): Sec. 6 places the bottle "always within the reachable
# space of the robot", for Finger Flow's fixed grasp pose the places where the arm puts x* on the
# object's centre with the object's axis within grasp_reach_axis_deg [deg] of ᴴR_d's, every joint
# grasp_reach_margin [rad] inside its limits. 29° and 0 rad are the rule every experiment was drawn
# with (until 0.25.0 one bound of 0.5 on the fit's whole residual, said to be 0.4°); 0.4° and the
# IK's 0.02 rad hold the pose itself, on which the 5 joints reach no place of the 0.9 m table
# (docs/results.md, version 0.26.0, "The start rule held exactly").
COMMON_SETUP: dict[str, float] = {"grasp_reach_axis_deg": 29.0, "grasp_reach_margin": 0.0}
SETUP_MAXIMA: dict[str, float] = {"grasp_reach_axis_deg": 180.0}  # a number field's upper bound, if any


class Task:
    """The hooks of a scenario kind (module docstring); the base class disturbs nothing."""

    kind: ClassVar[str] = ""
    setup_defaults: ClassVar[dict[str, Any]] = {}
    choices: ClassVar[dict[str, tuple[str, ...]]] = {}
    object_defaults: ClassVar[dict[str, float]] = {}

    def place(self, draw: Draw) -> Placement | str:
        """The object's placement for a drawn start, or the reason this draw fails (naming the
        fields that decide it)."""
        raise NotImplementedError

    def object_centre(self, scenario: Scenario) -> FloatArray | None:
        """Where the object stands at every start [m] (world), the hand drawn around it; ``None``
        (the default): the object is drawn around the hand's start."""
        return None

    def support(self, scenario: Scenario, centre: FloatArray) -> Table | None:
        """What the object stands on when its centre is at ``centre`` [m] (world), for a kind
        whose object stands at one place (:meth:`object_centre`); ``None``: nothing."""
        return None

    def disturb(self, episode: Episode, t: float, speed: float, confirmed: float | None) -> None:
        """Change the scene at ``t`` [s], the object at ``speed`` [m/s], the grasp confirmed at
        ``confirmed`` [s] (or not yet)."""

    def knocked_over(self, pose: FloatArray) -> bool:
        """Whether the object at ``pose`` (4×4) counts as knocked over."""
        return False


def upright(pose: FloatArray, tilt_deg: float = 60.0) -> bool:
    """Whether an object at ``pose`` (4×4) stands within ``tilt_deg`` of upright."""
    return bool(pose[2, 2] >= math.cos(math.radians(tilt_deg)))


TASKS: dict[str, Task] = {}


def register(task: type[Task]) -> type[Task]:
    """Make ``task`` the hooks of its kind (a class decorator)."""
    if not task.kind:
        raise ValueError(f"{task.__name__}: a task needs a kind")
    TASKS[task.kind] = task()
    return task


def task_for(kind: str) -> Task:
    """The registered task of ``kind`` (the shipped ones are registered on import)."""
    from fingerflow.scenarios import tasks  # noqa: F401 - registers the shipped kinds

    if kind not in TASKS:
        raise ValueError(f"kind: must be one of {list(TASKS)}, got {kind!r}")
    return TASKS[kind]
