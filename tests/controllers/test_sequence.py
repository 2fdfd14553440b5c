from __future__ import annotations

import numpy as np
from fingerflow.controllers.params import SequenceParams
from fingerflow.controllers.sequence import GraspSequence, Phase


def _run(torque_of_t, seconds: float = 14.0):  # type: ignore[no-untyped-def]
    params = SequenceParams.default()
    seq = GraspSequence(params, hand_cage=np.zeros(20), power_grasp=np.ones(20))
    q = np.zeros(5)
    dt = 0.01
    phases = []
    for k in range(round(seconds / dt)):
        t = k * dt
        cmd = seq.update(t, q, torque_of_t(t), np.full(5, 0.1), np.full(20, 0.5))
        q = q + cmd.motion * dt
        phases.append(cmd.phase)
    return seq, q, phases


def test_approach_confirm_pour_place_reopen() -> None:
    seq, q, phases = _run(lambda t: np.full(20, -0.2) if t >= 1.0 else np.zeros(20))
    names = [name for _, name in seq.log]
    assert names == ["approach", "contact", "pour", "place", "reopen"]
    times = dict((name, t) for t, name in seq.log)
    assert 2.0 < times["pour"] <= 2.02  # 1 s of torque after contact at 1.0 s
    assert abs(times["place"] - times["pour"] - 4.0) < 0.011 and abs(times["reopen"] - times["place"] - 4.0) < 0.011
    assert phases[-1] is Phase.REOPEN
    assert np.allclose(q, np.deg2rad([25, 40, -10, 70, 40]), atol=0.05)  # near q_{a,e}


def test_a_slip_before_confirmation_keeps_approaching_then_recovers() -> None:
    def torque(t: float) -> np.ndarray:
        held = 1.0 <= t < 1.6 or t >= 3.0  # slips at 1.6 s, caught again at 3.0 s
        return np.full(20, -0.2) if held else np.zeros(20)

    seq, _, phases = _run(torque)
    names = [name for _, name in seq.log]
    assert names[:5] == ["approach", "contact", "lost", "contact", "pour"]
    assert all(p is Phase.APPROACH for p in phases[:300])
    pour = dict((name, t) for t, name in seq.log)["pour"]
    assert 4.0 < pour <= 4.02
