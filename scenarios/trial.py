"""One trial: a scenario's set-up drawn from the trial's seed, the closed loop, the outcome.

The loop (every control tick, ``rate_hz``; the plant steps at its own timestep in between):
plant → encoders and finger torques; tracker (object pose in ``{C}``, 30 Hz, latency, noise,
occlusion) → object pose in ``{H}`` from the *estimate* and the hand pose of the *measured*
joints through Pinocchio → the controller (FF, PBVS or open-loop FF) → the QP IK → the grasp
sequence (confirmation, pour) → the plant's servos. While the track is lost the arm stops
and the fingers hold.

A trial ends when the pour is over (or ``duration`` passes without a confirmed grasp). Its
outcome is ``success`` (confirmed, and the object still in the hand when the pour ends) or
the first failure that applies: ``dropped`` (confirmed, then lost during the pour),
``false_confirmation`` (confirmed while the object was not in the hand: the torques came
from another contact, the table's),
``finger_collision`` (the hand touched the object before caging it, ``ε < 0.5``, and no
grasp followed), ``knocked_away`` (the object fell over or left the table), ``lost_tracking``
(more than a second without a usable estimate), ``timeout``.
"""

from __future__ import annotations

import math
import time
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
from fingerflow.controllers.baselines import PBVS, OpenLoopFF
from fingerflow.controllers.ik import DifferentialIK
from fingerflow.controllers.sequence import Phase
from fingerflow.robots.pinocchio_model import PinocchioRobot
from fingerflow.robots.plant import Plant
from fingerflow.robots.scene import Scene, Table
from fingerflow.scenarios.carrier import make_carrier
from fingerflow.scenarios.spec import Scenario
from fingerflow.scenarios.tracker import Tracker

from fingerflow._checks import FloatArray
from fingerflow.controller import FingerFlow, StepResult
from fingerflow.flow import Region, semi_tangent_flow
from fingerflow.hull import HandHull

CAGED = 0.5  # ε above which the object counts as in the hand cage
HELD_DISTANCE = 0.08  # [m] object centre to x* at the end of the pour for a held grasp
RECORD_RATE = 100.0  # [Hz] of the saved trajectory


@dataclass
class Setup:
    """A trial's drawn start: the arm (active joints), the scene, the start side."""

    q_arm: FloatArray
    scene: Scene
    region: str  # palmar | dorsal
    bottle_velocity: FloatArray  # initial linear velocity of the object [m/s]
    pushes: list[tuple[float, FloatArray]]  # (time [s], velocity change [m/s]) of disturbances
    holder_path: list[tuple[float, FloatArray]]  # (time, holder position) waypoints (handover)


def _rng(scenario: Scenario, trial: int) -> np.random.Generator:
    return np.random.default_rng([scenario.seed, trial])


def _hand_pose(robot: PinocchioRobot, q_active: FloatArray) -> FloatArray:
    q = robot.spec.home()
    q[: len(q_active)] = q_active
    return robot.frame_pose(q, "hand")


def _object_in_world(hand: FloatArray, x_hand: FloatArray) -> FloatArray:
    out: FloatArray = hand[:3, :3] @ x_hand + hand[:3, 3]
    return out


_REACH: dict[str, tuple[FloatArray, float]] = {}


def arm_reach(robot: PinocchioRobot, samples: int = 2000) -> tuple[FloatArray, float]:
    """The first active joint's position and the farthest the hand frame gets from it [m]
    (sampled once per robot and process)."""
    if robot.spec.name in _REACH:
        return _REACH[robot.spec.name]
    rng = np.random.default_rng(0)
    lim = robot.limits()
    joint = robot.full.model.getJointId(robot.spec.arm_active[0])
    reach, origin = 0.0, np.zeros(3)
    for q in rng.uniform(lim.lower, lim.upper, (samples, robot.nq_full)):
        robot.forward(q)
        origin = robot.full.data.oMi[joint].translation.copy()
        reach = max(reach, float(np.linalg.norm(robot.pose("hand")[:3, 3] - origin)))
    _REACH[robot.spec.name] = (origin, reach)
    return origin, reach


def start_region_test(scenario: Scenario) -> Callable[[FloatArray], bool]:
    """Whether an object centre ``x`` [m] in ``{H}`` lies in the scenario's
    ``setup.start_region`` (``any``, ``cone`` or ``thumb``, see ``SETUPS``).

    ``cone`` is ``D_0`` (the flow's :attr:`Region.CONE`, Eq. (3), Fig. 29 (a)); ``thumb`` is
    outside ``D_0`` with the meridian angle ``α`` within ``thumb_sector`` of the hull's
    ``thumb`` knot. Both are judged on the robot's *own* hull in the hand cage with the
    scenario's flow and ``r_o``, so cells that vary the hull (Table 4) share their starts.
    """
    region = scenario.setup.get("start_region", "any")
    if region == "any":
        return lambda x: True
    params = scenario.controller.finger_flow
    own = scenario.robot.finger_flow_with({}).hull
    hull = HandHull(own, params.hand_cage, params.object_radius)
    thumbs = [k.alpha for k in own.knots if k.name == "thumb"]
    if region == "thumb" and not thumbs:
        raise ValueError(
            f"setup.start_region: 'thumb' needs a hull knot named 'thumb', got {[k.name for k in own.knots]}"
        )
    sector = math.radians(scenario.setup.get("thumb_sector", 45.0))

    def inside(x: FloatArray) -> bool:
        in_cone = bool(semi_tangent_flow(hull, x[None, :], params.flow).region[0] == Region.CONE)
        if region == "cone":
            return in_cone
        alpha = math.atan2(float(x[1]), float(x[0]))
        return not in_cone and abs(_angle(alpha - thumbs[0])) <= sector

    return inside


def draw_setup(scenario: Scenario, trial: int, robot: PinocchioRobot, tries: int = 400) -> Setup:
    """Draw the trial's start; resample until the object is within the arm's reach, in view,
    clear of the hand, on the requested side and in the requested start region (draws
    outside the region are cheap and do not count as tries). Raises ``ValueError`` if none
    is found."""
    rng = _rng(scenario, trial)
    in_region = start_region_test(scenario)
    misses = 0  # draws outside the start region
    shoulder, reach = arm_reach(robot)
    spec, setup, b = robot.spec, scenario.setup, scenario.bottle
    lim = robot.limits()
    n = len(spec.arm_active)
    lo, hi = lim.lower[:n], lim.upper[:n]
    home = spec.home()[:n]
    attractor = np.array([0.0, 0.0, scenario.controller.finger_flow.flow.attractor_height])
    attempt = 0
    rejected: Counter[str] = Counter()  # why each try failed, by the fields that decide it
    placed = "setup.table_centre and setup.grid_span" if scenario.kind == "tabletop" else "setup.start_distance"
    while attempt < tries and misses < 100 * tries:
        # the robot's own active joints are drawn; unlocked ones start at their locked values,
        # so a 7-joint arm starts from the same hand poses as the 5-joint one
        q = home.copy()
        drawn = n - len(spec.unlocked)
        q[:drawn] = np.clip(
            home[:drawn] + rng.uniform(-0.5, 0.5, drawn) * 0.6 * (hi - lo)[:drawn] / 2, lo[:drawn], hi[:drawn]
        )
        hand = _hand_pose(robot, q)
        side = setup.get("side", "both")
        if side == "both":
            side = "palmar" if rng.random() < 0.5 else "dorsal"
        direction = rng.normal(size=3)
        direction /= np.linalg.norm(direction)
        if (direction[2] > 0) != (side == "palmar"):
            direction[2] = -direction[2]
        low, high = setup["start_distance"]
        x_hand = attractor + direction * rng.uniform(low, high)
        if not in_region(x_hand):
            misses += 1
            continue
        attempt += 1
        centre = _object_in_world(hand, x_hand)
        table, velocity = None, np.zeros(3)
        pushes: list[tuple[float, FloatArray]] = []
        path: list[tuple[float, FloatArray]] = []
        scene_kwargs: dict[str, Any] = {}
        if scenario.kind in ("tabletop", "roly_poly"):
            if scenario.kind == "tabletop":
                heights = setup["table_heights"]
                height = float(heights[trial % len(heights)])
                cells = setup["grid"]
                span = setup["grid_span"]
                i, j = rng.integers(cells), rng.integers(cells)
                grid = np.linspace(-span, span, cells)
                cx, cy = setup["table_centre"]
                centre = np.array([cx + grid[i], cy + grid[j], height + b.height / 2])
                table = Table(position=(float(cx), float(cy)), height=height)
                x_hand = hand[:3, :3].T @ (centre - hand[:3, 3])
                if not low <= float(np.linalg.norm(x_hand - attractor)) <= high:
                    rejected[f"hand-object distance outside setup.start_distance (object placed by {placed})"] += 1
                    continue
                side = "palmar" if x_hand[2] > 0 else "dorsal"
            else:
                height = float(centre[2] - b.height / 2)
                if not 0.6 < height < 1.3:
                    rejected["object's base not 0.6-1.3 m above the floor (setup.start_distance)"] += 1
                    continue
                table = Table(
                    position=(float(centre[0]), float(centre[1])), height=height, radius=setup["table_radius"]
                )
                angle = rng.uniform(0, 2 * np.pi)
                speed = rng.uniform(*setup["initial_speed"])
                velocity = speed * np.array([math.cos(angle), math.sin(angle), 0.0])
            if not 0.6 < table.height < 1.3:
                rejected["table not 0.6-1.3 m high (setup.table_heights)"] += 1
                continue
            bottle = replace(b, position=tuple(centre + np.array([0, 0, 1e-4])))
        else:
            bottle_kw: dict[str, Any] = {}
            if scenario.kind == "swinging_bottle":
                top = centre + np.array([0, 0, b.height / 2])
                anchor = top + np.array([*rng.normal(size=2) * 0.1, setup["rope_length"]])
                bottle_kw = {"rope_anchor": tuple(anchor), "rope_length": float(np.linalg.norm(anchor - top))}
                t = 0.0
                while t < scenario.duration:
                    t += rng.uniform(*setup["push_interval"])
                    kick = rng.normal(size=3) * np.array([1.0, 1.0, 0.2])
                    pushes.append((t, kick / np.linalg.norm(kick) * rng.uniform(0.2, 1.0) * setup["max_speed"]))
            else:  # handover: the human brings the bottle toward the hand, or evades it
                scene_kwargs["holder"] = True
                goal = _object_in_world(hand, attractor + np.array([0.0, 0.0, 0.08]))
                speed = 0.15 if setup["mode"] == "cooperative" else setup["evasion_speed"]
                t, here = 0.0, centre.copy()
                while t < scenario.duration:
                    if setup["mode"] == "cooperative":
                        target = goal + rng.normal(size=3) * 0.01
                    else:
                        target = goal + rng.normal(size=3) * 0.12
                    t += max(0.3, float(np.linalg.norm(target - here)) / speed)
                    path.append((t, target))
                    here = target
            if not 0.7 < centre[2] < 1.5:
                rejected["object not 0.7-1.5 m above the floor (setup.start_distance)"] += 1
                continue
            bottle = replace(b, position=tuple(centre), **bottle_kw)
        if float(np.linalg.norm(np.asarray(bottle.position) - shoulder)) > reach:
            rejected[f"object beyond the arm's reach of {reach:.2f} m ({placed})"] += 1
            continue
        scene = Scene(table=table, bottle=bottle, **scene_kwargs)
        if not _clear_start(spec, scene, q):
            rejected["hand not clear of the scene or object out of view"] += 1
            continue
        return Setup(q, scene, side, velocity, pushes, path)
    if misses:
        rejected["outside setup.start_region"] = misses
    why = "; ".join(f"{count} {reason}" for reason, count in rejected.most_common())
    raise ValueError(
        f"scenario {scenario.name!r}, trial {trial}: found no start within the arm's reach, in view, clear "
        f"of the hand and in the start region; of the draws: {why}"
    )


def _clear_start(spec: Any, scene: Scene, q_arm: FloatArray) -> bool:
    """Whether the arm at ``q_arm`` keeps the hand clear of the scene and sees the object;
    judged on the arm whatever carries the hand in the trial, so every rung of the ladder
    study starts from the same hand poses."""
    plant = Plant(spec.with_plant(mount="arm"), scene)
    q = spec.home()
    q[: len(q_arm)] = q_arm
    plant.reset(q)
    for c in plant.data.contact[: plant.data.ncon]:
        bodies = {plant.model.body(plant.model.geom_bodyid[g]).name for g in (c.geom1, c.geom2)}
        if not bodies <= {"bottle", "table"} and c.dist < 0.01:
            return False
    return plant.sees("bottle")


def _controller(scenario: Scenario, ff: FingerFlow, x: FloatArray, rotation: FloatArray) -> Any:
    kind = scenario.controller.kind
    if kind == "pbvs":
        return PBVS(ff)
    if kind == "open_loop_ff":
        return OpenLoopFF(ff, x, rotation, duration=scenario.duration, dt=1.0 / scenario.controller.rate_hz)
    return ff


def run_trial(
    scenario: Scenario,
    trial: int,
    trajectory_dir: Path | None = None,
    observer: Callable[[dict[str, Any]], None] | None = None,
) -> dict[str, Any]:
    """Run one trial; return its results row (and save its trajectory if a folder is given).
    ``observer``, if given, is called every control tick with the trial's state (``t``,
    ``q``, ``hand``, ``object``, ``x``, ``twist``; see the trajectory file) and its set-up
    (``scene``, ``finger_flow``): the live viewer's hook."""
    wall = time.perf_counter()
    spec = scenario.robot
    robot = PinocchioRobot(spec)
    setup = draw_setup(scenario, trial, robot)
    rng = _rng(scenario, trial + 1_000_003)
    plant = Plant(spec, setup.scene)
    ff = FingerFlow(scenario.controller.finger_flow)
    torque_body = "bottle" if scenario.torque_source == "object" else None
    carrier = make_carrier(
        plant,
        robot,
        DifferentialIK(robot, scenario.controller.ik, rate_hz=scenario.controller.rate_hz),
        scenario.sequence,
        ff.params.hand_cage,
    )
    carrier.reset(setup.q_arm, spec.home_fingers)
    sequence = carrier.sequence
    bottle_id = plant.model.body("bottle").id
    plant.push(setup.bottle_velocity)  # from rest
    tracker = Tracker(scenario.tracker, rng, occluded=lambda: not plant.sees("bottle"))
    per_tick = round(1.0 / (scenario.controller.rate_hz * plant.timestep))
    dt = per_tick * plant.timestep
    camera = plant.frame_pose("camera")  # the head is fixed: {C} never moves
    to_camera = np.linalg.inv(camera)
    controller: Any = None
    hand_at_plan, t_plan = np.eye(4), 0.0  # the hand's pose and the time an open-loop plan starts
    fingers = ff.params.hand_cage.copy()
    pushes, path = list(setup.pushes), list(setup.holder_path)
    start_height = float(plant.body_pose("bottle")[2, 3])
    peak_speed, touched_before_cage, confirmed_at = 0.0, False, None
    first_touch: dict[str, Any] | None = None
    closest = math.inf  # smallest object–attractor distance before confirmation [m]
    distance_at_confirm, spin_at_contact, spin_at_confirm = math.nan, None, math.nan
    lost_time, released = 0.0, False
    fell = False
    record: dict[str, list[Any]] = {
        k: [] for k in ("t", "q", "object", "hand", "x", "twist", "phase", "closing", "engaged", "touching")
    }
    next_record, end = 0.0, scenario.duration
    hold_pos = np.array(setup.scene.bottle.position) if setup.scene.bottle else np.zeros(3)
    while plant.time < end - 1e-9:
        t = plant.time
        truth = plant.body_pose("bottle")
        speed = float(np.linalg.norm(plant.body_velocity()))
        peak_speed = max(peak_speed, speed)
        tracker.observe(t, to_camera @ truth)
        estimate = tracker.estimate(t)
        hand = carrier.hand_pose()
        q_fingers = carrier.q_fingers()
        x_true = hand[:3, :3].T @ (truth[:3, 3] - hand[:3, 3])
        if estimate.pose is None:
            lost_time += dt
            out: StepResult | None = None
            x = x_true
        else:
            seen = camera @ estimate.pose
            x = hand[:3, :3].T @ (seen[:3, 3] - hand[:3, 3])
            rotation = hand[:3, :3].T @ seen[:3, :3]
            if controller is None:
                controller = _controller(scenario, ff, x, rotation)
                hand_at_plan, t_plan = hand.copy(), t
            if isinstance(controller, OpenLoopFF):
                out = controller.step(t - t_plan, np.asarray(np.linalg.solve(hand_at_plan, hand), dtype=np.float64))
            else:
                twist = None
                if scenario.controller.object_velocity and estimate.velocity is not None:
                    twist = np.r_[hand[:3, :3].T @ (camera[:3, :3] @ estimate.velocity), 0.0, 0.0, 0.0]
                out = controller.step(x, rotation, q_fingers, twist)
            fingers = np.asarray(out.finger_targets)
        torques = plant.finger_torques(torque_body)
        phase = carrier.command(t, None if out is None else out.hand_twist, x, fingers, torques)
        closing = out.closing if out is not None else 0.0
        if phase is Phase.APPROACH:
            closest = min(closest, float(np.linalg.norm(x_true - ff.attractor)))
        touch = plant.hand_touch(bottle_id) if phase is Phase.APPROACH else None
        link = None if touch is None else touch[0]
        if touch is not None and first_touch is None:
            seen_x = x if estimate.pose is not None else None
            first_touch = {
                "time": t,
                "link": link,
                # where on the object: the contact in the object's frame (its axis is z) [m]
                "on_object": np.linalg.solve(truth, np.r_[touch[1], 1.0])[:3].tolist(),
                "closing": closing,
                "gamma": float(ff.hull(q_fingers).gamma(x_true[None])[0]),
                "tracker_error": None if seen_x is None else float(np.linalg.norm(seen_x - x_true)),
                "object_speed": speed,
            }
        if link is not None and closing < CAGED:
            touched_before_cage = True
        if spin_at_contact is None and np.any(np.abs(torques) > 0):
            spin_at_contact = _spin(truth)
        if confirmed_at is None and phase is not Phase.APPROACH:
            confirmed_at = t
            distance_at_confirm = float(np.linalg.norm(x_true - ff.attractor))
            spin_at_confirm = _spin(truth)
            end = min(end, t) + scenario.sequence.pour_time + 1e-6
        if scenario.kind == "handover":
            if confirmed_at is not None and not released and t >= confirmed_at + scenario.setup["release_delay"]:
                plant.release("hold")
                released = True
            while path and path[0][0] <= t:
                hold_pos = path.pop(0)[1]
            plant.move_mocap("holder", hold_pos, 0.3 * dt)
        while pushes and pushes[0][0] <= t:  # a push due while the bottle is at its top speed is skipped
            kick = pushes.pop(0)[1]
            if speed < scenario.setup.get("max_speed", 1.0):
                plant.push(kick)
        if scenario.kind in ("tabletop", "roly_poly") and truth[2, 2] < math.cos(math.radians(60)):
            fell = True
        if observer is not None:
            observer(
                {
                    "t": t,
                    "q": plant.q(),
                    "hand": hand,
                    "object": truth,
                    "x": x_true,
                    "twist": None if out is None else out.hand_twist,
                    "scene": setup.scene,
                    "finger_flow": ff,
                }
            )
        carrier.step(per_tick)
        if trajectory_dir is not None and t >= next_record:
            next_record += 1.0 / RECORD_RATE
            record["t"].append(t)
            record["q"].append(plant.q())
            record["object"].append(truth)
            record["hand"].append(hand)
            record["x"].append(x_true)
            record["twist"].append(np.zeros(6) if out is None else np.asarray(out.hand_twist))
            record["phase"].append(phase.value)
            record["closing"].append(closing)
            record["engaged"].append(sequence.confirmation.engaged)
            record["touching"].append(link is not None)
    final = plant.body_pose("bottle")
    hand = carrier.hand_pose()
    x_end = hand[:3, :3].T @ (final[:3, 3] - hand[:3, 3])
    grasped = confirmed_at is not None and distance_at_confirm < HELD_DISTANCE
    held = grasped and float(np.linalg.norm(x_end - ff.attractor)) < HELD_DISTANCE
    if held:
        outcome = "success"
    elif confirmed_at is not None:
        outcome = "dropped" if grasped else "false_confirmation"
    elif touched_before_cage:
        outcome = "finger_collision"
    elif fell or float(final[2, 3]) < start_height - 0.1:
        outcome = "knocked_away"
    elif lost_time > 1.0:
        outcome = "lost_tracking"
    else:
        outcome = "timeout"
    in_cage = "rolled" if abs(_angle(spin_at_confirm - (spin_at_contact or 0.0))) > math.radians(30) else "slid"
    if trajectory_dir is not None:
        trajectory_dir.mkdir(parents=True, exist_ok=True)
        arrays: dict[str, Any] = {k: np.asarray(v) for k, v in record.items()}
        arrays["joint_names"] = np.array(spec.finger_joints if plant.floating else spec.full_joints)
        arrays["robot"] = np.array(spec.name)
        b, table = setup.scene.bottle, setup.scene.table
        assert b is not None
        arrays["object_size"] = np.array([b.radius, b.height])
        arrays["attractor"] = ff.attractor
        arrays["table"] = np.array([] if table is None else [*table.position, table.height, table.radius])
        np.savez_compressed(trajectory_dir / f"trial_{trial:05d}.npz", **arrays)
    simulated = plant.time
    return {
        "trial": trial,
        "outcome": outcome,
        "grasped": grasped,
        "held": held,
        "region": setup.region,
        "time_to_grasp": confirmed_at,
        "object_peak_speed": peak_speed,
        "distance_at_confirmation": None if confirmed_at is None else distance_at_confirm,
        "in_cage": None if confirmed_at is None else in_cage,
        "closest_distance": closest,
        "first_touch": first_touch,
        "ik_fallbacks": carrier.ik_counts().get("fallback", 0),
        "ik_soft": carrier.ik_counts().get("soft", 0),
        "tracker_lost_s": lost_time,
        "tracker_occluded": tracker.counts.occluded,
        "start_x": [float(v) for v in hand_start_x(setup, robot, scenario)],
        "simulated_s": simulated,
        "wall_s": time.perf_counter() - wall,
    }


def hand_start_x(setup: Setup, robot: PinocchioRobot, scenario: Scenario) -> FloatArray:
    """The object's start position in the start hand frame [m]."""
    hand = _hand_pose(robot, setup.q_arm)
    assert setup.scene.bottle is not None
    out: FloatArray = hand[:3, :3].T @ (np.asarray(setup.scene.bottle.position) - hand[:3, 3])
    return out


def _spin(pose: FloatArray) -> float:
    """The object's rotation about its own axis (its x axis's heading in the plane normal to z)."""
    x_axis = pose[:3, 0]
    return float(math.atan2(x_axis[1], x_axis[0]))


def _angle(a: float) -> float:
    return float((a + math.pi) % (2 * math.pi) - math.pi) if math.isfinite(a) else 0.0
