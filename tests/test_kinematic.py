from __future__ import annotations

import numpy as np

from fingerflow import FingerFlow
from fingerflow.kinematic import random_rotation, reach


def _starts(ff: FingerFlow, rng: np.random.Generator, count: int) -> list[np.ndarray]:
    hull = ff.hull(ff.params.hand_cage)
    out: list[np.ndarray] = []
    while len(out) < count:
        x = ff.attractor + rng.uniform(-0.35, 0.35, 3)
        if np.linalg.norm(x - ff.attractor) < 0.45 and hull.gamma(x[None])[0] > 1.01:
            out.append(x)
    return out


def test_free_flying_hand_reaches_the_grasp_pose_with_the_cage(ff: FingerFlow, rng: np.random.Generator) -> None:
    results = [reach(ff, x, random_rotation(rng), duration=4.0) for x in _starts(ff, rng, 10)]
    dist = [r.position_error_m for r in results]
    angle = [r.rotation_error_deg for r in results]
    print(f"cage: max distance {max(dist):.2e} m, max angle {max(angle):.2e} deg")
    assert max(dist) < 1e-3 and max(angle) < 1.0


# What `fingerflow closing --choose --starts 30` picks for the paper's hull: the smallest gain
# by the paper's rule for Q_f (the object enters the cage before the fingers close).
RULE_GAIN = (320.0, 320.0, 260.0)


def test_closing_fingers_cage_the_object_at_the_attractor_with_the_rules_gain(
    ff: FingerFlow, rng: np.random.Generator
) -> None:
    """With Table D.9's Q_f the closing law curls the fingertips over objects still ~10 cm
    from x* and some stall inside the hull (`fingerflow reach --trials 50 --seed 7`: 18 of 50);
    with the gain the closing rule picks, every start is caged at x*."""
    ruled = FingerFlow(ff.params.with_changes(finger_gain=np.array(RULE_GAIN)))
    results = [reach(ruled, x, random_rotation(rng), duration=4.0, close_fingers=True) for x in _starts(ff, rng, 10)]
    dist = [r.position_error_m for r in results]
    fingers = [r.finger_error_rad for r in results]
    print(f"closing: max distance {max(dist):.2e} m, max finger error {max(fingers):.2e} rad")
    assert max(dist) < 0.01 and max(fingers) < 1e-3


def test_closing_fingers_never_penetrate_and_mostly_cage(ff: FingerFlow, rng: np.random.Generator) -> None:
    """What does hold with closing fingers: the object ends at x* or stalls inside the hull
    (zero reference), never elsewhere, and most starts end caged at x*."""
    results = [reach(ff, x, random_rotation(rng), duration=4.0, close_fingers=True) for x in _starts(ff, rng, 10)]
    for r in results:
        assert r.position_error_m < 1e-3 or r.final_region.name == "INSIDE"
    caged = sum(r.position_error_m < 1e-2 for r in results)
    print(f"closing: {caged}/10 within 1 cm of x*")
    assert caged >= 5
