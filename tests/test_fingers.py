from __future__ import annotations

import itertools

import numpy as np
import pytest

from fingerflow import FingerFlow
from fingerflow._yaml import ConfigError
from fingerflow.fingers import closing_direction, closing_ratio, engaged, finger_targets


def test_closing_ratio_is_eq_33(ff: FingerFlow, rng: np.random.Generator) -> None:
    gain = ff.params.finger_gain
    assert np.allclose(gain, [80.0, 1.0, 260.0])
    assert closing_ratio(np.zeros(3), gain) == 1.0
    err = rng.normal(size=(100, 3)) * 0.1
    assert np.allclose(closing_ratio(err, gain), np.exp(-(err**2 * gain).sum(axis=1)))
    # slower along x2 (the bottle's axis under ᴴR_d = R_x(π/2)) than along x1 and x3
    d = np.eye(3) * 0.1
    eps = closing_ratio(d, gain)
    assert eps[1] > eps[0] > eps[2]


def test_targets_blend_cage_and_power_grasp(ff: FingerFlow) -> None:
    p = ff.params
    assert np.array_equal(finger_targets(0.0, p.hand_cage, p.power_grasp), p.hand_cage)
    assert np.array_equal(finger_targets(1.0, p.hand_cage, p.power_grasp), p.power_grasp)
    assert np.allclose(p.hand_cage[:4], [-0.524, 0.524, 0.0, 0.0])  # Table D.9
    assert np.allclose(p.power_grasp[16:], [0.0, 0.7, 0.5, 0.5])


def test_the_closing_filter_is_a_first_order_low_pass(ff: FingerFlow) -> None:
    """ε_f(k) = ε_f(k-1) + (1 - e^{-Δt/τ}) (ε(k) - ε_f(k-1)): a unit step reaches 1 - 1/e
    after τ, stays in [0, 1], ignores a non-finite ε, and τ = 0 passes ε through."""
    from fingerflow.fingers import ClosingFilter

    tau, dt = 0.1, 1e-3
    f = ClosingFilter(tau, dt)
    assert f.value is None
    assert f.update(0.0) == 0.0  # starts at its first input
    values = [f.update(1.0) for _ in range(round(tau / dt))]
    assert abs(values[-1] - (1.0 - np.exp(-1.0))) < 1e-12
    assert all(0.0 <= a < b <= 1.0 for a, b in itertools.pairwise(values))
    before = f.value
    assert f.update(float("nan")) == before and f.update(float("inf")) == before
    assert f.update(5.0) <= 1.0 and f.update(-5.0) >= 0.0  # clipped to ε's range
    f.reset()
    assert f.update(0.3) == 0.3
    through = ClosingFilter(0.0, dt)
    assert [through.update(e) for e in (0.2, 0.9, 0.1)] == [0.2, 0.9, 0.1]
    for bad in (-0.1, float("nan"), float("inf")):
        with pytest.raises(ValueError, match="time_constant"):
            ClosingFilter(bad, dt)
    with pytest.raises(ValueError, match="period"):
        ClosingFilter(tau, 0.0)
    # the paper's law by default; the controller builds it from its parameters
    assert ff.params.closing_time_constant == 0.0
    assert ff.closing_filter(dt).time_constant == 0.0
    assert np.array_equal(ff.finger_targets(0.25), finger_targets(0.25, ff.params.hand_cage, ff.params.power_grasp))


def test_a_step_of_the_tracked_position_reaches_the_fingers_smoothly() -> None:
    """With neoDavid's parameters and τ_ε = 0.1 s, a 1 cm step of the object off x* (a 30 Hz
    sample) moves the filtered ε by at most Δt/τ_ε of its jump per tick; the law itself jumps."""
    from fingerflow.robots.load import load_spec

    shipped = load_spec("neodavid").finger_flow
    assert shipped.closing_time_constant == 0.0  # the paper's law is shipped (finger_flow.yaml)
    ff = FingerFlow(shipped.with_changes(closing_time_constant=0.1))
    q = ff.params.hand_cage
    rotation = ff.params.desired_rotation
    at, off = ff.attractor, ff.attractor + np.array([0.01, 0.0, 0.0])
    f = ff.closing_filter(1e-3)
    e0 = f.update(ff.step(at, rotation, q).closing)
    raw = ff.step(off, rotation, q).closing
    e1 = f.update(raw)
    assert raw < e0 - 0.1  # the law itself jumps
    assert 0.0 < e0 - e1 <= (e0 - raw) * 1e-3 / 0.1 + 1e-12
    with pytest.raises(ConfigError, match="closing_time_constant"):
        shipped.with_changes(closing_time_constant=-1.0)


def test_the_closing_hold_closes_the_fingers_on_what_is_between_thumb_and_finger() -> None:
    """``ε_f(k) = min(1, max(ε_l(k), ε_f(k-1) + ρ Δt))`` while opposed once ``ε_f(k-1) ≥ ε_h``,
    else the filter's ``ε_l``: the fingers do not reopen on what they feel and close on at
    ``ρ``, and follow the law again once the thumb or every finger has lost the object;
    ``ρ = 0`` only keeps ``ε``; ``ε_h = None`` is the paper's law."""
    from fingerflow.fingers import ClosingFilter

    dt = 0.05
    steps = [(0.2, True), (0.6, False), (0.3, True), (0.3, True), (0.9, True), (0.1, False), (0.3, True)]
    ramp = ClosingFilter(0.0, dt, hold=0.5, hold_rate=2.0)  # +0.1 a period while held
    # below ε_h opposition changes nothing; from it ε does not fall and rises by ρ Δt, or
    # follows a law that closes faster; released, the law again
    got = [ramp.update(e, o) for e, o in steps]
    assert got == pytest.approx([0.2, 0.6, 0.7, 0.8, 0.9, 0.1, 0.3], abs=1e-12)
    assert ramp.update(0.6, True) == pytest.approx(0.6, abs=1e-12)  # from 0.3 < ε_h: not held yet
    assert [ramp.update(0.0, True) for _ in range(5)] == pytest.approx([0.7, 0.8, 0.9, 1.0, 1.0], abs=1e-12)
    keep = ClosingFilter(0.0, dt, hold=0.5)  # ρ = 0 (0.8.0's hold): ε kept where it was
    assert [keep.update(e, o) for e, o in steps] == [0.2, 0.6, 0.6, 0.6, 0.9, 0.1, 0.3]
    full = ClosingFilter(0.0, dt, hold=0.0, hold_rate=100.0)
    full.update(0.4, True)
    assert full.update(0.0, True) == 1.0  # never above the power grasp
    paper = ClosingFilter(0.0, dt, hold_rate=2.0)
    assert [paper.update(e, o) for e, o in steps] == [e for e, _ in steps]
    # with the low-pass: released, the fingers open from where the hold left them through it
    lagged = ClosingFilter(0.1, dt, hold=0.0)
    lagged.update(0.8, True)
    assert lagged.update(0.0, True) == 0.8 and lagged.update(1.0, True) > 0.8  # held: resumes from its state
    before, gain = lagged.value, -np.expm1(-dt / 0.1)
    assert before is not None
    assert lagged.update(0.0, False) == pytest.approx(before * (1.0 - gain), abs=1e-15)  # released: the low-pass
    assert ramp.update(float("nan"), True) == ramp.value  # a value that is not finite changes nothing
    for bad in (-0.1, 1.5, float("nan")):
        with pytest.raises(ValueError, match="hold"):
            ClosingFilter(0.0, dt, hold=bad)
    for bad in (-1.0, float("inf"), float("nan")):
        with pytest.raises(ValueError, match="hold_rate"):
            ClosingFilter(0.0, dt, hold=0.5, hold_rate=bad)


def test_the_fingers_reopen_no_faster_than_the_open_rate() -> None:
    """``ε_f(k) = max(ε_c(k), ε_f(k-1) - ρ_o Δt)``: ``ε`` falls by at most ``ρ_o Δt`` a
    period, rises as the law (or the hold) has it; ``ρ_o = None`` is the paper's law."""
    from fingerflow.fingers import ClosingFilter

    dt = 0.05
    bounded = ClosingFilter(0.0, dt, open_rate=2.0)  # -0.1 a period at most
    got = [bounded.update(e) for e in (0.6, 0.0, 0.0, 0.45, 0.9, 0.85, 0.0)]
    assert got == pytest.approx([0.6, 0.5, 0.4, 0.45, 0.9, 0.85, 0.75], abs=1e-12)
    assert [bounded.update(0.0) for _ in range(9)][-1] == 0.0  # let go in the end: never below 0
    held = ClosingFilter(0.0, dt, hold=0.5, hold_rate=2.0, open_rate=2.0)  # the hold still closes on
    assert [held.update(e, o) for e, o in ((0.6, True), (0.0, True), (0.0, False))] == pytest.approx(
        [0.6, 0.7, 0.6], abs=1e-12
    )
    paper = ClosingFilter(0.0, dt)
    assert paper.open_rate is None and [paper.update(e) for e in (0.6, 0.0)] == [0.6, 0.0]
    for bad in (0.0, -1.0, float("inf"), float("nan")):
        with pytest.raises(ValueError, match="open_rate"):
            ClosingFilter(0.0, dt, open_rate=bad)


def test_the_closing_hold_is_a_checked_parameter_the_paper_leaves_off(ff: FingerFlow) -> None:
    from fingerflow.robots.load import load_spec

    assert ff.params.closing_hold is None and ff.closing_filter(1e-3).hold is None
    shipped = load_spec("neodavid").finger_flow
    assert shipped.closing_hold == 0.5 and FingerFlow(shipped).closing_filter(1e-3).hold == 0.5  # neoDavid's
    assert FingerFlow(shipped.with_changes(closing_hold=None)).closing_filter(1e-3).hold is None
    assert ff.params.closing_hold_rate == 0.0 and shipped.closing_hold_rate == 2.0  # neoDavid's
    assert FingerFlow(shipped).closing_filter(1e-3).hold_rate == 2.0
    for bad in (1.5, -0.1, "half", float("inf")):
        with pytest.raises(ConfigError, match="closing_hold"):
            shipped.with_changes(closing_hold=bad)
    for bad in (-0.5, "fast", float("inf")):
        with pytest.raises(ConfigError, match="closing_hold_rate"):
            shipped.with_changes(closing_hold_rate=bad)
    assert ff.params.closing_open_rate is None and ff.closing_filter(1e-3).open_rate is None  # the paper's
    assert FingerFlow(shipped.with_changes(closing_open_rate=3.0)).closing_filter(1e-3).open_rate == 3.0
    for bad in (0.0, -2.0, "slow", float("nan")):
        with pytest.raises(ConfigError, match="closing_open_rate"):
            shipped.with_changes(closing_open_rate=bad)


def test_closing_direction_is_the_sign_of_the_cage_to_the_power_grasp(ff: FingerFlow) -> None:
    p = ff.params
    d = closing_direction(p.hand_cage, p.power_grasp)
    assert set(np.unique(d)) <= {-1.0, 0.0, 1.0}
    moved = p.power_grasp != p.hand_cage
    assert np.array_equal(d[moved], np.sign(p.power_grasp - p.hand_cage)[moved]) and np.all(d[~moved] == 0.0)
    assert d[2] == 1.0  # the thumb's PIP flexes as the hand closes (Table D.9: 0 -> q_{f,d})


def test_a_joint_is_engaged_by_a_torque_that_resists_its_closing() -> None:
    """Sec. 6's signed ``τ_ext ≥ τ_min``: ``-d τ ≥ τ_min`` for a joint that closes (either way),
    ``|τ| ≥ τ_min`` for one that does not move in the closing; NaN never counts."""
    direction = np.array([1.0, -1.0, 0.0, 1.0])
    resisting = np.array([-0.2, 0.2, 0.2, -0.05])
    assert engaged(resisting, 0.1, direction).tolist() == [True, True, True, False]
    assert engaged(-resisting, 0.1, direction).tolist() == [False, False, True, False]  # a press on the backs
    assert engaged(-resisting, 0.1).tolist() == [True, True, True, False]  # without a direction: |τ|
    assert not engaged(np.full(4, np.nan), 0.1, direction).any() and not engaged(np.full(4, np.nan), 0.1).any()
