from __future__ import annotations

import numpy as np
import pytest
from fingerflow.controllers.params import IKParams, SequenceParams

from fingerflow._yaml import ConfigError


def test_defaults_are_the_papers() -> None:
    seq = SequenceParams.default()
    assert seq.torque_min == 0.1 and seq.joints_min == 6 and seq.hold_time == 1.0  # Sec. 6, Table D.10
    assert np.allclose(np.rad2deg(seq.pour_posture), [25, 40, -10, 70, -60])
    assert np.allclose(np.rad2deg(seq.place_posture), [25, 40, -10, 70, 40])
    assert IKParams.default().solver == "daqp"


def test_bad_fields_are_named() -> None:
    with pytest.raises(ConfigError, match=r"ik.dt: the IK's period is the control period \(controller.rate_hz\)"):
        IKParams.from_dict({"dt": 0.001})
    with pytest.raises(ConfigError, match=r"ik.gain: unknown field"):
        IKParams.from_dict({"gain": 1})
    data = {
        "torque_min": 0.1,
        "joints_min": 6.5,
        "hold_time": 1,
        "pour_posture_deg": [0] * 5,
        "place_posture_deg": [0] * 5,
        "posture_gain": [1] * 5,
        "blend_time": 2,
        "pour_time": 4,
        "place_time": 4,
    }
    with pytest.raises(ConfigError, match=r"sequence.joints_min: must be a whole number, got 6.5"):
        SequenceParams.from_dict(data, 5)
    with pytest.raises(ConfigError, match=r"sequence.pour_posture_deg: must have 7 entries"):
        SequenceParams.from_dict(dict(data, joints_min=6), 7)
