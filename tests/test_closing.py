"""The paper's rule for Q_f (Sec. 5): the object enters the hand cage before the fingers close.
Checked on starts of a seed the rule's gain for neoDavid was not chosen on (it was on seed 0)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from fingerflow.robots.spec import load_spec

from fingerflow.closing import closing_check, closing_starts, finger_gain_candidates
from fingerflow.controller import FingerFlow
from fingerflow.kinematic import reach
from fingerflow.params import FingerFlowParams

SEED = 11  # not the seed the rule's gain was chosen on
CHOSEN = np.array([1280.0, 1280.0, 260.0])  # `fingerflow closing --choose` for neoDavid (its README)


@pytest.fixture(scope="module")
def neodavid_ff() -> FingerFlow:
    return FingerFlow(load_spec("neodavid").finger_flow)


def test_the_rules_gain_passes_where_table_d9s_does_not(neodavid_ff: FingerFlow) -> None:
    starts = closing_starts(neodavid_ff, 16, SEED)
    chosen = closing_check(FingerFlow(replace(neodavid_ff.params, finger_gain=CHOSEN)), starts, SEED)
    assert chosen.passed, chosen
    paper = FingerFlow(replace(neodavid_ff.params, finger_gain=FingerFlowParams().finger_gain))
    report = closing_check(paper, starts, SEED)
    assert report.finger_gain == (80.0, 1.0, 260.0)
    assert not report.passed and report.entered > 0, report


def test_the_candidates_start_at_the_papers_gain() -> None:
    gains = finger_gain_candidates(np.array([80.0, 1.0, 260.0]), largest=8.0)
    assert [g.tolist() for g in gains] == [
        [80.0, 1.0, 260.0],
        [160.0, 160.0, 260.0],
        [320.0, 320.0, 260.0],
        [640.0, 640.0, 260.0],
    ]


def test_fingers_that_follow_exactly_and_a_bad_lag(neodavid_ff: FingerFlow) -> None:
    start = neodavid_ff.attractor + np.array([0.0, 0.0, 0.2])
    out = reach(neodavid_ff, start, neodavid_ff.params.desired_rotation, close_fingers=True, finger_time_constant=0.0)
    assert out.position_error_m < 0.01 and out.finger_error_rad < 1e-6
    with pytest.raises(ValueError, match="finger_time_constant"):
        reach(neodavid_ff, start, np.eye(3), finger_time_constant=-1.0)
