"""The paper's rule for the finger gain ``Q_f`` of Eq. (33), as a check.

Sec. 5, after Eq. (33): ``Q_f`` is "chosen heuristically ensuring the object enters the hand
cage before the fingers close". Table D.9's ``Q_f = diag(80, 1, 260)`` is that choice for
DLR's hand; on another hand (or another hull) it need not be. The rule, made checkable: in the
kinematic closed loop (:func:`fingerflow.kinematic.reach`: the hand follows the twist exactly,
the object stands still, the fingers follow ``q_{f,r}(ε)``), from every start of the
``verify`` sweep (:func:`fingerflow.verify.sample_starts`, the hand cage's hull),

* the object reaches ``x*`` (within ``tolerance``);
* until it is caged (within ``caged_distance`` of ``x*``, default ``r_o``), the hull posed at
  the closing fingers never reaches its centre (``Γ ≥ 1``): the fingers never close over the
  object's path;
* given the hand's real geometry (``finger_clearance``, a robot's package has it: ``fingerflow
  robot closing``), until it is caged the closing fingers do not touch the object either:
  they overlap it by no more than the open hand would at the same pose (plus
  ``TOUCH_TOLERANCE``). The hull is the method's picture of the fingers, and where the real
  fingertips reach past it they pinch the object before it is in the cage. Where the open
  hand itself touches the object on its way in, the hull does not cover the hand there; that
  is reported (``open_touched``) but is not ``Q_f``'s to fix. In closed loop on
  neoDavid every grasp that held was confirmed within 1.4 cm of ``x*`` and 19 of 20 that
  dropped 1.4-3.1 cm from it, held by the fingertips (docs/results.md). A stricter cage (1 cm)
  picks a gain so steep that the fingers stay a quarter open where the object really rests,
  4-6 mm from ``x*`` on the palm, and the grasp never confirms (docs/results.md).

A long object (``half_length > 0``, a cylinder of height ``h`` has ``h/2 - r_o``) is taken as
the capsule of :mod:`fingerflow.cage`: the hull must reach no point of its axis, not only the
centre. Table D.9's ``Q_f`` on neoDavid with the 20 cm roly-poly fails this along the palm
normal too: the thumb and index tips pinch the bottle 4 cm above ``x*`` (``ε ≈ 0.66``).

:func:`choose_finger_gain` applies the rule: the controller's own ``Q_f`` (the paper's) if it
passes, else the first of :func:`finger_gain_candidates` that does: the palm-plane gains
``diag(k q_1, k q_1, q_3)``, ``k = 2, 4, ..., 64``, then the same with ``q_3`` doubled, up to
64 times. The palm-plane gains are taken equal because the hull is a surface of revolution
about ``x3`` and the flow acts in the object's own meridian plane: an object comes in along
any meridian, so the cage must stay open alike in all of them (Table D.9's ``q_2 = 1`` closes
the fingers on an object 30 cm off to the side along ``x2``: ``ε = 0.91``).

The fingers follow their targets with a lag (``finger_time_constant``): the plant's finger
servos reach a new target with a time constant of about 0.05 s (neoDavid's README).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np

from fingerflow._checks import FloatArray
from fingerflow.controller import FingerFlow
from fingerflow.kinematic import FingerClearance, random_rotation, reach
from fingerflow.verify import sample_starts

TOUCH_TOLERANCE = 1e-4
"""[m] Overlap the closing may add before it counts as a touch: ``ε`` never reaches 0, so
far from ``x*`` the fingers differ from the open hand's by a sliver."""


@dataclass(frozen=True)
class ClosingReport:
    """The rule's check over ``starts`` starts (``run`` of them, fewer if it stopped at the
    first failure): how many reached ``x*``, how many had the closing hull reach the object
    before it was caged (the smallest such ``Γ``), how many had the closing fingers touch it
    before it was caged, how many the open hand (the smallest finger clearance [m] while
    uncaged; ``inf`` when not checked), and the index of the first start that failed."""

    finger_gain: tuple[float, float, float]
    starts: int
    run: int
    reached: int
    entered: int
    touched: int
    open_touched: int
    min_gamma_uncaged: float
    min_finger_clearance_uncaged_m: float
    failed_start: int | None

    @property
    def passed(self) -> bool:
        return self.run == self.starts and self.reached == self.starts and self.entered == 0 and self.touched == 0


def closing_starts(ff: FingerFlow, count: int, seed: int, radius: float = 0.35) -> FloatArray:
    """``count`` starts of the ``verify`` sweep in ``B(x*, radius)`` outside the hand cage's hull."""
    return sample_starts(ff.hull(ff.params.hand_cage), ff.attractor, count, radius, np.random.default_rng(seed))


def closing_check(
    ff: FingerFlow,
    starts: FloatArray,
    seed: int = 0,
    duration: float = 6.0,
    dt: float = 1e-3,
    finger_time_constant: float = 0.05,
    tolerance: float = 0.01,
    half_length: float = 0.0,
    finger_clearance: FingerClearance | None = None,
    stop_at_failure: bool = False,
    first: Sequence[int] = (),
    caged_distance: float | None = None,
) -> ClosingReport:
    """Run the rule's check from every row of ``starts`` (object centres in ``{H}`` [m], each
    with a random orientation from ``seed``); fingers follow ``q_{f,r}`` with the given lag [s]
    (``0``: exactly); ``finger_clearance`` adds the real fingers; ``caged_distance`` [m]
    (default ``r_o``) is how near ``x*`` the object counts as caged; ``stop_at_failure`` ends the
    check at the first start that fails; the starts indexed by ``first`` run first (each start
    keeps its orientation). The loop runs at the controller's rate (``dt`` = 1 ms, as every
    shipped scenario): at 2 ms its own discretisation lets a start near the hull cross ``Γ = 1`` by
    0.3 % with the fingers held in the cage, which is not the closing law's doing."""
    rng = np.random.default_rng(seed)
    starts = np.asarray(starts, dtype=np.float64)
    rotations = [random_rotation(rng) for _ in starts]
    order = list(dict.fromkeys([*first, *range(len(starts))]))
    reached = entered = touched = open_touched = run = 0
    lowest, clearance, failed_start = np.inf, np.inf, None
    for index in order:
        out = reach(
            ff,
            starts[index],
            rotations[index],
            duration=duration,
            dt=dt,
            close_fingers=True,
            finger_time_constant=finger_time_constant,
            half_length=half_length,
            finger_clearance=finger_clearance,
            caged_distance=caged_distance,
        )
        run += 1
        failed = [
            out.position_error_m > tolerance,
            out.min_gamma_uncaged < 1.0,
            out.closing_overlap_m > TOUCH_TOLERANCE,
        ]
        reached += int(not failed[0])
        entered += int(failed[1])
        touched += int(failed[2])
        open_touched += int(out.open_overlap_m > 0.0)
        if out.min_gamma_uncaged < lowest:
            lowest = out.min_gamma_uncaged
        clearance = min(clearance, out.min_finger_clearance_uncaged_m)
        if any(failed) and failed_start is None:
            failed_start = index
            if stop_at_failure:
                break
    g = ff.params.finger_gain
    return ClosingReport(
        finger_gain=(float(g[0]), float(g[1]), float(g[2])),
        starts=len(starts),
        run=run,
        reached=reached,
        entered=entered,
        touched=touched,
        open_touched=open_touched,
        min_gamma_uncaged=float(lowest),
        min_finger_clearance_uncaged_m=float(clearance),
        failed_start=failed_start,
    )


def finger_gain_candidates(paper: FloatArray, largest: float = 64.0, axial: float = 64.0) -> list[FloatArray]:
    """The gains :func:`choose_finger_gain` tries, in order: ``paper``, then
    ``diag(k q_1, k q_1, m q_3)`` for ``m = 1, 2, ...`` up to ``axial`` and, for each ``m``,
    ``k = 2, 4, ...`` up to ``largest`` (the palm plane first: the paper's ``q_3`` is kept
    unless no palm-plane gain passes)."""
    out = [np.asarray(paper, dtype=np.float64)]
    m = 1.0
    while m <= axial:
        k = 2.0
        while k <= largest:
            out.append(np.array([k * paper[0], k * paper[0], m * paper[2]]))
            k *= 2.0
        m *= 2.0
    return out


def choose_finger_gain(
    ff: FingerFlow,
    starts: FloatArray,
    seed: int = 0,
    finger_time_constant: float = 0.05,
    half_length: float = 0.0,
    finger_clearance: FingerClearance | None = None,
    caged_distance: float | None = None,
) -> tuple[FloatArray, list[ClosingReport]]:
    """The first of :func:`finger_gain_candidates` (from the controller's own ``Q_f``) that
    passes :func:`closing_check` from ``starts``, with the report of every gain tried (a
    failing gain's check stops at its first failure, and the starts that failed run first
    for the next gain). Raises ``ValueError`` if none passes."""
    reports: list[ClosingReport] = []
    failed: list[int] = []
    for gain in finger_gain_candidates(ff.params.finger_gain):
        report = closing_check(
            FingerFlow(replace(ff.params, finger_gain=gain)),
            starts,
            seed,
            finger_time_constant=finger_time_constant,
            half_length=half_length,
            finger_clearance=finger_clearance,
            stop_at_failure=True,
            first=failed,
            caged_distance=caged_distance,
        )
        reports.append(report)
        if report.passed:
            return gain, reports
        if report.failed_start is not None and report.failed_start not in failed:
            failed.insert(0, report.failed_start)
    raise ValueError(f"no finger gain passes the closing rule; the last tried: {reports[-1]}")
