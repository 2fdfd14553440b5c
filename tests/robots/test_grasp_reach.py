"""Where the arm can hold the object at the grasp pose: the task Jacobian, the shipped place."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from fingerflow.controllers.params import IKParams
from fingerflow.robots.grasp_reach import (
    EXACT_AXIS_DEG,
    GraspPosture,
    grasp_posture,
    solver_starts,
    task_conditioning,
    task_jacobian,
)
from fingerflow.robots.pinocchio_model import PinocchioRobot
from fingerflow.robots.spec import RobotSpec
from fingerflow.scenarios.spec import load_scenario
from fingerflow.scenarios.study import STUDIES, load_study

from fingerflow.params import axis_angle, spun

UP = np.array([0.0, 0.0, 1.0])


def test_the_task_jacobian_is_the_derivative_of_the_point_and_the_axis(
    neodavid: RobotSpec, rng: np.random.Generator
) -> None:
    """Columns against central differences: the point x* moves in {H} as T's first 3 rows say;
    the axis turns at ``ω × a``, and T's last rows are ``(I - a aᵀ) ω = a × (ω × a)``."""
    robot = PinocchioRobot(neodavid)
    n = len(neodavid.arm_active)
    lim = robot.limits()
    x_star = np.array([0.01, -0.02, 0.03])
    for _ in range(5):
        q = neodavid.home()
        q[:n] = rng.uniform(lim.lower[:n] + 0.2, lim.upper[:n] - 0.2)
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        task = task_jacobian(robot, q, x_star, axis)
        rot = robot.frame_pose(q, "hand")[:3, :3]
        for i in range(n):
            h = 1e-6
            plus, minus = q.copy(), q.copy()
            plus[i] += h
            minus[i] -= h
            up, down = robot.frame_pose(plus, "hand"), robot.frame_pose(minus, "hand")
            point = rot.T @ ((up[:3, 3] + up[:3, :3] @ x_star) - (down[:3, 3] + down[:3, :3] @ x_star)) / (2 * h)
            turn = rot.T @ (up[:3, :3] @ axis - down[:3, :3] @ axis) / (2 * h)
            assert np.allclose(task[:3, i], point, atol=1e-7)
            assert np.allclose(task[3:, i], np.cross(axis, turn), atol=1e-7)
        assert task_conditioning(robot, q, x_star, axis) == np.linalg.svd(task, compute_uv=False)[-1]


def _rules(name: str = "ladder") -> np.ndarray:
    return load_study(STUDIES[name], trials=1).cells[0].scenario.controller.finger_flow.desired_rotation


def test_the_roly_polys_place_holds_the_rules_grasp_pose_well_inside_the_limits(neodavid: RobotSpec) -> None:
    """The shipped roly-poly stands where the 5 joints hold the rules' grasp pose far from
    their limits and from a singular task; with the wrist straight (the lock this model
    had) the same pose there is singular: the lock of robot.yaml is what makes it reachable."""
    scenario = load_scenario("scenarios/roly_poly.yaml")
    centre = np.asarray(scenario.setup["object_centre"])
    x_star = np.array([0.0, 0.0, scenario.controller.finger_flow.flow.attractor_height])

    def posture(spec: RobotSpec) -> GraspPosture | None:
        robot = PinocchioRobot(spec)
        return grasp_posture(robot, centre, UP, x_star, _rules(), solver_starts(robot, 6))

    shipped = posture(neodavid)
    assert shipped is not None and shipped.margin > 0.5 and shipped.conditioning > 0.08, shipped
    straight = posture(dataclasses.replace(neodavid, arm_locked={"wrist_1": 0.0, "wrist_2": 0.0}))
    assert straight is None or straight.conditioning < 0.01, straight
    paper = axis_angle(np.array([1.0, 0.0, 0.0]), np.pi / 2)  # Table D.9's pose is not held there
    robot = PinocchioRobot(neodavid)
    found = grasp_posture(robot, centre, UP, x_star, paper, solver_starts(robot, 6))
    assert found is None or found.margin < 0.1 or found.conditioning < 0.05


def test_the_bottles_spin_is_the_one_the_cage_admits_and_the_arm_holds_best_below_the_shoulder(
    neodavid: RobotSpec,
) -> None:
    """The experiments' 30 cm bottle on the tabletop: of the grasp pose's spins, the cage rule
    admits 21-50° (20°: clearance 0.998) and, on places of the 1 m table, the arm holds the
    scenario's 25° (conditioning ~0.05) where it cannot hold the robot's 40° (before 0.26.0 the
    fit passed it on a limit, the axis off, singular); 5° and 20° are out."""
    from fingerflow.robots.grasp_reach import choose_grasp_spin, spin_reach

    from fingerflow.controller import FingerFlow

    scenario = load_scenario("scenarios/tabletop.yaml")
    ff = FingerFlow(scenario.controller.finger_flow)
    assert np.allclose(ff.params.desired_rotation, spun(neodavid.finger_flow.desired_rotation, -15.0))
    robot = PinocchioRobot(neodavid)
    centres = [np.array([0.3, -0.1, 1.15]), np.array([0.375, -0.175, 1.15]), np.array([0.3, -0.25, 1.15])]  # table 1 m
    reaches = spin_reach(robot, ff, centres, [-20.0, -5.0, 0.0, 15.0], solver_starts(robot, 6))
    by_spin = {r.spin_deg: r for r in reaches}
    assert not by_spin[-20.0].admissible and not by_spin[-5.0].admissible
    assert by_spin[-5.0].cage_clearance == pytest.approx(0.998, abs=1e-3) and by_spin[-5.0].reached == 0.0
    own, robots = by_spin[0.0], by_spin[15.0]
    assert own.admissible and robots.admissible and own.reached == 1.0 and robots.reached == 0.0
    assert own.conditioning > 0.04 and robots.conditioning == 0.0, (own, robots)
    assert choose_grasp_spin(reaches) == own
    assert choose_grasp_spin([by_spin[-20.0], by_spin[-5.0]]) is None


def test_a_grasp_posture_keeps_the_arm_clear_of_the_robots_own_body(
    neodavid: RobotSpec, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A bottle on the tabletop's 1 m table at (0.1, 0.05) m, a hand's width in front of the
    chest: the arm holds the pose there within its limits only with the forearm 17 mm into the
    torso, so it cannot take it (before 0.22.0 the tabletop's trials 24 and 45, seed 0, started
    at such a place and stalled with the forearm pressed on the torso, at the joints of the
    last line below); 5 cm farther out the posture is clear. The body gap is positive with the
    arm at home, hanging beside the torso."""
    robot = PinocchioRobot(neodavid)
    assert 0.005 < robot.body_gap(neodavid.home()) < 0.05
    _, x_star, rotation = _scenario_posture(robot, "tabletop", TABLETOP_PLACE)
    starts = solver_starts(robot, 6)
    chest, out = np.array([0.1, 0.05, 1.15]), np.array([0.15, 0.05, 1.15])
    assert grasp_posture(robot, chest, UP, x_star, rotation, starts) is None
    held = grasp_posture(robot, out, UP, x_star, rotation, starts)
    assert held is not None
    q = neodavid.home()
    q[: len(held.q)] = held.q
    assert robot.body_gap(q) >= 0.0
    with monkeypatch.context() as body_ignored:
        body_ignored.setattr(robot, "body_gap", lambda q: 1.0)
        into = grasp_posture(robot, chest, UP, x_star, rotation, starts)
    assert into is not None
    q[: len(into.q)] = into.q
    assert -0.03 < robot.body_gap(q) < 0.0, "the pose at the chest is refused for the body, not the limits"
    q[:5] = [-0.066, 0.115, 0.661, 1.594, 0.096]  # trial 45's arm 3 s in, stalled on the torso
    assert -0.01 < robot.body_gap(q) < 0.0  # in MuJoCo the forearm 3 mm into it, pressing 690 N


def test_a_grasp_posture_holds_the_pose_it_is_found_for(neodavid: RobotSpec) -> None:
    """At a place of the tabletop experiment (seed 2, trial 21: the 0.9 m table) the exact pose
    lies beyond a joint limit: ``grasp_posture`` finds none (before 0.26.0 one bound of 0.5 on
    the whole residual passed the fit that stops on the limit, the axis 14° off; docs/results.md,
    0.25.0, "The experiments' places"). Where it finds one the axis is within
    :data:`EXACT_AXIS_DEG` and ``x*`` within 0.25 mm (the next test); with the IK's margin asked
    for, every joint is that far inside its limits."""
    robot = PinocchioRobot(neodavid)
    found, x_star, rotation = _scenario_posture(robot, "tabletop", TABLETOP_PLACE)
    assert found is None, f"the posture holds the axis {found.axis_error_deg:.1f}° off"
    margin = IKParams.for_robot(neodavid).limit_margin
    on_a_limit = np.array([0.2, 0.125, 1.15])  # the 1 m table: the pose held with a joint on its limit
    found = grasp_posture(robot, on_a_limit, UP, x_star, rotation, solver_starts(robot, 6))
    assert found is not None and found.margin < margin
    assert grasp_posture(robot, on_a_limit, UP, x_star, rotation, solver_starts(robot, 6), margin) is None


TABLETOP_PLACE = np.array([0.3, -0.025, 1.05])  # seed 2, trial 21: the exact pose lies beyond a limit


def _scenario_posture(
    robot: PinocchioRobot, name: str, place: np.ndarray
) -> tuple[GraspPosture | None, np.ndarray, np.ndarray]:
    """The grasp posture at ``place`` for the shipped scenario ``name``'s ``x*`` and ``ᴴR_d``:
    ``(posture, x*, ᴴR_d)``."""
    ff = load_scenario(f"scenarios/{name}.yaml").controller.finger_flow
    x_star = np.array([0.0, 0.0, ff.flow.attractor_height])
    rotation = np.asarray(ff.desired_rotation)
    return grasp_posture(robot, place, UP, x_star, rotation, solver_starts(robot, 6)), x_star, rotation


def test_a_grasp_postures_axis_error_is_the_angle_it_holds_the_axis_at(neodavid: RobotSpec) -> None:
    """``GraspPosture.axis_error_deg`` is the angle between the object's axis and ``ᴴR_d``'s at
    the fitted joints (forward kinematics), with ``x*`` on the centre, at a place of the 1 m
    table and at the roly-poly's."""
    robot = PinocchioRobot(neodavid)
    n = len(neodavid.arm_active)
    roly_poly = np.asarray(load_scenario("scenarios/roly_poly.yaml").setup["object_centre"])
    for name, place in (("tabletop", np.array([0.25, -0.1, 1.15])), ("roly_poly", roly_poly)):
        found, x_star, rotation = _scenario_posture(robot, name, place)
        assert found is not None
        q = neodavid.home()
        q[:n] = found.q
        hand = robot.frame_pose(q, "hand")
        assert np.linalg.norm(hand[:3, 3] + hand[:3, :3] @ x_star - place) < 2.5e-4
        held = hand[:3, :3] @ rotation[:, 2]
        angle = float(np.degrees(np.arccos(np.clip(held @ UP, -1.0, 1.0))))
        assert found.axis_error_deg == pytest.approx(angle, abs=1e-4)  # arccos near 1: ~1e-6°
        assert found.axis_error_deg <= EXACT_AXIS_DEG
