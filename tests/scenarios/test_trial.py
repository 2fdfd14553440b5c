"""Each scenario kind runs one short trial end to end (the runner's first cut)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from fingerflow.scenarios.results import ResultsFile
from fingerflow.scenarios.run import run_scenario
from fingerflow.scenarios.spec import KINDS, SHIPPED, scenario_from_dict
from fingerflow.scenarios.trial import run_trial

from fingerflow._yaml import ConfigError, load_mapping

OUTCOMES = {"success", "dropped", "false_confirmation", "finger_collision", "knocked_away", "lost_tracking", "timeout"}


@pytest.mark.parametrize("kind", KINDS)
def test_a_short_trial_runs_and_reports(kind: str, tmp_path: Path) -> None:
    """A 0.5 s trial of each kind: the hand closes in on the object, and the row says what
    the trajectory shows (its start, its closest approach, no grasp in that time)."""
    data: dict[str, Any] = {"kind": kind, "duration": 0.5, "seed": 3}
    if kind == "tabletop":  # the robot's grasp pose is the roly-poly's: the arm holds it nowhere on the table
        data["controller"] = load_mapping(SHIPPED["tabletop"])["controller"]
    scenario = scenario_from_dict(data, tmp_path, kind)
    row = run_trial(scenario, 0, tmp_path / "trajectories")
    assert row["trial"] == 0 and row["outcome"] in OUTCOMES and row["side"] in ("palmar", "dorsal")
    assert row["simulated_s"] == pytest.approx(0.5, abs=0.002)
    saved = np.load(tmp_path / "trajectories" / "trial_00000.npz")
    assert saved["q"].shape[1] == len(scenario.robot.full_joints) and len(saved["t"]) >= 40
    distance = np.linalg.norm(saved["x"] - saved["attractor"], axis=1)  # object to x*, in {H}
    assert np.allclose(row["start_x"], saved["x"][0])
    # Finger Flow brings the object toward x* (the handover's holder may carry it off again;
    # neoDavid's arm runs at most half the flow's speed, robots/neodavid/ik.yaml: 9 % in 0.5 s)
    assert distance.min() < 0.95 * distance[0]
    assert row["closest_distance"] <= distance.min() + 1e-9  # every tick, not only the recorded ones
    assert row["closest_distance"] > distance.min() - 0.01
    assert not row["held"] and row["time_to_grasp"] is None and row["outcome"] != "success"


def test_a_push_due_while_the_bottle_is_at_top_speed_is_skipped(tmp_path: Path) -> None:
    """Regression: such a push was never taken off the queue, and the trial never ended."""
    setup = {"max_speed": 0.05, "push_interval": [0.1, 0.2]}
    scenario = scenario_from_dict({"kind": "swinging_bottle", "duration": 1.5, "setup": setup}, tmp_path)
    row = run_trial(scenario, 0)
    assert row["simulated_s"] == pytest.approx(1.5, abs=0.002) and row["object_peak_speed"] > 0.05


def test_the_same_seed_gives_the_same_row(tmp_path: Path) -> None:
    scenario = scenario_from_dict({"kind": "roly_poly", "duration": 0.3, "seed": 5}, tmp_path)
    a, b = run_trial(scenario, 1), run_trial(scenario, 1)
    for row in (a, b):
        row.pop("wall_s")
    assert a == b


def test_bad_scenarios_are_named(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match=r"kind: must be one of"):
        scenario_from_dict({"kind": "juggling"}, tmp_path)
    with pytest.raises(ConfigError, match=r"object.mass: must be > 0(.0)?, got -0.5"):
        scenario_from_dict({"kind": "tabletop", "object": {"mass": -0.5}}, tmp_path)
    with pytest.raises(ConfigError, match=r"colour: unknown field"):
        scenario_from_dict({"kind": "tabletop", "colour": "red"}, tmp_path)
    with pytest.raises(ConfigError, match=r"setup.grid: must be in \[1, 1000\], got 0"):
        scenario_from_dict({"kind": "tabletop", "setup": {"grid": 0}}, tmp_path)
    with pytest.raises(ConfigError, match=r"controller.rate_hz: the plant steps at 1000 Hz"):
        scenario_from_dict({"kind": "tabletop", "controller": {"rate_hz": 300}}, tmp_path)
    with pytest.raises(ConfigError, match=r"torque_source: must be one of \['external', 'object'\], got 'tactile'"):
        scenario_from_dict({"kind": "tabletop", "torque_source": "tactile"}, tmp_path)
    with pytest.raises(ConfigError, match=r"^controller.finger_flow.gain: must be \[a1, a1, a3\]"):
        scenario_from_dict({"kind": "tabletop", "controller": {"finger_flow": {"gain": [1, 2, 3]}}}, tmp_path)


def test_the_object_radius_of_finger_flow_is_the_objects(tmp_path: Path) -> None:
    scenario = scenario_from_dict({"kind": "roly_poly"}, tmp_path)
    assert scenario.controller.finger_flow.object_radius == scenario.bottle.radius == 0.03
    told = scenario_from_dict({"kind": "roly_poly", "controller": {"finger_flow": {"object_radius": 0.02}}}, tmp_path)
    assert told.controller.finger_flow.object_radius == 0.02


def test_a_cylinder_at_rest_at_the_attractor_is_grasped_held_and_poured(tmp_path: Path) -> None:
    """The closed loop end to end where reaching is trivial: the roly-poly stands still at x*
    (within 2 mm) of a hand in the cage; FF closes the fingers, the grasp is confirmed after
    the hold time and the cylinder stays in the hand through the pour."""
    data = {
        **load_mapping(SHIPPED["roly_poly"]),
        "setup": {"initial_speed": [0.0, 0.0], "start_distance": [0.0, 0.002], "side": "palmar"},
    }
    scenario = scenario_from_dict(data, tmp_path)
    for trial in range(2):
        row = run_trial(scenario, trial)
        assert row["outcome"] == "success" and row["grasped"] and row["held"], row
        # the closing moves the bottle a little (trials 0-3: 1.6, 0.6, 0.7, 0.7 cm with the grasp
        # for its 6 cm, 0.14.0; 2.5, 0.8, 1.9, 1.8 cm with 0.13.0's, 0.1 rad deeper; 2.4, 1.1,
        # 1.2, 2.2 cm with 0.12.0's one deeper grasp), far inside the 8 cm of a grasp. Confirmed
        # after the 1 s hold: trials 0-3 at 1.14, 1.15, 1.14, 1.14 s (0.13.0: trial 0's first
        # closing pushed the bottle, the law reopened and closed again, 2.84 s)
        assert 1.0 < row["time_to_grasp"] < 2.0 and row["distance_at_confirmation"] < 0.02
        # the first touch is reported where it is on the object: on its surface, in its frame
        x, y, z = row["first_touch"]["on_object"]
        b = scenario.bottle
        assert abs(z) <= b.height / 2 + 0.002 and np.hypot(x, y) <= b.radius + 0.002
        assert np.hypot(x, y) >= b.radius - 0.002 or abs(z) >= b.height / 2 - b.radius - 0.002


def test_the_closing_hold_closes_the_fingers_on_what_thumb_and_finger_feel(tmp_path: Path) -> None:
    """``controller.finger_flow.closing_hold`` reaches the loop: in a roly-poly trial, on every
    tick where the thumb and a finger feel the bottle (:func:`opposed` on the plant's
    ``τ_ext``) and the fingers' ``ε`` had reached ``ε_h``, it rises by ``ρ Δt`` (or to 1), or
    more if the law closes faster; and it holds where the law alone would open the fingers."""
    from fingerflow.controllers.grasp import opposed
    from fingerflow.scenarios.trial import Trial

    data = load_mapping(SHIPPED["roly_poly"])
    data["controller"]["finger_flow"].update(closing_hold=0.5, closing_hold_rate=2.0)
    scenario = scenario_from_dict({**data, "duration": 4.0}, tmp_path)  # trial 0 is held from 3.1 s
    run = Trial(scenario, 0)
    step = 2.0 * run.dt
    thumb, tau_min = scenario.robot.finger_mask("thumb"), scenario.sequence.torque_min
    last, held = None, 0
    while run.plant.time < 4.0:
        felt = opposed(run.plant.finger_torques(None), thumb, tau_min)
        tick = run.tick()
        if tick.out is not None:
            if felt and last is not None and last >= 0.5:
                assert tick.closing == pytest.approx(min(1.0, max(tick.out.closing, last + step)), abs=1e-12)
                held += tick.out.closing < last
            last = tick.closing
        run.carrier.step(run.per_tick)
    assert held > 10  # ticks on which the law alone would have reopened the fingers


@pytest.mark.parametrize("direction", ["any", "closing"])
def test_the_backs_of_the_fingers_on_a_held_bottle_are_no_grasp(direction: str, tmp_path: Path) -> None:
    """The handover's trial 15 (seed 0): the human holds the bottle in front of the hand, and the
    index, middle and ring fingers press on it with their backs from 1.6 s on (their τ_ext
    closes them further; the thumb feels nothing). Counting ``|τ_ext|`` (``any``, 0.22.0)
    confirms that as a power grasp a second later, the object 14 cm from ``x*``, and the
    human lets go; counting only torques that resist the closing (``closing``, the default)
    keeps approaching (the trial then grasps at 6.9 s)."""
    from fingerflow.controllers.sequence import Phase
    from fingerflow.scenarios.trial import Trial

    data = {**load_mapping(SHIPPED["handover"]), "duration": 3.0, "seed": 0}
    scenario = scenario_from_dict({**data, "sequence": {"torque_direction": direction}}, tmp_path)
    assert scenario.sequence.torque_direction == direction
    run = Trial(scenario, 15)
    confirmed = None
    while run.plant.time < 3.0 and confirmed is None:
        tick = run.tick()
        if tick.phase is not Phase.APPROACH:
            confirmed = float(np.linalg.norm(tick.x_true - run.ff.attractor))
        run.carrier.step(run.per_tick)
    if direction == "any":
        assert confirmed is not None and confirmed > 0.08
    else:
        assert confirmed is None


def test_every_rung_of_the_ladder_starts_from_the_same_hand_pose(tmp_path: Path) -> None:
    """The ladder's rungs (robot.mount, robot.arm_tracking, tracker.perfect) change what carries
    the hand and what it sees, never the start: the first recorded {H} and object poses agree;
    and a floating hand grasps, lifts and carries the cylinder at rest at x*."""
    base = {**load_mapping(SHIPPED["roly_poly"]), "duration": 0.2, "seed": 4}
    rungs = {
        "shipped": {},
        "exact_arm": {"tracker": {"perfect": True}, "robot": {"name": "neodavid", "arm_tracking": "exact"}},
        "floating": {"tracker": {"perfect": True}, "robot": {"name": "neodavid", "mount": "floating"}},
    }
    first = {}
    for name, over in rungs.items():
        scenario = scenario_from_dict({**base, **over}, tmp_path, name)
        row = run_trial(scenario, 0, tmp_path / name)
        saved = np.load(tmp_path / name / "trial_00000.npz")
        first[name] = (saved["hand"][0], saved["object"][0], row["start_x"])
        if name == "floating":
            assert saved["q"].shape[1] == len(scenario.robot.finger_joints) and row["ik_soft"] == 0
    for name in ("exact_arm", "floating"):
        assert np.abs(first[name][0] - first["shipped"][0]).max() < 1e-9
        assert np.abs(first[name][1] - first["shipped"][1]).max() < 1e-9
        assert first[name][2] == first["shipped"][2]
    at_rest = {
        **load_mapping(SHIPPED["roly_poly"]),
        **rungs["floating"],
        "setup": {"initial_speed": [0.0, 0.0], "start_distance": [0.0, 0.002], "side": "palmar"},
    }
    row = run_trial(scenario_from_dict(at_rest, tmp_path), 0)
    assert row["outcome"] == "success" and row["grasped"] and row["held"], row
    with pytest.raises(ConfigError, match=r"robot.mount: must be one of \['arm', 'floating'\], got 'rail'"):
        scenario_from_dict({"kind": "roly_poly", "robot": {"name": "neodavid", "mount": "rail"}}, tmp_path)


def test_finger_flow_grasps_from_dorsal_starts_where_pbvs_does_not(tmp_path: Path) -> None:
    """The paper's central comparison (Table 2, dorsal column: PBVS 0/134, FF 134/134) on the
    roly-poly: the same 10 dorsal starts for both (seed fixed once, not picked by results).
    PBVS drives the object straight at x*, through the back of the hand; FF leads it around
    the hull into the cage: FF brings it within 3 cm of x* more often, and grasps more often."""
    base = {**load_mapping(SHIPPED["roly_poly"]), "seed": 2026, "trials": 10, "setup": {"side": "dorsal"}}
    rows = {}
    for kind in ("ff", "pbvs"):
        data = {**base, "controller": {**base["controller"], "kind": kind}}
        scenario = scenario_from_dict(data, tmp_path, kind).with_trials(output=tmp_path / kind)
        run_scenario(scenario, workers=2, progress=False, plots=False)
        rows[kind] = ResultsFile(tmp_path / kind / "results.jsonl").rows()
    assert all(r["side"] == "dorsal" for r in rows["ff"] + rows["pbvs"])
    near = {k: sum(r["closest_distance"] < 0.03 for r in v) for k, v in rows.items()}
    wins = {k: sum(r["outcome"] == "success" for r in v) for k, v in rows.items()}
    outcomes = {k: [r["outcome"] for r in v] for k, v in rows.items()}
    assert near["ff"] > near["pbvs"], (near, outcomes)
    assert wins["ff"] > wins["pbvs"], (wins, outcomes)


def test_an_unlocked_wrist_gives_a_seven_joint_arm_that_runs(tmp_path: Path) -> None:
    """The paper's simulation study frees neoDavid's wrist (a 7-DoF arm, Sec. 6.4): the two
    joints become active, start at their locked values, and hold them in the pour postures."""
    robot = {"name": "neodavid", "unlock": ["wrist_2", "wrist_1"]}
    scenario = scenario_from_dict({"kind": "roly_poly", "duration": 0.3, "robot": robot}, tmp_path)
    spec = scenario.robot
    assert spec.arm_active[-2:] == ("wrist_1", "wrist_2") and spec.arm_locked == {}
    assert spec.full_joints == scenario_from_dict({"kind": "roly_poly"}, tmp_path).robot.full_joints
    assert len(spec.home_arm) == 7 and np.allclose(spec.home_arm[5:], [0.0, -0.35])  # robot.yaml's lock
    assert np.allclose(np.rad2deg(scenario.sequence.pour_posture), [25, 40, -10, 70, -60, 0, np.rad2deg(-0.35)])
    row = run_trial(scenario, 0, tmp_path)
    assert row["outcome"] in OUTCOMES and np.load(tmp_path / "trial_00000.npz")["q"].shape[1] == 27
    locked = scenario_from_dict({"kind": "roly_poly", "duration": 0.3}, tmp_path)
    assert row["start_x"] == run_trial(locked, 0)["start_x"]  # the same start for both arms
    with pytest.raises(ConfigError, match=r"robot.unlock: 'elbow' is not a locked arm joint of neodavid"):
        scenario_from_dict({"kind": "roly_poly", "robot": {"name": "neodavid", "unlock": ["elbow"]}}, tmp_path)
    from fingerflow.robots.load import available

    names = ", ".join(repr(n) for n in available())  # every robot folder, none listed twice
    with pytest.raises(ConfigError, match=rf"robot.name: must be one of \[{names}\], got 'nao'"):
        scenario_from_dict({"kind": "roly_poly", "robot": "nao"}, tmp_path)


@pytest.mark.parametrize("region", ["cone", "thumb"])
def test_starts_are_drawn_in_the_requested_region(region: str, tmp_path: Path) -> None:
    from fingerflow.robots.pinocchio_model import PinocchioRobot
    from fingerflow.scenarios.start import draw_setup, hand_start_x, start_region_test

    from fingerflow.flow import Region, semi_tangent_flow
    from fingerflow.hull import HandHull

    setup = {"start_region": region, "side": "palmar" if region == "cone" else "both"}
    scenario = scenario_from_dict({"kind": "roly_poly", "setup": setup}, tmp_path)
    robot = PinocchioRobot(scenario.robot)
    params = scenario.controller.finger_flow
    hull = HandHull(params.hull, params.hand_cage, params.object_radius)
    xs = np.array([hand_start_x(draw_setup(scenario, k, robot), robot, scenario) for k in range(8)])
    in_cone = semi_tangent_flow(hull, xs, params.flow).region == Region.CONE
    assert in_cone.all() if region == "cone" else not in_cone.any()
    assert all(start_region_test(scenario)(x) for x in xs)
    assert not start_region_test(scenario)(np.array([0.0, 0.3, 0.0]))  # beside the little finger


def test_the_roly_poly_stands_at_one_place_and_the_hand_starts_around_it(tmp_path: Path) -> None:
    """Sec. 6.4: the cylinder is placed on a table and the hand starts around it: every start
    has the object at setup.object_centre, the hand setup.start_distance from it on the side
    drawn for the trial (both sides drawn), the whole hand above the table's top (Sec. 6.1:
    "above the table"), and no joint within START_MARGIN of a limit; a place the arm cannot
    hold at the grasp pose, a pedestal the arm grazes holding it, and D_0 starts on the dorsal
    side, are refused, naming the field."""
    from fingerflow.robots.pinocchio_model import PinocchioRobot
    from fingerflow.robots.plant import Plant
    from fingerflow.scenarios.start import START_MARGIN, draw_setup, hand_start_x

    scenario = scenario_from_dict(load_mapping(SHIPPED["roly_poly"]), SHIPPED["roly_poly"].parent, "roly_poly")
    robot = PinocchioRobot(scenario.robot)
    lim = robot.limits()
    x_star = np.array([0.0, 0.0, scenario.controller.finger_flow.flow.attractor_height])
    low, high = scenario.setup["start_distance"]
    sides = set()
    for k in range(12):
        setup = draw_setup(scenario, k, robot)
        assert setup.scene.bottle is not None
        assert np.allclose(setup.scene.bottle.position, np.add(scenario.setup["object_centre"], [0, 0, 1e-4]))
        x = hand_start_x(setup, robot, scenario)
        assert low - 1e-3 <= np.linalg.norm(x - x_star) <= high + 1e-3
        assert (x[2] >= 0) == (setup.side == "palmar")
        assert np.all(setup.q_arm >= lim.lower[:5] + START_MARGIN - 1e-9)
        assert np.all(setup.q_arm <= lim.upper[:5] - START_MARGIN + 1e-9)
        plant = Plant(scenario.robot, setup.scene)
        q = scenario.robot.home()
        q[:5] = setup.q_arm
        plant.reset(q)
        hand = np.isin(plant.model.geom_bodyid, plant.index.hand_bodies)
        assert setup.scene.table is not None and plant.data.geom_xpos[hand, 2].min() > setup.scene.table.height
        sides.add(setup.side)
    assert sides == {"palmar", "dorsal"}
    # between the palm plane and x* the palm faces the object: those starts are palmar (Table 2's
    # trials 15 and 40 of seed 0 start there), and a scenario asking for dorsal starts never
    # draws one there
    asked = scenario_from_dict({**load_mapping(SHIPPED["roly_poly"]), "setup": {"side": "dorsal"}}, tmp_path)
    for k in (15, 40):
        x = hand_start_x(draw_setup(scenario, k, robot), robot, scenario)
        assert 0.0 <= x[2] < x_star[2] and draw_setup(scenario, k, robot).side == "palmar"
        assert hand_start_x(draw_setup(asked, k, robot), robot, asked)[2] < 0.0
    far = scenario_from_dict({"kind": "roly_poly", "setup": {"object_centre": [1.2, -0.4, 1.2]}}, tmp_path)
    with pytest.raises(ValueError, match=r"setup.object_centre \[1.2, -0.4, 1.2\]: the arm cannot hold"):
        draw_setup(far, 0, robot)
    wide = scenario_from_dict({"kind": "roly_poly", "setup": {"table_radius": 0.1}}, tmp_path)
    with pytest.raises(ValueError, match=r"setup.table_radius 0.1: the arm holding the grasp pose .* 2.4 mm"):
        draw_setup(wide, 0, robot)
    cone = scenario_from_dict({"kind": "roly_poly", "setup": {"start_region": "cone"}}, tmp_path)
    with pytest.raises(ValueError, match=r"set setup.side: palmar"):
        for k in range(10):  # a dorsal trial among them
            draw_setup(cone, k, robot)


def test_a_drawn_object_lies_where_the_arm_can_hold_it_at_the_grasp_pose(tmp_path: Path) -> None:
    """Sec. 6: the bottle is "always within the reachable space of the robot": a start place
    at which the arm cannot hold the object at the grasp pose within its limits is redrawn.
    The shipped tabletop's trials 1 and 4 (seed 0) were drawn at (0.30, 0.20, 1.15) and
    (0.15, 0.275, 1.15) m, across the body, where the 5 joints have no such posture (both
    failed); a table put where no place is reachable is refused, naming the fields. Without the
    check (``fingerflow pose``'s places) trial 1 stands where the kind put it."""
    from fingerflow.robots.grasp_reach import grasp_posture, solver_starts
    from fingerflow.robots.pinocchio_model import PinocchioRobot
    from fingerflow.scenarios.start import draw_setup

    scenario = scenario_from_dict(load_mapping(SHIPPED["tabletop"]), SHIPPED["tabletop"].parent, "tabletop")
    robot = PinocchioRobot(scenario.robot)
    params = scenario.controller.finger_flow
    x_star = np.array([0.0, 0.0, params.flow.attractor_height])
    for k in (1, 4):
        bottle = draw_setup(scenario, k, robot).scene.bottle
        assert bottle is not None
        centre = np.asarray(bottle.position)
        assert np.linalg.norm(centre[:2] - [0.3, 0.2]) > 1e-3 and np.linalg.norm(centre[:2] - [0.15, 0.275]) > 1e-3
        axis = np.asarray(bottle.orientation)[:, 2]
        rule = scenario.setup["grasp_reach_axis_deg"]  # the start rule's, not the pose itself
        assert grasp_posture(robot, centre, axis, x_star, params.desired_rotation, solver_starts(robot, 6), 0.0, rule)
    # the places as the kind puts them, over which `fingerflow pose` chooses the grasp pose
    unchecked = draw_setup(scenario, 1, robot, hold_check=False).scene.bottle
    assert unchecked is not None and np.allclose(unchecked.position[:2], [0.3, 0.2])
    far = scenario_from_dict(
        {
            **load_mapping(SHIPPED["tabletop"]),
            "setup": {"table_centre": [0.3, 0.2], "grid_span": 0.01, "table_heights": [1.0, 1.0, 1.0]},
        },
        tmp_path,
    )
    with pytest.raises(ValueError, match=r"cannot hold the object at the grasp pose there .*setup.table_centre"):
        draw_setup(far, 0, robot, tries=20)


def test_the_start_rule_can_ask_for_the_grasp_pose_itself(tmp_path: Path) -> None:
    """``setup.grasp_reach_axis_deg`` 0.4 and ``grasp_reach_margin`` 0.02 (the IK's) admit only
    places where the arm holds the grasp pose itself, every joint off its limits by the IK's
    margin: on the paper's 0.9 m table (the tabletop's trial 0) the 5 joints hold it nowhere, and
    the draw says which field decides; on the 1.1 m table (trial 2) the place it draws is held so.
    The shipped rule (29°, 0 rad) is the one every experiment was drawn with."""
    from fingerflow.robots.grasp_reach import grasp_posture, solver_starts
    from fingerflow.robots.pinocchio_model import PinocchioRobot
    from fingerflow.scenarios.start import draw_setup

    shipped = load_mapping(SHIPPED["tabletop"])
    rule = {"grasp_reach_axis_deg": 0.4, "grasp_reach_margin": 0.02}
    scenario = scenario_from_dict({**shipped, "setup": {**shipped["setup"], **rule}}, tmp_path)
    assert scenario_from_dict(shipped, tmp_path).setup["grasp_reach_axis_deg"] == 29.0
    robot = PinocchioRobot(scenario.robot)
    with pytest.raises(
        ValueError, match=r"cannot hold the object at the grasp pose there .*setup.grasp_reach_axis_deg"
    ):
        draw_setup(scenario, 0, robot, tries=100)
    bottle = draw_setup(scenario, 2, robot).scene.bottle
    assert bottle is not None and bottle.position[2] == pytest.approx(1.1 + 0.15, abs=1e-3)
    params = scenario.controller.finger_flow
    x_star = np.array([0.0, 0.0, params.flow.attractor_height])
    centre, axis = np.asarray(bottle.position), np.asarray(bottle.orientation)[:, 2]
    found = grasp_posture(robot, centre, axis, x_star, params.desired_rotation, solver_starts(robot, 6), 0.02)
    assert found is not None and found.axis_error_deg <= 0.4 and found.margin >= 0.02
    with pytest.raises(ConfigError, match=r"setup.grasp_reach_axis_deg"):
        scenario_from_dict({**shipped, "setup": {"grasp_reach_axis_deg": -1.0}}, tmp_path)
    with pytest.raises(ConfigError, match=r"setup.grasp_reach_axis_deg.*181"):
        scenario_from_dict({**shipped, "setup": {"grasp_reach_axis_deg": 181.0}}, tmp_path)


@pytest.mark.parametrize(
    ("kind", "trial", "before"),
    [("swinging_bottle", 45, (-0.15, -0.58, 1.30)), ("handover", 36, (0.11, -0.07, 0.86))],
)
def test_a_moving_object_moves_about_where_the_arm_can_hold_it(
    kind: str, trial: int, before: tuple[float, ...]
) -> None:
    """Sec. 6's "always within the reachable space of the robot" for an object that moves: the
    arm must hold it at the grasp pose where it moves about, too (``Placement.also_held``): the
    swinging bottle's rest under its anchor, the place the handover's human brings it to. Before
    0.22.0 only the start was checked: the shipped swinging bottle's trial 45 (seed 0) swung about
    a rest behind the shoulder, the handover's trial 36 was brought 86 cm above the floor at the
    chest, where the 5 joints have no such posture (both lost); now redrawn. Without the check
    (``fingerflow pose``'s places) they stand where the kind put them."""
    from fingerflow.robots.grasp_reach import grasp_posture, solver_starts
    from fingerflow.robots.pinocchio_model import PinocchioRobot
    from fingerflow.scenarios.start import draw_setup

    scenario = scenario_from_dict(load_mapping(SHIPPED[kind]), SHIPPED[kind].parent, kind)
    robot = PinocchioRobot(scenario.robot)
    params = scenario.controller.finger_flow
    x_star = np.array([0.0, 0.0, params.flow.attractor_height])

    def moves_about(hold_check: bool) -> np.ndarray:
        setup = draw_setup(scenario, trial, robot, hold_check=hold_check)
        bottle = setup.scene.bottle
        assert bottle is not None
        if kind == "handover":
            goal: np.ndarray = np.mean([target for _, target in setup.holder_path], axis=0)
            return goal
        assert bottle.rope_anchor is not None and bottle.rope_length is not None
        rest: np.ndarray = np.asarray(bottle.rope_anchor) - [0.0, 0.0, bottle.rope_length + bottle.height / 2]
        return rest

    checked, unchecked = moves_about(True), moves_about(False)
    assert np.allclose(unchecked, before, atol=0.01)
    assert np.linalg.norm(checked - unchecked) > 0.05
    upright = np.array([0.0, 0.0, 1.0])
    rule = scenario.setup["grasp_reach_axis_deg"]  # the start rule's, not the pose itself
    assert grasp_posture(robot, checked, upright, x_star, params.desired_rotation, solver_starts(robot, 6), 0.0, rule)


def test_an_experiment_starts_the_arm_inside_its_limits() -> None:
    """Issue 14: no start posture begins on a limit. The experiments' arm is drawn around home
    and clipped START_MARGIN inside the limits: the tabletop's trials 3, 12 and 18 (seed 0),
    drawn with shoulder_2 below its 0 rad limit, were put on it before 0.20.0."""
    from fingerflow.robots.pinocchio_model import PinocchioRobot
    from fingerflow.scenarios.start import START_MARGIN, draw_setup

    scenario = scenario_from_dict(load_mapping(SHIPPED["tabletop"]), SHIPPED["tabletop"].parent, "tabletop")
    robot = PinocchioRobot(scenario.robot)
    lim = robot.limits()
    n = len(scenario.robot.arm_active)
    margins = []
    for k in (3, 12, 18):
        q = draw_setup(scenario, k, robot).q_arm
        margins.append(min(np.min(q - lim.lower[:n]), np.min(lim.upper[:n] - q)))
    assert min(margins) >= START_MARGIN - 1e-12, margins


@pytest.mark.parametrize("robot", ["neodavid", "allegro_xarm7"])
@pytest.mark.parametrize("kind", KINDS)
def test_every_shipped_scenario_runs_with_every_shipped_robot(kind: str, robot: str, tmp_path: Path) -> None:
    """`robot: NAME` in any shipped scenario runs: the grasp sequence's postures and the
    confirmation's joint count come from the robot's own sequence.yaml."""
    data = {**load_mapping(SHIPPED[kind]), "robot": robot, "duration": 0.3}
    scenario = scenario_from_dict(data, tmp_path, kind)
    n_arm = len(scenario.robot.arm_active)
    assert len(scenario.sequence.pour_posture) == len(scenario.sequence.posture_gain) == n_arm
    assert scenario.sequence.joints_min == (6 if robot == "neodavid" else 5)
    row = run_trial(scenario, 0)
    assert row["outcome"] in OUTCOMES and row["simulated_s"] == pytest.approx(0.3, abs=0.002)


def test_the_objects_velocity_fed_forward_changes_the_hands_motion(tmp_path: Path) -> None:
    base = {"kind": "roly_poly", "duration": 0.3, "seed": 5, "tracker": {"perfect": True}}
    fed = {**base, "controller": {"object_velocity": True}}
    assert scenario_from_dict(fed, tmp_path).controller.object_velocity
    assert not scenario_from_dict(base, tmp_path).controller.object_velocity  # the paper's χ_o = 0
    a, b = run_trial(scenario_from_dict(base, tmp_path), 0), run_trial(scenario_from_dict(fed, tmp_path), 0)
    assert a["start_x"] == b["start_x"] and a["closest_distance"] != b["closest_distance"]


def _close(a: object, b: object, path: str = "", tolerance: float = 1e-12) -> None:
    """Equal, floats to ``tolerance`` relative (1e-12: JSON's round trip), at every depth."""
    if isinstance(a, float) and isinstance(b, float):
        assert a == b or abs(a - b) <= tolerance * max(abs(a), abs(b), 1.0), (path, a, b)
    elif isinstance(a, dict) and isinstance(b, dict):
        assert sorted(a) == sorted(b), (path, sorted(set(a) ^ set(b)))
        for key in a:
            _close(a[key], b[key], f"{path}.{key}", tolerance)
    elif isinstance(a, list) and isinstance(b, list):
        assert len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            _close(x, y, f"{path}[{i}]", tolerance)
    else:
        assert a == b, (path, a, b)


@pytest.fixture(scope="module")
def golden() -> tuple[dict[str, Any], dict[str, Any], dict[str, Any]]:
    """The reference file, the writing machine's fingerprint and this run's trials."""
    import json

    from tests.scenarios.golden import CASES, FILE, run_case, trials

    reference = json.loads(FILE.read_text())
    assert sorted(reference["trials"]) == sorted(f"{name}/{k}" for name in CASES for k in trials(name))
    runs = {key: run_case(key.split("/")[0], int(key.split("/")[1])) for key in reference["trials"]}
    return reference["trials"], reference["machine"], runs


def test_every_machine_gives_the_reference_trials_start(golden: tuple[dict[str, Any], ...]) -> None:
    """Issue 17: refactoring the trial (tasks, observers, the loop) must not move a row. The
    first ``EARLY`` seconds of every kind, controller and carrier, against digests written
    before (tests/scenarios/golden.py), on any machine."""
    from tests.scenarios.golden import EARLY_TOLERANCE

    reference, _, runs = golden
    for key, expected in reference.items():
        _close(runs[key]["early"], expected["early"], f"{key}.early", EARLY_TOLERANCE)


def test_the_writing_machine_gives_the_reference_rows_and_trajectories(golden: tuple[dict[str, Any], ...]) -> None:
    """The whole rows and trajectories, on a machine with the fingerprint of the one that wrote
    them (elsewhere a contact trial's rounding grows into other rows: golden.py)."""
    from tests.scenarios.golden import fingerprint

    reference, machine, runs = golden
    if machine != fingerprint():
        pytest.skip(f"written on {machine}, this is {fingerprint()}: only the trials' starts compare")
    for key, expected in reference.items():
        _close(runs[key], expected, key)
