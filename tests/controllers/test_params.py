from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from fingerflow.controllers.params import IKParams, SequenceParams

from fingerflow._yaml import ConfigError


def test_defaults_are_the_papers() -> None:
    seq = SequenceParams.default()
    assert seq.torque_min == 0.1 and seq.joints_min == 6 and seq.hold_time == 1.0  # Sec. 6, Table D.10
    assert seq.torque_direction == "closing"  # Sec. 6's signed τ_ext ≥ τ_min
    assert np.allclose(np.rad2deg(seq.pour_posture), [25, 40, -10, 70, -60])
    assert np.allclose(np.rad2deg(seq.place_posture), [25, 40, -10, 70, 40])
    assert IKParams.default().solver == "active_set"


def test_bad_fields_are_named() -> None:
    with pytest.raises(ConfigError, match=r"ik.dt: the IK's period is the control period \(controller.rate_hz\)"):
        IKParams.from_dict({"dt": 0.001})
    with pytest.raises(ConfigError, match=r"ik.gain: unknown field"):
        IKParams.from_dict({"gain": 1})
    data = {
        "torque_min": 0.1,
        "torque_direction": "closing",
        "joints_min": 6.5,
        "hold_time": 1,
        "break_time": 0,
        "pour_posture_deg": [0] * 5,
        "place_posture_deg": [0] * 5,
        "posture_gain": [1] * 5,
        "blend_time": 2,
        "pour_time": 4,
        "place_time": 4,
        "lift_speed": 0,
    }
    with pytest.raises(ConfigError, match=r"sequence.joints_min: must be a whole number, got 6.5"):
        SequenceParams.from_dict(data, 5)
    with pytest.raises(ConfigError, match=r"sequence.pour_posture_deg: must have 7 entries"):
        SequenceParams.from_dict(dict(data, joints_min=6), 7)


@pytest.mark.parametrize(
    ("field", "value", "message"),
    [
        ("damping", -1.0, r"damping: must be > 0.0, got -1.0$"),
        ("velocity_scale", 2.0, r"velocity_scale: must be <= 1.0, got 2.0$"),
        ("scale_weight", 0.0, r"scale_weight: must be > 0.0, got 0.0$"),
        ("scale_weight", float("nan"), r"scale_weight: must be finite, got nan$"),
        ("orientation_weight", "heavy", r"orientation_weight: must be a number, got 'heavy'$"),
        ("solver", "", r"solver: must be a solver name, got ''$"),
    ],
)
def test_the_ik_parameters_check_themselves(field: str, value: object, message: str) -> None:
    """Issue 17: validation in the types: ``dataclasses.replace`` and the loader refuse the
    same values with the same message (the loader names the file's section)."""
    import dataclasses

    changes: dict[str, Any] = {field: value}
    with pytest.raises(ConfigError, match=rf"^{message}"):
        dataclasses.replace(IKParams.default(), **changes)
    with pytest.raises(ConfigError, match=rf"^controller.ik.{message}"):
        IKParams.from_dict({field: value}, "controller.ik")


def test_the_sequence_parameters_check_themselves() -> None:
    import dataclasses

    seq = SequenceParams.default()
    for changes, message in (
        ({"torque_min": 0.0}, r"torque_min: must be > 0.0, got 0.0$"),
        ({"joints_min": 6.5}, r"joints_min: must be a whole number, got 6.5$"),
        ({"posture_gain": np.zeros(5)}, r"posture_gain: every entry must be > 0"),
        ({"torque_direction": "sideways"}, r"torque_direction: must be one of \['closing', 'any'\], got 'sideways'$"),
    ):
        with pytest.raises(ConfigError, match=rf"^{message}"):
            dataclasses.replace(seq, **changes)
    whole: dict[str, Any] = {"joints_min": 6.0}
    assert dataclasses.replace(seq, **whole).joints_min == 6


def test_a_robot_names_its_own_ik_parameters(tmp_path: Any) -> None:
    """neoDavid's robot.yaml names ik.yaml over controllers/ik.yaml; a scenario's
    controller.ik goes over both; a robot without one gets the core's; a bad name is refused."""
    import shutil

    from fingerflow.robots.load import load_spec

    neodavid = load_spec("neodavid")
    assert neodavid.ik_file is not None and neodavid.ik_file.name == "ik.yaml"
    assert IKParams.for_robot(neodavid).scale_weight == 2.0  # s₀ = 1: the flow's speed
    assert IKParams.default().scale_weight == 1.0e4
    assert IKParams.for_robot(neodavid, {"scale_weight": 50.0}).scale_weight == 50.0
    assert load_spec("allegro_xarm7").ik_file is None
    assert IKParams.for_robot(load_spec("allegro_xarm7")) == IKParams.default()
    with pytest.raises(ConfigError, match=r"^controller.ik.scale_weight: must be > 0.0, got -1.0$"):
        IKParams.for_robot(neodavid, {"scale_weight": -1.0}, "controller.ik")
    folder = tmp_path / "robot"
    shutil.copytree(neodavid.folder, folder)
    text = (folder / "robot.yaml").read_text()
    (folder / "robot.yaml").write_text(text.replace("ik: ik.yaml", "ik: missing.yaml"))
    message = r"robot.ik: must name the robot's IK file \(over controllers/ik.yaml\), got 'missing.yaml'"
    with pytest.raises(ConfigError, match=message):
        load_spec(folder / "robot.yaml")


# w_r (k/2)² [s²]: the weight the IK puts on an orientation error, 0.10.0's (w_r = 1, K = 5 /s)
ORIENTATION_ERROR_WEIGHT = 6.25


def test_neodavid_weighs_the_orientation_error_as_when_its_speed_share_was_chosen() -> None:
    """ω = ½ K θ (Eq. (20) linearised), so the IK's w_r |J_ω q̇ - ω|² weighs an orientation error
    θ by w_r (k/2)²: neoDavid's w_r keeps that at 0.10.0's 6.25 s² for its own K (a K changed
    without its w_r fails here); the core keeps w_r = 1."""
    from fingerflow.robots.load import load_spec

    from fingerflow.orientation import orientation_rates

    neodavid = load_spec("neodavid")
    rate = float(np.min(orientation_rates(neodavid.finger_flow.stiffness)))
    assert IKParams.for_robot(neodavid).orientation_weight * rate**2 == pytest.approx(ORIENTATION_ERROR_WEIGHT)
    assert IKParams.default().orientation_weight == 1.0
