"""One trial: the scenario's start drawn from the trial's seed (``scenarios/start.py``), the
closed loop, the row (``scenarios/observers.py``).

The loop, every control tick (``controller.rate_hz``; the plant steps at its own timestep in
between): plant → encoders and finger torques; tracker (object pose in ``{C}``, 30 Hz,
latency, noise, occlusion) → object pose in ``{H}`` from the *estimate* and the hand pose of
the *measured* joints → the controller (FF, PBVS or open-loop FF) → the carrier (the QP IK
and the grasp sequence, or the floating hand) → the kind's disturbances (its task's hook) →
the plant. The tracker holds the last pose until the next sample (``tracker.hold_time`` None);
with a finite hold the track can be lost, and while it is the arm stops and the fingers hold.
A trial ends when the pour is over, or ``duration`` passes without a confirmed grasp.

The loop is the same for every kind; what differs is the kind's task (``scenarios/task.py``).
:func:`simulate` returns the row and the trajectory arrays; :func:`run_trial` also saves them.
"""

from __future__ import annotations

import io
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
from fingerflow.controllers.baselines import PBVS, OpenLoopFF
from fingerflow.controllers.grasp import felt
from fingerflow.controllers.ik import DifferentialIK
from fingerflow.controllers.sequence import Phase
from fingerflow.robots.pinocchio_model import PinocchioRobot
from fingerflow.robots.plant import Plant
from fingerflow.scenarios.carrier import make_carrier
from fingerflow.scenarios.observers import Bookkeeper, Recorder, Tick, TrialRow
from fingerflow.scenarios.spec import Scenario
from fingerflow.scenarios.start import draw_setup, hand_start_x, trial_rng
from fingerflow.scenarios.task import Episode, task_for
from fingerflow.scenarios.tracker import Tracker

from fingerflow._checks import FloatArray
from fingerflow.controller import FingerFlow, StepResult

Observer = Callable[[dict[str, Any]], None]


def _controller(scenario: Scenario, ff: FingerFlow, x: FloatArray, rotation: FloatArray) -> Any:
    kind = scenario.controller.kind
    if kind == "pbvs":
        return PBVS(ff)
    if kind == "open_loop_ff":
        return OpenLoopFF(ff, x, rotation, duration=scenario.duration, dt=1.0 / scenario.controller.rate_hz)
    return ff


class Trial:
    """A trial's plant, tracker, controller and carrier, ticked at the control period."""

    def __init__(self, scenario: Scenario, trial: int) -> None:
        self.scenario, self.trial = scenario, trial
        self.robot = robot = PinocchioRobot(scenario.robot)
        self.setup = setup = draw_setup(scenario, trial, robot)
        self.plant = plant = Plant(scenario.robot, setup.scene)
        self.ff = ff = FingerFlow(scenario.controller.finger_flow)
        ik = DifferentialIK(robot, scenario.controller.ik, rate_hz=scenario.controller.rate_hz)
        self.carrier = make_carrier(plant, robot, ik, scenario.sequence, ff.params.hand_cage, ff.params.power_grasp)
        self.carrier.reset(setup.q_arm, scenario.robot.home_fingers)
        self.task = task_for(scenario.kind)
        self._bottle = plant.model.body("bottle").id
        # whose contacts τ_ext counts (None: every contact outside the robot)
        self._torque_body = "bottle" if scenario.torque_source == "object" else None
        plant.push(setup.bottle_velocity)  # from rest
        assert setup.scene.bottle is not None
        sight = setup.scene.bottle.sight_points()
        self.tracker = Tracker(
            scenario.tracker,
            trial_rng(scenario, trial + 1_000_003),
            visible=lambda: plant.visible_share("bottle", sight),
        )
        self.per_tick = round(1.0 / (scenario.controller.rate_hz * plant.timestep))
        self.dt = self.per_tick * plant.timestep
        self._camera = plant.frame_pose("camera")  # the head is fixed: {C} never moves
        self._to_camera = np.linalg.inv(self._camera)
        self._controller: Any = None
        self._plan = (np.eye(4), 0.0)  # the hand's pose and the time an open-loop plan starts
        self._fingers = ff.params.hand_cage.copy()
        self._closing = ff.closing_filter(self.dt)  # the ε the fingers follow (closing_time_constant, _hold)
        self._thumb = scenario.robot.finger_mask("thumb")
        self.start_height = float(plant.body_pose("bottle")[2, 3])
        held = np.array(setup.scene.bottle.position) if setup.scene.bottle else np.zeros(3)
        self.episode = Episode(scenario, plant, self.dt, list(setup.pushes), list(setup.holder_path), held)

    def tick(self) -> Tick:
        """Perceive, control and command once (the plant is not stepped)."""
        plant, carrier, t = self.plant, self.carrier, self.plant.time
        truth = plant.body_pose("bottle")
        speed = float(np.linalg.norm(plant.body_velocity()))
        self.tracker.observe(t, self._to_camera @ truth)
        estimate = self.tracker.estimate(t)
        hand, q_fingers = carrier.hand_pose(), carrier.q_fingers()
        x_true = hand[:3, :3].T @ (truth[:3, 3] - hand[:3, 3])
        torques = plant.finger_torques(self._torque_body)
        out, x, closing = None, x_true, 0.0
        if estimate.pose is not None:
            seen = self._camera @ estimate.pose
            x = hand[:3, :3].T @ (seen[:3, 3] - hand[:3, 3])
            out = self._control(t, hand, x, hand[:3, :3].T @ seen[:3, :3], q_fingers, estimate.velocity)
            # the hold (ours) feels |τ_ext|, as it was measured; the confirmation's closing
            # direction here lost one handover and won nothing (docs/results.md, 0.23.0)
            opposition = self._closing.hold is not None and felt(
                torques, self._thumb, self.scenario.sequence.torque_min, self.ff.params.closing_hold_touch
            )
            closing = self._closing.update(out.closing, opposition)
            # the step's own targets wherever the filter leaves ε as it is (the paper's law: every tick)
            self._fingers = out.finger_targets if closing == out.closing else self.ff.finger_targets(closing)
        twist, free = (None, None) if out is None else (out.hand_twist, out.free_axis)
        phase = carrier.command(t, twist, x, self._fingers, torques, free)
        touch = plant.hand_touch(self._bottle) if phase is Phase.APPROACH else None
        fresh = estimate.status == "fresh"
        tracked = out is not None
        return Tick(t, truth, speed, hand, q_fingers, x_true, x, tracked, fresh, out, torques, phase, closing, touch)

    def _control(
        self, t: float, hand: FloatArray, x: FloatArray, rotation: FloatArray, q_fingers: FloatArray, velocity: Any
    ) -> StepResult:
        if self._controller is None:
            self._controller = _controller(self.scenario, self.ff, x, rotation)
            self._plan = (hand.copy(), t)
        if isinstance(self._controller, OpenLoopFF):
            start, t_plan = self._plan
            return self._controller.step(t - t_plan, np.asarray(np.linalg.solve(start, hand), dtype=np.float64))
        twist = None
        if self.scenario.controller.object_velocity and velocity is not None:
            twist = np.r_[hand[:3, :3].T @ (self._camera[:3, :3] @ velocity), 0.0, 0.0, 0.0]
        result: StepResult = self._controller.step(x, rotation, q_fingers, twist)
        return result

    def state(self, tick: Tick) -> dict[str, Any]:
        """What an observer (the live viewer) sees of a tick."""
        twist = None if tick.out is None else tick.out.hand_twist
        return {"t": tick.t, "q": self.plant.q(), "hand": tick.hand, "object": tick.truth, "x": tick.x_true,
                "twist": twist, "scene": self.setup.scene, "finger_flow": self.ff}  # fmt: skip

    def row(self, book: Bookkeeper, wall: float) -> TrialRow:
        final, hand = self.plant.body_pose("bottle"), self.carrier.hand_pose()
        x_end = hand[:3, :3].T @ (final[:3, 3] - hand[:3, 3])
        outcome, grasped, held = book.outcome(x_end, float(final[2, 3]) < self.start_height - 0.1)
        counts = self.carrier.ik_counts()
        confirmed = book.confirmed_at is not None
        return TrialRow(
            trial=self.trial, outcome=outcome, grasped=grasped, held=held, side=self.setup.side,
            time_to_grasp=book.confirmed_at, object_peak_speed=book.peak_speed,
            distance_at_confirmation=book.distance_at_confirm if confirmed else None, in_cage=book.in_cage(),
            closest_distance=book.closest, first_touch=book.first_touch, ik_fallbacks=counts.get("fallback", 0),
            ik_soft=counts.get("soft", 0), tracker_lost_s=book.lost_time, tracker_occluded=self.tracker.counts.occluded,
            start_x=[float(v) for v in hand_start_x(self.setup, self.robot, self.scenario)],
            simulated_s=self.plant.time, wall_s=time.perf_counter() - wall,
        )  # fmt: skip

    def metadata(self) -> dict[str, Any]:
        """The trajectory file's description of the trial: the joints, robot, object, table, x*."""
        spec, b, table = self.scenario.robot, self.setup.scene.bottle, self.setup.scene.table
        assert b is not None
        return {
            "joint_names": np.array(spec.finger_joints if self.plant.floating else spec.full_joints),
            "robot": np.array(spec.name),
            "object_size": np.array([b.radius, b.height]),
            "attractor": self.ff.attractor,
            "table": np.array([] if table is None else [*table.position, table.height, table.radius]),
        }


def simulate(scenario: Scenario, trial: int, observer: Observer | None = None) -> tuple[TrialRow, dict[str, Any]]:
    """Run one trial; return its row and its trajectory arrays (the loop of the module
    docstring). ``observer``, if given, sees every tick's state (:meth:`Trial.state`)."""
    wall = time.perf_counter()
    return run_loop(Trial(scenario, trial), wall, observer)


def run_loop(run: Trial, wall: float, observer: Observer | None = None) -> tuple[TrialRow, dict[str, Any]]:
    """The loop of a built trial (the module docstring) from its start to its end; ``wall``
    is when the trial began [s of ``time.perf_counter``]."""
    scenario = run.scenario
    gamma = lambda q, x: run.ff.hull(q).gamma(x[None])[0]  # noqa: E731
    book = Bookkeeper(run.ff.attractor, gamma, run.dt, run.ff.params.desired_rotation)
    recorder, end = Recorder(), scenario.duration
    while run.plant.time < end - 1e-9:
        tick = run.tick()
        confirmed = book.confirmed_at
        book.see(tick, run.task.knocked_over(tick.truth))
        if confirmed is None and book.confirmed_at is not None:  # the pour, then the end
            end = min(end, tick.t) + scenario.sequence.pour_time + 1e-6
        run.task.disturb(run.episode, tick.t, tick.speed, book.confirmed_at)
        if observer is not None:
            observer(run.state(tick))
        run.carrier.step(run.per_tick)
        if recorder.due(tick.t):  # the joints read only at the recording rate
            recorder.see(tick, run.plant.q(), bool(run.carrier.sequence.confirmation.engaged))
    return run.row(book, wall), {**recorder.arrays(), **run.metadata()}


def trajectory_bytes(arrays: dict[str, Any]) -> bytes:
    """A trajectory's ``.npz`` file content (compressed), written in memory."""
    buffer = io.BytesIO()
    np.savez_compressed(buffer, **arrays)
    return buffer.getvalue()


def run_trial(
    scenario: Scenario, trial: int, trajectory_dir: Path | None = None, observer: Observer | None = None
) -> dict[str, Any]:
    """Run one trial; return its results row (and save its trajectory if a folder is given)."""
    row, arrays = simulate(scenario, trial, observer)
    if trajectory_dir is not None:
        trajectory_dir.mkdir(parents=True, exist_ok=True)
        (trajectory_dir / f"trial_{trial:05d}.npz").write_bytes(trajectory_bytes(arrays))
    return row.as_dict()
