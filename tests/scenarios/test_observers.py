"""The outcome bookkeeping: what a trial's row says, from the ticks it saw."""

from __future__ import annotations

import numpy as np
import pytest
from fingerflow.controllers.sequence import Phase
from fingerflow.scenarios.observers import LOST_TRACKING_S, Bookkeeper, Tick

DT = 0.001
ATTRACTOR = np.array([0.0, 0.0, 0.03])
FAR = ATTRACTOR + np.array([0.2, 0.0, 0.0])  # the object 20 cm from x*


def _tick(t: float, *, seen: bool, fresh: bool) -> Tick:
    """An approach tick with the object at ``FAR``, untouched."""
    q, torques = np.zeros(20), np.zeros(20)
    return Tick(t, np.eye(4), 0.0, np.eye(4), q, FAR, FAR, seen, fresh, None, torques, Phase.APPROACH, 0.0, None)


def _book(ticks: int, stale: slice) -> Bookkeeper:
    book = Bookkeeper(ATTRACTOR, lambda q, x: 2.0, DT, np.eye(3))
    for k in range(ticks):
        fresh = not (stale.start <= k < stale.stop)
        book.see(_tick(k * DT, seen=True, fresh=fresh), knocked_over=False)  # held, never lost
    return book


@pytest.mark.parametrize(("stale_s", "outcome"), [(0.5, "timeout"), (1.5, "lost_tracking")])
def test_a_track_counts_as_lost_by_its_time_without_a_fresh_measurement(stale_s: float, outcome: str) -> None:
    """The lost time is the time without a fresh sample, whether the estimate was held (the
    default tracker) or lost (a finite hold): a held pose is as blind as none."""
    book = _book(3000, slice(1000, 1000 + round(stale_s / DT)))
    assert book.lost_time == pytest.approx(stale_s, abs=DT)
    assert (book.lost_time > LOST_TRACKING_S) is (outcome == "lost_tracking")
    assert book.outcome(FAR, fell_off=False) == (outcome, False, False)
