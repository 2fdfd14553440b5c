from __future__ import annotations

import numpy as np
import pytest
from fingerflow.robots.load import load_spec
from fingerflow.robots.plant import Plant
from fingerflow.robots.scene import GraspObject, Scene
from fingerflow.scenarios.tracker import Tracker, TrackerParams

from fingerflow._yaml import ConfigError


def _pose(x: float) -> np.ndarray:
    pose = np.eye(4)
    pose[0, 3] = x
    return pose


def test_samples_at_the_rate_and_delivers_after_the_latency() -> None:
    params = TrackerParams(rate_hz=30.0, latency=0.05, position_noise=0.0, orientation_noise_deg=0.0)
    tracker = Tracker(params, np.random.default_rng(0))
    dt, seen = 0.001, []
    for k in range(1001):
        t = k * dt
        tracker.observe(t, _pose(t))  # the object moves at 1 m/s along x
        est = tracker.estimate(t)
        if est.pose is not None:
            seen.append((t, est.pose[0, 3], est.age))
    assert tracker.counts.samples == 31  # t = 0, 1/30, ..., 1 s
    first_t, first_x, _ = seen[0]
    assert first_t == pytest.approx(0.05) and first_x == 0.0  # the sample of t = 0, 50 ms late
    ages = np.array([age for *_, age in seen])
    assert ages.min() >= 0.05 - 1e-9 and ages.max() <= 0.05 + 1 / 30 + 1e-9
    lag = np.array([t - x for t, x, _ in seen])  # how far behind the truth the estimate is
    assert np.allclose(lag, ages)


def test_noise_has_the_given_spread(rng: np.random.Generator) -> None:
    params = TrackerParams(rate_hz=1000.0, latency=0.0, position_noise=0.003, orientation_noise_deg=2.0)
    tracker = Tracker(params, rng)
    errors, angles = [], []
    for k in range(4000):
        tracker.observe(k * 0.001, np.eye(4))
        est = tracker.estimate(k * 0.001)
        assert est.pose is not None
        errors.append(est.pose[:3, 3])
        angles.append(np.arccos(np.clip((np.trace(est.pose[:3, :3]) - 1) / 2, -1, 1)))
    assert np.std(errors, axis=0) == pytest.approx([0.003] * 3, rel=0.1)
    assert np.sqrt(np.mean(np.square(angles))) == pytest.approx(np.radians(2.0), rel=0.1)


def test_dropouts_and_occlusion_hold_then_lose_the_track() -> None:
    params = TrackerParams(latency=0.0, hold_time=0.2, position_noise=0.0, orientation_noise_deg=0.0)
    blocked = {"now": False}
    tracker = Tracker(params, np.random.default_rng(0), visible=lambda: 0.4 if blocked["now"] else 1.0)
    statuses = []
    for k in range(1500):
        t = k * 0.001
        blocked["now"] = 0.5 <= t < 1.0  # the arm hides most of the object for half a second
        tracker.observe(t, np.eye(4))
        statuses.append(tracker.estimate(t).status)
    assert set(statuses[100:500]) == {"fresh"}
    assert "held" in statuses[500:700] and statuses[800] == "lost"  # held for hold_time, then lost
    assert statuses[1100] == "fresh"  # back once the line of sight is free
    assert tracker.counts.occluded == 15 and tracker.counts.losses == 1 and tracker.counts.lost_ticks > 0
    lossy = Tracker(TrackerParams(dropout=0.5), np.random.default_rng(1))
    for k in range(3000):
        lossy.observe(k * 0.001, np.eye(4))
    assert lossy.counts.dropped == pytest.approx(0.5 * lossy.counts.samples, rel=0.2)


def test_by_default_the_last_measurement_is_held_until_the_next_one() -> None:
    """The paper's loop never stops for the tracker: a hidden object's last pose is held for as
    long as it stays hidden (here 3 s), and the next sample replaces it."""
    params = TrackerParams(latency=0.0, position_noise=0.0, orientation_noise_deg=0.0)
    assert params.hold_time is None and TrackerParams.from_dict({"hold_time": None}).hold_time is None
    blocked = {"now": False}
    tracker = Tracker(params, np.random.default_rng(0), visible=lambda: 0.0 if blocked["now"] else 1.0)
    statuses, seen = [], []
    for k in range(4500):
        t = k * 0.001
        blocked["now"] = 0.5 <= t < 3.5
        tracker.observe(t, _pose(t))  # the object moves on while hidden
        estimate = tracker.estimate(t)
        assert estimate.pose is not None
        statuses.append(estimate.status)
        seen.append(estimate.pose[0, 3])
    assert set(statuses[600:3500]) == {"held"} and statuses[3550] == "fresh"
    held = seen[600:3500]
    assert max(held) == min(held) and 0.46 < held[0] <= 0.5  # the last sample before 0.5 s
    assert tracker.counts.losses == 0 and tracker.counts.lost_ticks == 0
    with pytest.raises(ConfigError, match=r"^tracker.hold_time: must be >= 0.0, got -1$"):
        TrackerParams.from_dict({"hold_time": -1})


def test_the_head_camera_sees_the_share_of_a_bottle_that_nothing_hides() -> None:
    spec = load_spec("neodavid")
    bottle = GraspObject(position=(0.9, -0.4, 1.0))
    points = bottle.sight_points()
    assert points.shape == (25, 3) and np.all(np.abs(points[:, 2]) < bottle.height / 2)
    assert np.all(np.hypot(points[:, 0], points[:, 1]) < bottle.radius)
    away = Plant(spec, Scene(bottle=GraspObject(position=(0.9, -0.9, 1.3))))  # nothing in between
    assert away.visible_share("bottle", points) == 1.0
    near = Plant(spec, Scene(bottle=bottle))  # below the hand: its lowest fifth behind the index finger
    assert near.visible_share("bottle", points) == pytest.approx(0.8)
    camera = near.frame_pose("camera")[:3, 3]
    behind_hand = near.frame_pose("hand")[:3, 3] + 0.6 * (near.frame_pose("hand")[:3, 3] - camera)
    hidden = Plant(spec, Scene(bottle=GraspObject(position=tuple(behind_hand))))
    assert 0.0 < hidden.visible_share("bottle", points) < 0.8  # the hand hides a part of it, not all
    assert hidden.visible_share("bottle", np.zeros((1, 3))) == 0.0  # its centre among the hidden


def test_a_sample_is_lost_only_when_less_than_min_visible_shows() -> None:
    params = TrackerParams(latency=0.0, position_noise=0.0, orientation_noise_deg=0.0, min_visible=0.5)
    for share, kept in ((0.49, False), (0.5, True), (1.0, True)):
        tracker = Tracker(params, np.random.default_rng(0), visible=lambda: share)  # noqa: B023 (used at once)
        for k in range(100):
            tracker.observe(k * 0.001, np.eye(4))
        assert (tracker.counts.occluded == 0) is kept, (share, tracker.counts)
    with pytest.raises(ConfigError, match=r"tracker.min_visible: must be > 0"):
        TrackerParams.from_dict({"min_visible": 0.0})


def test_bad_tracker_fields_are_named() -> None:
    with pytest.raises(ConfigError, match=r"tracker.rate_hz: must be > 0"):
        TrackerParams.from_dict({"rate_hz": 0})
    with pytest.raises(ConfigError, match=r"tracker.dropout: must be <= 1"):
        TrackerParams.from_dict({"dropout": 2})


def test_a_perfect_tracker_gives_the_true_pose_at_every_tick() -> None:
    params = TrackerParams.from_dict({"perfect": True, "dropout": 0.9, "position_noise": 0.1})
    seen = []
    tracker = Tracker(params, np.random.default_rng(0), visible=lambda: 0.0)
    for k in range(5):
        pose = np.eye(4)
        pose[:3, 3] = [0.001 * k, 0.0, 0.5]
        tracker.observe(k * 0.001, pose)
        estimate = tracker.estimate(k * 0.001)
        assert estimate.pose is not None and estimate.status == "fresh"
        seen.append(estimate.pose[0, 3])
    assert seen == [0.001 * k for k in range(5)]


@pytest.mark.parametrize("perfect", [True, False])
def test_the_velocity_is_the_difference_of_the_last_two_measurements(perfect: bool) -> None:
    params = TrackerParams(rate_hz=30.0, latency=0.05, position_noise=0.0, orientation_noise_deg=0.0, perfect=perfect)
    tracker = Tracker(params, np.random.default_rng(0))
    velocities = []
    for k in range(500):
        t = k * 0.001
        tracker.observe(t, _pose(0.4 * t))  # 0.4 m/s along x
        estimate = tracker.estimate(t)
        if estimate.velocity is not None:
            velocities.append(estimate.velocity)
    assert velocities and np.allclose(velocities, [0.4, 0.0, 0.0])
    fresh = Tracker(params, np.random.default_rng(0))
    fresh.observe(0.0, _pose(0.0))
    assert fresh.estimate(0.06).velocity is None  # one measurement: no velocity yet


def test_the_tracker_parameters_check_themselves() -> None:
    """Issue 17: the same bad value gets the same message from the constructor and a file."""
    import dataclasses

    import pytest
    from fingerflow.scenarios.tracker import TrackerParams

    from fingerflow._yaml import ConfigError

    with pytest.raises(ConfigError, match=r"^dropout: must be <= 1.0, got 1.5$"):
        dataclasses.replace(TrackerParams(), dropout=1.5)
    with pytest.raises(ConfigError, match=r"^tracker.dropout: must be <= 1.0, got 1.5$"):
        TrackerParams.from_dict({"dropout": 1.5})
    with pytest.raises(ConfigError, match=r"^tracker.perfect: must be true or false, got 'yes'$"):
        TrackerParams.from_dict({"perfect": "yes"})
    assert TrackerParams.from_dict({}) == TrackerParams()
