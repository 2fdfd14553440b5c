"""The paper's rule for Q_f (Sec. 5): the object enters the hand cage before the fingers close.
Checked on starts of a seed the rule's gain for neoDavid was not chosen on (it was on seed 0)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

import numpy as np
import pytest
from fingerflow.robots.load import load_spec

from fingerflow.cage import cylinder_half_length
from fingerflow.closing import closing_check, closing_starts, finger_gain_candidates
from fingerflow.controller import FingerFlow
from fingerflow.kinematic import reach
from fingerflow.params import FingerFlowParams, spun

SEED = 11  # not the seed the rule's gain was chosen on
CHOSEN = np.array([1280.0, 1280.0, 260.0])  # `fingerflow closing --choose` for neoDavid (its README)


@pytest.fixture(scope="module")
def neodavid_ff() -> FingerFlow:
    return FingerFlow(load_spec("neodavid").finger_flow)


def test_the_rules_gain_passes_where_table_d9s_does_not(neodavid_ff: FingerFlow) -> None:
    starts = closing_starts(neodavid_ff, 16, SEED)
    chosen = closing_check(FingerFlow(replace(neodavid_ff.params, finger_gain=CHOSEN)), starts, SEED)
    assert chosen.passed, chosen
    paper = FingerFlow(replace(neodavid_ff.params, finger_gain=FingerFlowParams.default().finger_gain))
    report = closing_check(paper, starts, SEED)
    assert report.finger_gain == (80.0, 1.0, 260.0)
    assert not report.passed and report.entered > 0, report


def test_the_candidates_start_at_the_papers_gain() -> None:
    gains = finger_gain_candidates(np.array([80.0, 1.0, 260.0]), largest=4.0, axial=2.0)
    assert [g.tolist() for g in gains] == [
        [80.0, 1.0, 260.0],
        [160.0, 160.0, 260.0],
        [320.0, 320.0, 260.0],
        [160.0, 160.0, 520.0],
        [320.0, 320.0, 520.0],
    ]


def test_fingers_that_follow_exactly_and_a_bad_lag(neodavid_ff: FingerFlow) -> None:
    """Off the hull's axis: on it (x1 = x2 = 0) the meridian angle is undefined and the
    closed hand's Γ differs on its two sides (1.44 and 1.65 at x*), so a start exactly on it
    turns on the last bit of ᴴR_d (from x* the object drifts 4 mm once the fingers close)."""
    start = neodavid_ff.attractor + np.array([1e-3, 0.0, 0.2])
    out = reach(neodavid_ff, start, neodavid_ff.params.desired_rotation, close_fingers=True, finger_time_constant=0.0)
    assert out.position_error_m < 0.01 and out.finger_error_rad < 1e-6
    with pytest.raises(ValueError, match="finger_time_constant"):
        reach(neodavid_ff, start, np.eye(3), finger_time_constant=-1.0)


def test_a_long_objects_axis_is_checked_and_the_rules_gain_for_it_passes() -> None:
    """The 20 cm roly-poly (r_o 3 cm, x* 3 cm) held at the grasp pose's R_d: Table D.9's Q_f
    closes the thumb and index tips on its body; the gain `fingerflow closing --choose
    --object-height 0.2` picked on seed 0, diag(5120, 5120, 260), passes on another seed."""
    base = load_spec("neodavid").finger_flow
    paper = FingerFlowParams.default()  # Table D.9's Q_f, R_d and the paper's r_o/2 padding
    params = replace(
        base,
        hull=replace(base.hull, inflation=0.5),
        object_radius=0.03,
        object_extent="point",
        flow=replace(base.flow, attractor_height=0.03),
        finger_gain=paper.finger_gain,
        desired_rotation=spun(paper.desired_rotation, 40.0),
        stiffness=paper.stiffness,
        object_symmetry=paper.object_symmetry,
    )
    ff = FingerFlow(params)
    starts = closing_starts(ff, 6, SEED)
    half = cylinder_half_length(0.2, 0.03)
    chosen = closing_check(
        FingerFlow(replace(params, finger_gain=np.array([5120.0, 5120.0, 260.0]))), starts, SEED, half_length=half
    )
    assert chosen.passed, chosen
    table = closing_check(ff, starts, SEED, half_length=half)
    assert not table.passed and table.entered > 0, table
    # the centre alone misses what the axis shows
    assert closing_check(ff, starts, SEED).entered <= table.entered


def test_the_real_fingers_are_asked_only_while_the_object_is_out_of_the_cage(neodavid_ff: FingerFlow) -> None:
    starts = closing_starts(neodavid_ff, 3, SEED)
    seen: list[float] = []

    def far(centre: np.ndarray, axis: np.ndarray, q: np.ndarray) -> float:
        seen.append(float(np.linalg.norm(centre - neodavid_ff.attractor)))
        return 1.0

    clear = closing_check(neodavid_ff, starts, SEED, finger_clearance=far)
    plain = closing_check(neodavid_ff, starts, SEED)
    assert seen and min(seen) > neodavid_ff.params.object_radius  # never once caged (within r_o)
    assert clear.touched == 0 and clear.min_finger_clearance_uncaged_m == 1.0
    assert (clear.reached, clear.entered, clear.passed) == (plain.reached, plain.entered, plain.passed)
    assert plain.min_finger_clearance_uncaged_m == np.inf
    seen.clear()
    closing_check(neodavid_ff, starts[:1], SEED, finger_clearance=far, caged_distance=0.01)
    assert 0.01 < min(seen) < neodavid_ff.params.object_radius  # a stricter cage

    # the open hand overlaps it alike: the hull's coverage, not the closing's doing
    open_hand = closing_check(neodavid_ff, starts, SEED, finger_clearance=lambda c, a, q: -0.002)
    assert (open_hand.touched, open_hand.open_touched, open_hand.passed) == (0, 3, plain.passed)
    touching = closing_check(neodavid_ff, starts, SEED, finger_clearance=_closing_touches(neodavid_ff))
    assert touching.touched == 3 and touching.open_touched == 0 and not touching.passed
    assert touching.failed_start == 0


def _closing_touches(ff: FingerFlow) -> Callable[[np.ndarray, np.ndarray, np.ndarray], float]:
    """Fingers that overlap the object by 1 cm as soon as they leave the hand cage."""
    cage = ff.params.hand_cage
    return lambda c, a, q: 0.0 if np.array_equal(q, cage) else -0.01


def test_a_check_that_stops_at_its_first_failure_runs_the_named_starts_first(neodavid_ff: FingerFlow) -> None:
    starts = closing_starts(neodavid_ff, 4, SEED)
    report = closing_check(
        neodavid_ff, starts, SEED, finger_clearance=_closing_touches(neodavid_ff), stop_at_failure=True, first=[2]
    )
    assert (report.run, report.failed_start, report.touched, report.passed) == (1, 2, 1, False)
