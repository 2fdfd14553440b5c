"""The QP differential IK: limits hold, translation is tracked exactly, a peer agrees."""

from __future__ import annotations

import dataclasses

import numpy as np
import pinocchio as pin
import pytest
from fingerflow.controllers.ik import DifferentialIK
from fingerflow.controllers.params import IKParams
from fingerflow.robots.pinocchio_model import PinocchioRobot


def test_limits_hold_for_any_state_and_reference(neodavid_robot: PinocchioRobot, rng: np.random.Generator) -> None:
    """10⁴ configurations (a third on or next to a limit) and twists (a quarter ten times too fast)."""
    ik = DifferentialIK(neodavid_robot)
    lo, hi, vmax = ik.arm.lower, ik.arm.upper, ik.arm.velocity_limit
    dt = 1.0 / ik.rate_hz
    for k in range(10_000):
        q = rng.uniform(lo, hi)
        if k % 3 == 0:  # on a limit, or within 1 mrad of it
            pick = rng.random(ik.n) < 0.5
            q = np.where(pick, lo + rng.uniform(0, 1e-3, ik.n), hi - rng.uniform(0, 1e-3, ik.n))
        twist = rng.normal(size=6) * np.array([0.5, 0.5, 0.5, 2.0, 2.0, 2.0]) * (10.0 if k % 4 == 0 else 1.0)
        res = ik.solve(q, twist)
        after = q + res.velocity * dt
        assert np.all(np.isfinite(res.velocity))
        assert np.all(after >= lo - 1e-12) and np.all(after <= hi + 1e-12), (q, twist, res)
        assert np.all(np.abs(res.velocity) <= vmax + 1e-12)
    # where the translation is blocked entirely (s = 0 at a degenerate vertex) a solver may
    # give up: the command is then the damped least squares scaled into the limits, counted
    assert ik.counts["fallback"] < 0.01 * 10_000 and ik.counts["bad_input"] == 0
    arm = neodavid_robot.spec.arm_joints
    full = ik.joint_velocity(res, arm)
    assert full[arm.index("wrist_1")] == 0.0 and full[arm.index("wrist_2")] == 0.0


def test_reachable_translation_is_tracked_exactly(neodavid_robot: PinocchioRobot, rng: np.random.Generator) -> None:
    ik = DifferentialIK(neodavid_robot)
    span = ik.arm.upper - ik.arm.lower
    tracked = 0
    for _ in range(300):
        q = rng.uniform(ik.arm.lower + 0.2 * span, ik.arm.upper - 0.2 * span)
        twist = rng.normal(size=6) * 0.05
        res = ik.solve(q, twist)
        if res.scale == 1.0:
            tracked += 1
            assert res.translation_error < 1e-6
    assert tracked > 250


def test_the_posture_task_stays_out_of_the_translation(
    neodavid_robot: PinocchioRobot, rng: np.random.Generator
) -> None:
    base = IKParams.default()
    with_posture = DifferentialIK(neodavid_robot, dataclasses.replace(base, posture_weight=0.5))
    without = DifferentialIK(neodavid_robot, dataclasses.replace(base, posture_weight=0.0))
    span = with_posture.arm.upper - with_posture.arm.lower
    for _ in range(100):
        q = rng.uniform(with_posture.arm.lower + 0.2 * span, with_posture.arm.upper - 0.2 * span)
        twist = rng.normal(size=6) * 0.05
        a, b = with_posture.solve(q, twist), without.solve(q, twist)
        if a.scale != 1.0 or b.scale != 1.0:  # a velocity limit scales the translation
            continue
        j_v = a.jacobian[:3]
        assert np.linalg.norm(j_v @ a.velocity - j_v @ b.velocity) < 1e-6
        # closer to the posture task's velocity K_p (q_pref - q) than without it
        pull = with_posture.params.posture_gain * (with_posture.posture - q)
        assert np.linalg.norm(a.velocity - pull) <= np.linalg.norm(b.velocity - pull) + 1e-9


def test_agrees_with_pink(xarm_robot: PinocchioRobot, rng: np.random.Generator) -> None:
    """Same model, frame and target: pink's FrameTask toward the pose advanced by the twist."""
    import pink

    # λ / σ_min² sets how far both damped solutions sit from the exact one: keep it ≪ 1e-4
    params = dataclasses.replace(IKParams.default(), posture_weight=0.0, damping=1e-10)
    ik = DifferentialIK(xarm_robot, params)
    frame = xarm_robot.spec.frames["hand"]
    task = pink.FrameTask(frame, position_cost=1.0, orientation_cost=1.0)
    span = ik.arm.upper - ik.arm.lower
    checked = 0
    for _ in range(200):
        q = rng.uniform(ik.arm.lower + 0.25 * span, ik.arm.upper - 0.25 * span)
        if np.linalg.cond(ik.arm.jacobian(q)) > 30 or checked == 50:  # away from singularities
            continue
        twist = rng.normal(size=6) * 0.02
        ours = ik.solve(q, twist)
        assert ours.mode == "exact"
        q_pin = ik.arm.model_configuration(q)
        config = pink.Configuration(ik.arm.model, ik.arm.model.createData(), q_pin)
        task.set_target(config.get_transform_frame_to_world(frame) * pin.exp6(pin.Motion(twist / ik.rate_hz)))
        theirs_pin = pink.solve_ik(config, [task], 1.0 / ik.rate_hz, solver="daqp", damping=params.damping)
        theirs = ik.arm.active_order(theirs_pin)
        assert np.linalg.norm(ours.velocity - theirs) <= 1e-4 * np.linalg.norm(theirs), (ours.velocity, theirs)
        checked += 1
    assert checked >= 20


def test_bad_input_is_a_counted_zero_command_and_bad_setup_an_error(neodavid_robot: PinocchioRobot) -> None:
    ik = DifferentialIK(neodavid_robot)
    q = ik.arm.home
    for args in ((np.zeros(3), np.zeros(6)), (q, np.full(6, np.nan)), (q, np.zeros(5)), (q, [np.inf] * 6)):
        res = ik.solve(*args)
        assert res.mode == "bad_input" and np.all(res.velocity == 0.0)
    assert ik.counts["bad_input"] == 4
    with pytest.raises(ValueError, match="frame 'foot' is unknown"):
        DifferentialIK(neodavid_robot, frame="foot")
    with pytest.raises(ValueError, match="active joint 'knee' is unknown"):
        DifferentialIK(neodavid_robot, active=("knee",))
    with pytest.raises(ValueError, match="QP solver 'cplex' is unknown"):
        DifferentialIK(neodavid_robot, dataclasses.replace(IKParams.default(), solver="cplex"))


def _cost(ik: DifferentialIK, q: np.ndarray, twist: np.ndarray, velocity: np.ndarray) -> float:
    """The IK's objective without the scale term (orientation, posture, damping)."""
    p = ik.params
    j_w = ik.arm.jacobian(q)[3:]
    pull = p.posture_gain * (ik.posture - q)
    return float(
        p.orientation_weight * np.sum((j_w @ velocity - twist[3:]) ** 2)
        + p.posture_weight * np.sum((velocity - pull) ** 2)
        + p.damping * np.sum(velocity**2)
    )


def test_other_solvers_reach_the_same_optimum(neodavid_robot: PinocchioRobot, rng: np.random.Generator) -> None:
    """quadprog (active set, like DAQP) gives the same command to rounding; OSQP (ADMM) the
    same objective to its tolerance, when it converges (else a counted fallback)."""
    reference = DifferentialIK(neodavid_robot)
    quadprog = DifferentialIK(neodavid_robot, dataclasses.replace(IKParams.default(), solver="qpsolvers:quadprog"))
    osqp = DifferentialIK(neodavid_robot, dataclasses.replace(IKParams.default(), solver="osqp"))
    span = reference.arm.upper - reference.arm.lower
    compared = 0
    for _ in range(100):
        q = rng.uniform(reference.arm.lower + 0.1 * span, reference.arm.upper - 0.1 * span)
        twist = rng.normal(size=6) * 0.3
        a, b, c = reference.solve(q, twist), quadprog.solve(q, twist), osqp.solve(q, twist)
        if a.scale != 1.0:  # s < 1 can sit on a degenerate vertex
            continue
        compared += 1
        assert np.allclose(a.velocity, b.velocity, atol=1e-6 * (1 + np.abs(a.velocity).max())), (a, b)
        if c.mode in ("exact", "limited", "scaled"):
            assert c.translation_error <= 1e-6 + (1 - c.scale) * np.linalg.norm(twist[:3])
            assert _cost(osqp, q, twist, c.velocity) <= _cost(reference, q, twist, a.velocity) + 1e-3
    assert compared > 30


def test_a_limit_that_blocks_the_flow_makes_the_hand_slide_along_it(
    neodavid_robot: PinocchioRobot, rng: np.random.Generator
) -> None:
    """Where the exact direction is (nearly) blocked, the soft QP still makes progress along v."""
    ik = DifferentialIK(neodavid_robot)
    strict = DifferentialIK(neodavid_robot, dataclasses.replace(IKParams.default(), scale_min=0.0))
    slid = 0
    for _ in range(2000):
        q = np.where(rng.random(ik.n) < 0.5, ik.arm.lower, ik.arm.upper)
        twist = np.r_[rng.normal(size=3) * 0.3, np.zeros(3)]
        blocked, res = strict.solve(q, twist), ik.solve(q, twist)
        if blocked.scale < 0.05:
            v, j_v = twist[:3], res.jacobian[:3]
            progress, stalled = v @ (j_v @ res.velocity), v @ (j_v @ blocked.velocity)
            assert progress >= stalled - 1e-9
            slid += progress > stalled + 1e-3 * (v @ v)
    assert slid > 10


def test_a_point_makes_the_objects_relative_motion_exact(
    neodavid_robot: PinocchioRobot, rng: np.random.Generator
) -> None:
    """With the object's position x, the hand-fixed point at x moves at v + ω × x exactly, so the
    object moves relative to the hand by -(v + ω × x) whatever rotation the 5 joints achieve."""
    ik = DifferentialIK(neodavid_robot)
    span = ik.arm.upper - ik.arm.lower
    checked = 0
    for _ in range(200):
        q = rng.uniform(ik.arm.lower + 0.2 * span, ik.arm.upper - 0.2 * span)
        twist, x = rng.normal(size=6) * 0.05, rng.uniform(-0.2, 0.2, 3)
        res = ik.solve(q, twist, point=x)
        if res.scale != 1.0:
            continue
        jac = ik.arm.jacobian(q)
        v_hand, w_hand = jac[:3] @ res.velocity, jac[3:] @ res.velocity
        achieved = v_hand + np.cross(w_hand, x)
        assert np.allclose(achieved, twist[:3] + np.cross(twist[3:], x), atol=1e-9)
        checked += 1
    assert checked > 150
    assert ik.solve(ik.arm.home, np.zeros(6), point=np.array([np.nan, 0.0, 0.0])).mode == "bad_input"


def test_the_limits_hold_over_the_control_period_the_caller_runs_at(neodavid_robot: PinocchioRobot) -> None:
    """Issue 17: the IK's limit box was computed over ik.yaml's 1 ms while a 500 Hz controller
    held each command 2 ms; the period is now the caller's rate, one source."""
    fast, slow = DifferentialIK(neodavid_robot), DifferentialIK(neodavid_robot, rate_hz=500.0)
    q = fast.arm.upper - 1e-3  # 1 mrad inside every upper limit (within the margin)
    q = np.minimum(q, fast.arm.upper - fast.params.limit_margin - 1e-3)  # 1 mrad inside the margin
    twist = np.array([0.3, 0.3, 0.3, 1.0, 1.0, 1.0])
    for ik in (fast, slow):
        res = ik.solve(q, twist)
        after = q + res.velocity / ik.rate_hz
        assert np.all(after <= ik.arm.upper - ik.params.limit_margin + 1e-12)
    assert np.abs(slow.solve(q, twist).velocity).max() <= np.abs(fast.solve(q, twist).velocity).max() + 1e-12
    with pytest.raises(ValueError, match="rate_hz must be a finite rate > 0"):
        DifferentialIK(neodavid_robot, rate_hz=0.0)


def test_a_free_axis_gives_the_five_joints_the_turn_of_the_axis(
    neodavid_robot: PinocchioRobot, rng: np.random.Generator
) -> None:
    """With the object's axis free, the 5 joints have the 3 + 2 the task needs: the hand point
    at x moves exactly and the turn of the axis (ω without its part along the axis) is
    tracked exactly; without it the IK shares those 2 joints with the spin it cannot give
    (the posture task, which would pull on them too, is off here)."""
    ik = DifferentialIK(neodavid_robot, dataclasses.replace(IKParams.default(), posture_weight=0.0))
    span = ik.arm.upper - ik.arm.lower
    turned = spun = 0
    for _ in range(200):
        q = rng.uniform(ik.arm.lower + 0.2 * span, ik.arm.upper - 0.2 * span)
        twist, x = rng.normal(size=6) * 0.02, rng.uniform(-0.1, 0.1, 3)
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        free, full = ik.solve(q, twist, x, free_axis=axis * 3.0), ik.solve(q, twist, x)
        if free.mode != "exact" or full.mode != "exact":
            continue
        jac = ik.arm.jacobian(q)
        project = np.eye(3) - np.outer(axis, axis)
        for res in (free, full):  # the point's motion is exact either way
            achieved = jac[:3] @ res.velocity + np.cross(jac[3:] @ res.velocity, x)
            assert np.allclose(achieved, twist[:3] + np.cross(twist[3:], x), atol=1e-9)
        error = project @ (jac[3:] @ free.velocity - twist[3:])
        turned += int(np.linalg.norm(error) < 1e-3 * np.linalg.norm(twist[3:]))
        spun += int(np.linalg.norm(project @ (jac[3:] @ full.velocity - twist[3:])) < 1e-3 * np.linalg.norm(twist[3:]))
    assert turned > 150 and spun < 20, (turned, spun)
    assert ik.solve(ik.arm.home, np.zeros(6), free_axis=np.array([1.0, np.inf, 0.0])).mode == "bad_input"
    zero = ik.solve(ik.arm.home, np.ones(6) * 0.01, free_axis=np.zeros(3))  # no direction: nothing is free
    assert np.allclose(zero.velocity, ik.solve(ik.arm.home, np.ones(6) * 0.01).velocity)


def test_the_scale_weight_trades_the_translations_speed_for_the_turn(
    neodavid_robot: PinocchioRobot, rng: np.random.Generator
) -> None:
    """``s² - w_s s`` pulls the translation's speed share toward ``w_s / 2``: at 10⁴ (the core's)
    the translation keeps the flow's full speed and the turn gets what the joints' speed limits
    leave; at 1 (neoDavid's before 0.20.0) the hand moves at half the speed where nothing binds, and where the
    limits bind it gives up more of it for the turn. The direction is exact either way (but in
    the soft mode, which slides along a blocking limit)."""
    base = dataclasses.replace(IKParams.default(), posture_weight=0.0)
    strict = DifferentialIK(neodavid_robot, dataclasses.replace(base, scale_weight=1.0e4))
    half = DifferentialIK(neodavid_robot, dataclasses.replace(base, scale_weight=1.0))
    span = strict.arm.upper - strict.arm.lower
    slow = fast = 0
    errors: list[tuple[float, float]] = []
    for _ in range(300):
        q = rng.uniform(strict.arm.lower + 0.2 * span, strict.arm.upper - 0.2 * span)
        x, axis = rng.uniform(-0.2, 0.2, 3), rng.normal(size=3)
        for size, count in ((0.02, "slow"), (3.0, "fast")):
            twist = rng.normal(size=6) * size
            a, b = strict.solve(q, twist, x, free_axis=axis), half.solve(q, twist, x, free_axis=axis)
            for res in (a, b):  # the hand point at x moves along the flow's direction exactly
                if res.mode not in ("exact", "limited", "scaled"):  # soft: sliding along a limit
                    continue
                jac = strict.arm.jacobian(q)
                moved = jac[:3] @ res.velocity + np.cross(jac[3:] @ res.velocity, x)
                target = twist[:3] + np.cross(twist[3:], x)
                assert np.allclose(moved, res.scale * target, atol=1e-8 * (1.0 + np.linalg.norm(target)))
            if a.mode == "exact" and count == "slow":  # nothing binds: full speed, and half
                assert a.scale == 1.0 and abs(b.scale - 0.5) < 1e-6, (a.scale, b.scale)
                slow += 1
            main_qp = ("limited", "scaled")  # not soft: below s_min the soft QP slides along a limit
            if a.mode in main_qp and b.mode in main_qp and count == "fast":  # the speed limits bind
                assert b.scale <= a.scale + 1e-9  # the argmin of s is monotone in w_s
                turn = np.eye(3) - np.outer(axis, axis) / (axis @ axis)
                jac = strict.arm.jacobian(q)
                err_a = np.linalg.norm(turn @ (jac[3:] @ a.velocity - twist[3:]))
                err_b = np.linalg.norm(turn @ (jac[3:] @ b.velocity - twist[3:]))
                errors.append((float(err_a), float(err_b)))
                fast += 1
    assert slow > 150 and fast > 100, (slow, fast)
    err = np.array(errors)  # the turn the limits leave the hand, [rad/s]: at 10⁴, at 1
    assert np.median(err[:, 1]) < 0.5 * np.median(err[:, 0]), np.median(err, axis=0)
