from __future__ import annotations

import numpy as np
from fingerflow.controllers.baselines import PBVS, OpenLoopFF

from fingerflow.controller import FingerFlow
from fingerflow.kinematic import exp_so3, random_rotation


def test_pbvs_is_the_linear_law_everywhere(neodavid_ff: FingerFlow, rng: np.random.Generator) -> None:
    pbvs = PBVS(neodavid_ff)
    gain = np.diag([5.0, 5.0, 3.0])
    x_star = neodavid_ff.attractor
    for _ in range(20):
        x = x_star + rng.uniform(-0.3, 0.3, 3)
        out = pbvs.step(x, np.eye(3), neodavid_ff.params.hand_cage)
        assert np.allclose(out.object_velocity, -gain @ (x - x_star))
    inside = np.array([0.08, 0.0, 0.0])  # on a finger: FF would steer around, PBVS does not
    assert np.allclose(
        pbvs.step(inside, np.eye(3), neodavid_ff.params.hand_cage).object_velocity, -gain @ (inside - x_star)
    )


def test_pbvs_moves_the_object_in_a_straight_line_in_the_hand_frame(neodavid_ff: FingerFlow) -> None:
    """With A = diag(5, 5, 3) the path is straight wherever A acts isotropically: a start at
    the attractor's height (and along x3)."""
    pbvs = PBVS(neodavid_ff)
    x_star = neodavid_ff.attractor
    for start in (x_star + np.array([0.25, -0.1, 0.0]), x_star + np.array([0.0, 0.0, 0.3])):
        x, dt = start.copy(), 1e-3
        direction = (start - x_star) / np.linalg.norm(start - x_star)
        for _ in range(2000):
            x = x + pbvs.step(x, np.eye(3), neodavid_ff.params.hand_cage).object_velocity * dt
            off = (x - x_star) - ((x - x_star) @ direction) * direction
            assert np.linalg.norm(off) < 1e-12
        assert np.linalg.norm(x - x_star) < 1e-3


def test_open_loop_ff_ignores_the_object_after_t0(neodavid_ff: FingerFlow, rng: np.random.Generator) -> None:
    start, rotation = np.array([0.25, 0.1, 0.2]), random_rotation(rng)
    plan = OpenLoopFF(neodavid_ff, start, rotation, duration=2.0)
    # it takes no object input at all: its references are a function of time only
    assert np.array_equal(plan.step(0.5).hand_twist, plan.step(0.5).hand_twist)
    # replayed on a free-flying hand toward a still object it grasps like closed-loop FF ...
    hand_r, hand_p, dt = np.eye(3), np.zeros(3), plan.dt
    for k in range(round(plan.duration / dt)):
        twist = plan.step(k * dt).hand_twist
        hand_p = hand_p + hand_r @ twist[:3] * dt
        hand_r = hand_r @ exp_so3(twist[3:] * dt)
    assert np.allclose(hand_p, plan.final_hand_position)
    assert np.linalg.norm(hand_r.T @ (start - hand_p) - neodavid_ff.attractor) < 0.01
    # ... and does not notice the object move: the same references whatever happens
    assert np.all(plan.step(plan.duration + 1.0).hand_twist == 0.0)


def test_open_loop_ff_servoes_the_hand_back_onto_its_plan(neodavid_ff: FingerFlow, rng: np.random.Generator) -> None:
    """A hand that stalls (the arm saturated, the track lost) catches up with the planned
    trajectory: the pose servo, not a replay of twists, which would keep the offset."""
    import pinocchio as pin

    start = np.array([0.25, 0.1, 0.2])
    plan = OpenLoopFF(neodavid_ff, start, random_rotation(rng), duration=3.0)
    pose, dt = np.eye(4), plan.dt
    for k in range(round(plan.duration / dt)):
        if 300 <= k < 800:
            continue  # the hand stands still for half a second
        twist = plan.step(k * dt, pose).hand_twist
        pose[:3, 3] += pose[:3, :3] @ twist[:3] * dt
        pose[:3, :3] = pose[:3, :3] @ exp_so3(twist[3:] * dt)
    assert np.linalg.norm(pose[:3, 3] - plan.final_hand_position) < 1e-3
    assert np.linalg.norm(pin.log3(pose[:3, :3].T @ plan.final_hand_rotation)) < 1e-3
