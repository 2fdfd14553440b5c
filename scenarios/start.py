"""A trial's start, drawn from its seed: the arm's posture, the object placed by the
scenario's kind (``scenarios/tasks/``), checked within the arm's reach and where the arm can
hold it at the grasp pose, in view, clear of the hand, on the requested side and in the
requested start region.

Trial ``k`` draws from the seed ``[seed, k]``, so its start is the same whichever worker
draws it, and every rung of the ladder study (the arm, a floating hand) starts from the same
hand pose: the start is always judged on the arm.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import mujoco
import numpy as np
from fingerflow.robots.pinocchio_model import PinocchioRobot
from fingerflow.robots.plant import Plant
from fingerflow.robots.scene import Scene, Table
from fingerflow.scenarios.observers import wrap_angle
from fingerflow.scenarios.spec import Scenario
from fingerflow.scenarios.task import Draw, Placement, object_in_world, task_for

from fingerflow._checks import FloatArray
from fingerflow.flow import Region, semi_tangent_flow
from fingerflow.hull import HandHull

if TYPE_CHECKING:
    from fingerflow.robots.grasp_reach import GraspPosture


@dataclass
class Setup:
    """A trial's drawn start: the arm (active joints), the scene, the start side."""

    q_arm: FloatArray
    scene: Scene
    side: str  # the hand's side facing the object at the start: palmar | dorsal
    bottle_velocity: FloatArray  # initial linear velocity of the object [m/s]
    pushes: list[tuple[float, FloatArray]]  # (time [s], velocity change [m/s]) of disturbances
    holder_path: list[tuple[float, FloatArray]]  # (time, holder position) waypoints (handover)


def trial_rng(scenario: Scenario, trial: int) -> np.random.Generator:
    """Trial ``trial``'s generator: the seed ``[seed, trial]``."""
    return np.random.default_rng([scenario.seed, trial])


def _hand_pose(robot: PinocchioRobot, q_active: FloatArray) -> FloatArray:
    q = robot.spec.home()
    q[: len(q_active)] = q_active
    return robot.frame_pose(q, "hand")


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
    ``setup.start_region`` (``any``, ``cone`` or ``thumb``, see ``scenarios/tasks/roly_poly.py``).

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
        return not in_cone and abs(wrap_angle(alpha - thumbs[0])) <= sector

    return inside


def draw_setup(
    scenario: Scenario, trial: int, robot: PinocchioRobot, tries: int = 400, hold_check: bool = True
) -> Setup:
    """Draw the trial's start; resample until the object is within the arm's reach, in view,
    clear of the hand, on the requested side and in the requested start region (draws
    outside the region are cheap and do not count as tries). Raises ``ValueError`` if none
    is found, counting why each draw failed by the fields that decide it.

    ``hold_check`` False skips the test that the arm can hold the object where it is placed at
    the scenario's grasp pose (:func:`_unreachable`): the kind's places as it puts them, over
    which a grasp pose is chosen (``fingerflow pose``), so that the choice does not see only the
    places its own pose already holds."""
    rng = trial_rng(scenario, trial)
    in_region = start_region_test(scenario)
    task = task_for(scenario.kind)
    shoulder, reach = arm_reach(robot)
    attractor = np.array([0.0, 0.0, scenario.controller.finger_flow.flow.attractor_height])
    rejected: Counter[str] = Counter()
    misses = attempt = 0  # draws outside the start region; tries
    fixed = task.object_centre(scenario)
    side_drawn = None
    if fixed is not None:  # one side per trial: redrawn starts must not favour the easier side
        _check_grasp_reach(robot, scenario, fixed)
        side_drawn = _draw_side(scenario, rng)
        if side_drawn == "dorsal" and scenario.setup.get("start_region") == "cone":
            raise ValueError(
                f"scenario {scenario.name!r}: setup.start_region 'cone' (D_0) lies above the palm: "
                "set setup.side: palmar"
            )
    requested = _requested_side(scenario)
    while attempt < tries and misses < 100 * tries:
        q, side = _draw_posture(robot, scenario, rng, side_drawn, around_object=fixed is not None)
        direction = rng.normal(size=3)
        direction /= np.linalg.norm(direction)
        if (direction[2] > 0) != (side == "palmar"):
            direction[2] = -direction[2]
        x_hand = attractor + direction * rng.uniform(*scenario.setup["start_distance"])
        # the start's side is the palm plane's (x3 = 0, where the flow's palmar and dorsal
        # parts meet), not x*'s: below x* but above the palm, the palm faces the object
        side = "palmar" if x_hand[2] >= 0.0 else "dorsal"
        if (requested != "both" and side != requested) or not in_region(x_hand):
            misses += 1
            continue
        attempt += 1
        if fixed is not None:  # the object stands at one place: the posture nearest q that starts the hand there
            placing = _posture_placing(robot, fixed, x_hand, q)
            if placing is None:
                rejected["the arm cannot start the hand there (setup.object_centre, setup.start_distance)"] += 1
                continue
            q = placing
        hand = _hand_pose(robot, q)
        centre = fixed if fixed is not None else object_in_world(hand, x_hand)
        placed = task.place(Draw(scenario, trial, rng, hand, centre, scenario.bottle, attractor))
        if isinstance(placed, str):
            rejected[placed] += 1
            continue
        # a kind whose object stands at one place had it checked once, above
        why = _unreachable(robot, scenario, placed, q, shoulder, reach, hold_check and fixed is None)
        if why:
            rejected[why] += 1
            continue
        scene = Scene(table=placed.table, bottle=placed.bottle, **placed.scene_options)
        return Setup(q, scene, placed.side or side, placed.velocity, placed.pushes, placed.holder_path)
    if misses:
        rejected["outside setup.start_region or on the other side of the palm plane than setup.side"] = misses
    why = "; ".join(f"{count} {reason}" for reason, count in rejected.most_common())
    raise ValueError(
        f"scenario {scenario.name!r}, trial {trial}: found no start within the arm's reach, in view, clear "
        f"of the hand and in the start region; of the draws: {why}"
    )


# A start posture draws each drawn joint around home within this share of its half range,
# clipped START_MARGIN inside the limits (where the object stands at one place, the posture
# nearest it that starts the hand around the object, as far inside): no start begins on a
# limit (issue 14; before 0.20.0 the experiments' draws were clipped onto the limit itself:
# shoulder_2 = 0 in 12 of the tabletop's 50 starts, seed 0).
POSTURE_SPREAD = 0.3
AROUND_OBJECT_SPREAD = 0.6
START_MARGIN = 0.05  # [rad]


def _requested_side(scenario: Scenario) -> str:
    """``setup.side``: ``palmar``, ``dorsal`` or ``both``."""
    return str(scenario.setup.get("side", "both"))


def _draw_side(scenario: Scenario, rng: np.random.Generator) -> str:
    """The start side of ``setup.side``, drawn evenly for ``both``."""
    side = _requested_side(scenario)
    if side == "both":
        side = "palmar" if rng.random() < 0.5 else "dorsal"
    return side


def _draw_posture(
    robot: PinocchioRobot,
    scenario: Scenario,
    rng: np.random.Generator,
    side: str | None = None,
    around_object: bool = False,
) -> tuple[FloatArray, str]:
    """The arm's start (its active joints, [rad]) around home, and the side facing the object
    (drawn unless given); clipped ``START_MARGIN`` inside the limits unless the object stands at
    one place (then :func:`_posture_placing` keeps that margin). The
    robot's own active joints are drawn; unlocked ones start at their locked values, so a
    7-joint arm starts from the same hand poses as the 5-joint one."""
    spec = robot.spec
    lim = robot.limits()
    n = len(spec.arm_active)
    lo, hi = lim.lower[:n], lim.upper[:n]
    q = spec.home()[:n].copy()
    drawn = n - len(spec.unlocked)
    spread = AROUND_OBJECT_SPREAD if around_object else POSTURE_SPREAD
    q[:drawn] = q[:drawn] + rng.uniform(-0.5, 0.5, drawn) * (2 * spread) * (hi - lo)[:drawn] / 2
    if side is None:
        side = _draw_side(scenario, rng)
    if around_object:  # the start's posture is solved from it, within the limits (_posture_placing)
        return q, side
    q[:drawn] = np.clip(q[:drawn], *_start_box(robot))
    return q, side


def _start_box(robot: PinocchioRobot) -> tuple[FloatArray, FloatArray]:
    """The drawn joints' range for a start posture: ``START_MARGIN`` inside their limits [rad]
    (unlocked joints start at their locked values and are not drawn)."""
    drawn = len(robot.spec.arm_active) - len(robot.spec.unlocked)
    lim = robot.limits()
    return lim.lower[:drawn] + START_MARGIN, lim.upper[:drawn] - START_MARGIN


_GRASP_CHECKED: set[tuple[str, str]] = set()


def _posture_placing(
    robot: PinocchioRobot, centre: FloatArray, x_hand: FloatArray, near: FloatArray
) -> FloatArray | None:
    """The active joints nearest ``near``, ``START_MARGIN`` inside the limits, that put the
    object's centre ``centre`` (world) at ``x_hand`` in the start hand frame; ``None`` if none."""
    from fingerflow.robots.grasp_reach import posture_placing_object

    return posture_placing_object(robot, centre, x_hand, near, *_start_box(robot))


_GRASP_POSTURES: dict[str, GraspPosture | None] = {}


def _grasp_posture_at(
    robot: PinocchioRobot, scenario: Scenario, centre: FloatArray, axis: FloatArray
) -> GraspPosture | None:
    """The arm's posture holding the object (centre [m], unit axis, world) at the scenario's
    grasp pose (``x*``, ``ᴴR_d``'s axis) by the start rule (``setup.grasp_reach_axis_deg``,
    ``setup.grasp_reach_margin``: ``scenarios/task.py``), or ``None`` where there is none
    (:func:`fingerflow.robots.grasp_reach.grasp_posture`; found once per place and process: the
    tabletop's grid puts many trials at one place)."""
    from fingerflow.robots.grasp_reach import grasp_posture, solver_starts

    params = scenario.controller.finger_flow
    attractor = np.array([0.0, 0.0, params.flow.attractor_height])
    margin, tolerance = scenario.setup["grasp_reach_margin"], scenario.setup["grasp_reach_axis_deg"]
    lim = robot.limits()  # a robot is its name, active joints and limits here (the studies' arm variants)
    arm = (robot.spec.name, robot.spec.arm_active, lim.lower.tolist(), lim.upper.tolist())
    pose = (params.desired_rotation.tolist(), attractor.tolist())
    key = repr((arm, centre.tolist(), axis.tolist(), pose, margin, tolerance))
    if key not in _GRASP_POSTURES:
        _GRASP_POSTURES[key] = grasp_posture(
            robot, centre, axis, attractor, params.desired_rotation, solver_starts(robot, 6), margin, tolerance
        )
    return _GRASP_POSTURES[key]


def _check_grasp_reach(robot: PinocchioRobot, scenario: Scenario, centre: FloatArray) -> None:
    """Raise ``ValueError`` naming ``setup.object_centre`` unless the arm can hold the upright
    object there at the grasp pose (``x*``, ``ᴴR_d``'s axis) within its limits, and naming
    ``setup.table_radius`` if, holding it, the robot passes within ``SUPPORT_CLEARANCE`` of the
    kind's support (checked once per scenario and process)."""
    support = task_for(scenario.kind).support(scenario, centre)
    rule = (scenario.setup["grasp_reach_axis_deg"], scenario.setup["grasp_reach_margin"])
    pose = scenario.controller.finger_flow.desired_rotation.tolist()
    key = (scenario.name, repr((centre.tolist(), pose, support, rule)))
    if key in _GRASP_CHECKED:
        return
    found = _grasp_posture_at(robot, scenario, centre, np.array([0.0, 0.0, 1.0]))
    if found is None:
        raise ValueError(
            f"scenario {scenario.name!r}: setup.object_centre {centre.tolist()}: the arm cannot hold the upright "
            "object there at the grasp pose (x*, the axis of controller.finger_flow.desired_rotation) within its "
            "joint limits and clear of its body"
        )
    if support is not None:
        clear = support_clearance(robot, found.q, support, scenario.controller.finger_flow.power_grasp)
        if clear < SUPPORT_CLEARANCE:
            raise ValueError(
                f"scenario {scenario.name!r}: setup.table_radius {support.radius}: the arm holding the grasp pose "
                f"at setup.object_centre {centre.tolist()} passes {clear * 1000:.1f} mm from its support "
                f"(at least {SUPPORT_CLEARANCE * 1000:.0f} mm)"
            )
    _GRASP_CHECKED.add(key)


SUPPORT_CLEARANCE = 0.01
"""[m] How far the robot holding the grasp pose must stay from the object's support: the
fingers' radius. The arm reaches that posture from every side, and a support it grazes there
blocks the servo arm on its way in (the roly-poly's first pedestal: 2.4 mm)."""


def support_clearance(robot: PinocchioRobot, q_arm: FloatArray, support: Table, fingers: FloatArray) -> float:
    """The smallest distance [m] between the robot (active joints ``q_arm``, the fingers at
    ``fingers``) and the support ``support`` (MuJoCo's geom distance; negative: overlap)."""
    plant = Plant(robot.spec.with_plant(mount="arm"), Scene(table=support))
    q = robot.spec.home()
    q[: len(q_arm)] = q_arm
    q[len(robot.spec.arm_joints) :] = fingers
    plant.reset(q)
    model, data = plant.model, plant.data
    table = model.body("table").id
    robot_geoms = [g for g in range(model.ngeom) if plant.is_robot_body(int(model.geom_bodyid[g]))]
    fromto = np.zeros(6)
    best = np.inf
    for g in range(model.ngeom):
        if model.geom_bodyid[g] != table:
            continue
        for r in robot_geoms:
            best = min(best, float(mujoco.mj_geomDistance(model, data, g, r, 0.1, fromto)))
    return best


def _unreachable(
    robot: PinocchioRobot,
    scenario: Scenario,
    placed: Placement,
    q: FloatArray,
    shoulder: FloatArray,
    reach: float,
    hold_check: bool,
) -> str | None:
    """Why a placement cannot start a trial (the object beyond the arm's reach or where the arm
    cannot hold it at the grasp pose, the hand not clear of the scene or the object out of
    view), or ``None``.

    *Where the arm can hold it*: Sec. 6 places the bottle "always within the reachable space of
    the robot". For Finger Flow's fixed grasp pose that space is the places at which the arm
    holds the object's centre at ``x*`` with its axis on ``ᴴR_d``'s within the joint limits
    (:mod:`fingerflow.robots.grasp_reach`; on 5 joints an isolated posture, which a place may
    lack though it lies within the arm's length); tested where ``hold_check`` (the draw's, for the
    kinds that place the object anew each trial: one that stands at one place is checked once,
    :func:`_check_grasp_reach`), at the start place and at the kind's ``Placement.also_held``:
    an object that moves is in that space where it moves about (the swinging bottle swings about
    its rest under the anchor; before 0.22.0 only its start was checked, and 13 of the 50
    swinging-bottle starts of seed 0 swung about a rest where the arm cannot hold it: behind the
    shoulder, a hand's width in front of it, across the body or at the arm's length)."""
    placed_by = (
        "setup.table_centre, setup.grid_span and setup.table_heights"
        if scenario.kind == "tabletop"
        else "setup.start_distance"
    )
    bottle = placed.bottle
    if float(np.linalg.norm(np.asarray(bottle.position) - shoulder)) > reach:
        return f"object beyond the arm's reach of {reach:.2f} m ({placed_by})"
    if hold_check:
        axis = np.asarray(bottle.orientation)[:, 2]
        for centre, where in ((np.asarray(bottle.position), "there"), *placed.also_held):
            if _grasp_posture_at(robot, scenario, np.asarray(centre), axis) is None:
                return (
                    f"the arm cannot hold the object at the grasp pose {where} within its limits and "
                    f"clear of its body ({placed_by}, setup.grasp_reach_axis_deg, or "
                    "controller.finger_flow.desired_rotation)"
                )
    scene = Scene(table=placed.table, bottle=bottle, **placed.scene_options)
    if not _clear_start(robot.spec, scene, q, scenario.tracker.min_visible):
        return "hand not clear of the scene, below the table's top or object out of view"
    return None


def _clear_start(spec: Any, scene: Scene, q_arm: FloatArray, min_visible: float) -> bool:
    """Whether the arm at ``q_arm`` keeps the hand clear of the scene, above the object's
    support, and shows the object to the tracker (at least ``min_visible`` of its sight points
    in the head camera's view, the tracker's own test); judged on the arm whatever carries the
    hand in the trial, so every rung of the ladder study starts from the same hand poses.

    *Above the support*: every geom of the hand (palm and fingers) has its centre above the
    table's top. The paper starts the arm "above the table" (Sec. 6.1) and the simulation
    study's hand "around" a cylinder standing on a tabletop (Sec. 6.4); Finger Flow knows no
    obstacle but the object, so a hand started under the top meets its underside on the way
    (on the ladder's floating rung, 5 of its 6 false confirmations: the hand pressed under
    the pedestal, never touching the object)."""
    plant = Plant(spec.with_plant(mount="arm"), scene)
    q = spec.home()
    q[: len(q_arm)] = q_arm
    plant.reset(q)
    for c in plant.data.contact[: plant.data.ncon]:
        bodies = {plant.model.body(plant.model.geom_bodyid[g]).name for g in (c.geom1, c.geom2)}
        if not bodies <= {"bottle", "table"} and c.dist < 0.01:
            return False
    if scene.table is not None:
        hand = np.isin(plant.model.geom_bodyid, plant.index.hand_bodies)
        if float(plant.data.geom_xpos[hand, 2].min()) <= scene.table.height:
            return False
    assert scene.bottle is not None
    return plant.visible_share("bottle", scene.bottle.sight_points()) >= min_visible


def hand_start_x(setup: Setup, robot: PinocchioRobot, scenario: Scenario) -> FloatArray:
    """The object's start position in the start hand frame [m]."""
    hand = _hand_pose(robot, setup.q_arm)
    assert setup.scene.bottle is not None
    out: FloatArray = hand[:3, :3].T @ (np.asarray(setup.scene.bottle.position) - hand[:3, 3])
    return out
