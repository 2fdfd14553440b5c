"""Scenario kinds as tasks (scenarios/task.py): a new kind is one class, here in the test
folder alone, and the shared loop runs it."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Any, ClassVar

import numpy as np
import pytest
from fingerflow.robots.scene import Table
from fingerflow.scenarios.spec import kinds, scenario_from_dict
from fingerflow.scenarios.task import COMMON_SETUP, TASKS, Draw, Episode, Placement, Task, register, task_for
from fingerflow.scenarios.trial import run_trial


class StillOnAPedestal(Task):
    """A toy kind: the object stands still on a pedestal where the start puts it; the hook
    counts the ticks it was called on."""

    kind = "toy_still"
    setup_defaults: ClassVar[dict[str, Any]] = {"start_distance": [0.25, 0.35], "pedestal_radius": 0.05}
    ticks = 0

    def place(self, draw: Draw) -> Placement | str:
        scenario, centre, bottle = draw.scenario, draw.centre, draw.bottle
        base = float(centre[2] - bottle.height / 2)
        if not 0.6 < base < 1.3:
            return "pedestal not 0.6-1.3 m high (setup.start_distance)"
        table = Table(
            position=(float(centre[0]), float(centre[1])), height=base, radius=scenario.setup["pedestal_radius"]
        )
        return Placement(bottle=replace(bottle, position=tuple(centre + np.array([0, 0, 1e-4]))), table=table)

    def disturb(self, episode: Episode, t: float, speed: float, confirmed: float | None) -> None:
        type(self).ticks += 1


@pytest.fixture
def toy() -> Any:
    register(StillOnAPedestal)
    yield TASKS["toy_still"]
    del TASKS["toy_still"]


def test_a_kind_defined_in_the_test_folder_runs_in_the_shared_loop(toy: Task, tmp_path: Path) -> None:
    assert "toy_still" in kinds() and task_for("toy_still") is toy
    scenario = scenario_from_dict({"kind": "toy_still", "duration": 0.3, "setup": {"pedestal_radius": 0.04}}, tmp_path)
    # the kind's own fields over every kind's start rule (COMMON_SETUP)
    assert scenario.setup == {**COMMON_SETUP, "start_distance": [0.25, 0.35], "pedestal_radius": 0.04}
    StillOnAPedestal.ticks = 0
    row = run_trial(scenario, 0, tmp_path / "trajectories")
    assert row["simulated_s"] == pytest.approx(0.3, abs=0.002) and StillOnAPedestal.ticks == 300
    start = np.asarray(row["start_x"]) - [0.0, 0.0, scenario.controller.finger_flow.flow.attractor_height]
    assert 0.25 - 1e-9 <= float(np.linalg.norm(start)) <= 0.35 + 1e-9  # the kind's setup.start_distance
    assert (tmp_path / "trajectories" / "trial_00000.npz").exists()
    with pytest.raises(ValueError, match=r"setup.colour: unknown field"):
        scenario_from_dict({"kind": "toy_still", "setup": {"colour": "red"}}, tmp_path)


def test_an_unregistered_kind_is_named(tmp_path: Path) -> None:
    with pytest.raises(
        ValueError, match=r"kind: must be one of \['tabletop', 'swinging_bottle', 'handover', 'roly_poly'"
    ):
        scenario_from_dict({"kind": "toy_still"}, tmp_path)
    with pytest.raises(ValueError, match="a task needs a kind"):
        register(Task)


def test_the_human_lets_go_of_the_bottle_as_the_grasp_is_confirmed(tmp_path: Path) -> None:
    """Exp. 3's hook: the human's hand (a weld on a mocap body, as stiff as the world) holds the
    bottle until the grasp is confirmed and lets go on that tick, when the pour starts: held
    0.2 s longer (before 0.19.0), the pour pulled the bottle out of the robot's hand."""
    from fingerflow.scenarios.trial import Trial

    scenario = scenario_from_dict({"kind": "handover"}, tmp_path)
    run = Trial(scenario, 0)
    episode, task, plant = run.episode, run.task, run.plant
    weld = plant.model.equality("hold").id
    task.disturb(episode, 1.0, 0.0, None)
    assert plant.data.eq_active[weld] and not episode.released
    task.disturb(episode, 1.0, 0.0, 1.0)  # confirmed on this tick
    assert not plant.data.eq_active[weld] and episode.released


def test_the_swinging_bottle_is_let_go_once_the_grasp_is_confirmed(tmp_path: Path) -> None:
    """Exp. 2's hook: the pushes come until the grasp is confirmed and none after it;
    ``release_delay`` after it the rope is unhooked, and the bottle that hung from it falls."""
    from fingerflow.scenarios.trial import Trial

    scenario = scenario_from_dict({"kind": "swinging_bottle"}, tmp_path)
    delay = scenario.setup["release_delay"]
    run = Trial(scenario, 0)
    episode, task, plant = run.episode, run.task, run.plant
    rope = plant.model.tendon("rope").id
    before = plant.body_velocity().copy()
    task.disturb(episode, episode.pushes[0][0], 0.0, None)  # due, and the bottle is slow: pushed
    assert not np.allclose(plant.body_velocity(), before)
    confirmed, left, before = episode.pushes[0][0] - 0.05, len(episode.pushes), plant.body_velocity().copy()
    task.disturb(episode, confirmed + 0.05, 0.0, confirmed)  # a push due after the grasp: not given
    assert len(episode.pushes) == left and np.array_equal(plant.body_velocity(), before)
    assert plant.model.tendon_limited[rope] and not episode.released
    task.disturb(episode, confirmed + delay, 0.0, confirmed)
    assert not plant.model.tendon_limited[rope] and episode.released

    def height_after(unhook: bool) -> float:
        trial = Trial(scenario, 0)
        trial.plant.data.qvel[:] = 0.0
        if unhook:
            trial.plant.unhook("rope")
        for _ in range(200):
            trial.tick()
            trial.carrier.step(trial.per_tick)
        return float(trial.plant.body_pose("bottle")[2, 3])

    start = float(Trial(scenario, 0).plant.body_pose("bottle")[2, 3])
    hooked, free = start - height_after(False), start - height_after(True)
    assert hooked < 0.05 and free > 0.15, (hooked, free)  # 0.2 s: it hangs (the rope gives a little), or falls
