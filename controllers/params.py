"""Parameters of the controllers, from YAML with the defaults in ``controllers/*.yaml``.

Each file is validated on load; an error names the field and its value.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from fingerflow._checks import FloatArray
from fingerflow._yaml import ConfigError, Fields, check_number, deep_merge, load_mapping

if TYPE_CHECKING:
    from fingerflow.robots.spec import RobotSpec

HERE = Path(__file__).resolve().parent
# The control rate [Hz] unless the caller gives one: the paper's kinematics rate (Sec. 6). The
# IK's period is always the caller's control period, never a second setting (a command held
# for 2 ms must respect the limits over 2 ms).
CONTROL_RATE_HZ = 1000.0


@dataclass(frozen=True)
class IKParams:
    """The differential IK (see ``controllers/ik.yaml`` for the meaning and units)."""

    # no defaults here: the one source of every default is controllers/ik.yaml (IKParams.default())
    solver: str
    orientation_weight: float
    scale_weight: float
    free_axis_weight: float
    posture_weight: float
    posture_gain: float
    damping: float
    limit_margin: float
    velocity_scale: float
    scale_min: float
    body_clearance: float
    body_influence: float
    body_approach_speed: float

    @staticmethod
    def default() -> IKParams:
        return IKParams.from_yaml(HERE / "ik.yaml")

    @staticmethod
    def from_yaml(path: str | Path) -> IKParams:
        return IKParams.from_dict(load_mapping(path))

    @staticmethod
    def for_robot(robot: RobotSpec, overrides: dict[str, Any] | None = None, where: str = "ik") -> IKParams:
        """``controllers/ik.yaml`` under the robot's own IK file (``robot.yaml``'s ``ik``, if it
        names one), under ``overrides``."""
        own = load_mapping(robot.ik_file) if robot.ik_file is not None else {}
        return IKParams.from_dict(deep_merge(own, overrides or {}), where)

    @staticmethod
    def from_dict(data: Any, where: str = "ik") -> IKParams:
        """Fields over ``controllers/ik.yaml``'s (unknown fields are errors)."""
        if isinstance(data, dict) and "dt" in data:
            raise ConfigError(
                f"{where}.dt: the IK's period is the control period (controller.rate_hz), not a field of its own; "
                f"remove it (got {data['dt']!r})"
            )
        if not isinstance(data, dict):
            raise ConfigError(f"{where}: must be a mapping, got {data!r}")
        f = Fields(deep_merge(load_mapping(HERE / "ik.yaml"), data), where)
        try:  # the checks are the type's (__post_init__), named here under ``where``
            params = IKParams(**{name: f.raw(name) for name in _IK_BOUNDS} | {"solver": f.raw("solver")})
        except ConfigError as error:
            raise ConfigError(f"{where}.{error}") from error
        f.done()
        return params

    def __post_init__(self) -> None:
        """Every field's check, however the parameters are built (a file, the constructor,
        ``dataclasses.replace``): the same message for the same bad value."""
        if not isinstance(self.solver, str) or not self.solver:
            raise ConfigError(f"solver: must be a solver name, got {self.solver!r}")
        for name, (minimum, exclusive, maximum) in _IK_BOUNDS.items():
            object.__setattr__(self, name, check_number(name, getattr(self, name), minimum, exclusive, maximum))
        if self.body_clearance >= self.body_influence:
            raise ConfigError(
                f"body_influence: must exceed body_clearance ({self.body_clearance!r} m), got {self.body_influence!r}"
            )


# (minimum, exclusive, maximum) of each number of IKParams
_IK_BOUNDS: dict[str, tuple[float, bool, float | None]] = {
    "orientation_weight": (0.0, False, None),
    "scale_weight": (0.0, True, None),
    "free_axis_weight": (0.0, False, 1.0),
    "posture_weight": (0.0, False, None),
    "posture_gain": (0.0, False, None),
    "damping": (0.0, True, None),
    "limit_margin": (0.0, False, None),
    "velocity_scale": (0.0, True, 1.0),
    "scale_min": (0.0, False, 1.0),
    "body_clearance": (0.0, False, None),
    "body_influence": (0.0, True, None),
    "body_approach_speed": (0.0, False, None),
}


@dataclass(frozen=True)
class SequenceParams:
    """Grasp confirmation and the pouring and placing motion (Sec. 6, App. D.2, Table D.10).

    Attributes:
        torque_min: ``τ_min`` [N m], the external torque a finger joint must feel.
        torque_direction: how a joint feels it (:func:`fingerflow.fingers.engaged`):
            ``"closing"``, the torque resists the joint's closing (Sec. 6's signed
            ``τ_ext ≥ τ_min``; what an object held in the hand does), or ``"any"``, its
            magnitude (0.22.0's reading, which also counts the back of a finger pressed on
            an object held in front of it).
        joints_min: ``n_c``, how many finger joints must feel it.
        hold_time: how long [s] the condition must hold without a break (paper: 1 s).
        break_time: the longest break [s] that does not restart it (ours; paper: 0).
        pour_posture: ``q_{a,p}`` [rad], active arm joints; place_posture: ``q_{a,e}`` [rad].
        posture_gain: ``A_c`` diagonal [1/s] (Eq. (D.1)).
        blend_time: duration [s] of the blend ``k(τ) = ½[1 + tanh(5(τ - 1))]``, τ in [0, 2].
        pour_time, place_time: how long [s] each motion lasts before the next phase.
        lift_speed: [m/s] (ours; the paper's ``0``): during the pour's blend the arm's
            ``q̇_{a,r}`` of Eq. (D.1) is the IK's velocity for lifting the hand at this speed
            along the world's ``z`` instead of Finger Flow's, so the object leaves its support
            before the posture motion swings it (a floating hand lifts anyway).
    """

    torque_min: float
    torque_direction: str
    joints_min: int
    hold_time: float
    break_time: float
    pour_posture: FloatArray
    place_posture: FloatArray
    posture_gain: FloatArray
    blend_time: float
    pour_time: float
    place_time: float
    lift_speed: float

    @staticmethod
    def for_robot(robot: RobotSpec, overrides: dict[str, Any] | None = None, where: str = "sequence") -> SequenceParams:
        """``controllers/sequence.yaml`` under the robot's ``sequence.yaml``, under ``overrides``.
        Arm joints unlocked for a run (:meth:`RobotSpec.with_unlocked`) hold their locked values
        in the postures, at gain 1, so the robot's file speaks of its own active joints."""
        data = deep_merge(load_mapping(HERE / "sequence.yaml"), load_mapping(robot.sequence_file))
        held = [float(v) for v in np.rad2deg(robot.home_arm[len(robot.arm_active) - len(robot.unlocked) :])]
        for key in ("pour_posture_deg", "place_posture_deg", "posture_gain"):
            if held and isinstance(data.get(key), list):
                data[key] = [*data[key], *([1.0] * len(held) if key == "posture_gain" else held)]
        return SequenceParams.from_dict(deep_merge(data, overrides or {}), len(robot.arm_active), where)

    @staticmethod
    def default() -> SequenceParams:
        """neoDavid's (Table D.10)."""
        from fingerflow.robots.load import load_spec

        return SequenceParams.for_robot(load_spec("neodavid"))

    @staticmethod
    def from_dict(data: Any, n_arm: int, where: str = "sequence") -> SequenceParams:
        """A mapping's fields (postures in degrees for ``n_arm`` active joints); the checks are
        the type's (``__post_init__``), named here under ``where``."""
        f = Fields(data, where)
        pour = np.deg2rad(f.vector("pour_posture_deg", n_arm))
        place = np.deg2rad(f.vector("place_posture_deg", n_arm))
        gain = f.vector("posture_gain", n_arm)
        fields = {name: f.raw(name) for name in _SEQUENCE_BOUNDS}  # a missing one is named by f
        try:
            params = SequenceParams(
                **fields,
                torque_direction=f.raw("torque_direction"),
                pour_posture=pour,
                place_posture=place,
                posture_gain=gain,
            )
        except ConfigError as error:
            raise ConfigError(f"{where}.{error}") from error
        f.done()
        return params

    def __post_init__(self) -> None:
        """Every field's check, however the parameters are built: the same message for the
        same bad value."""
        for name, (minimum, exclusive) in _SEQUENCE_BOUNDS.items():
            value = check_number(name, getattr(self, name), minimum, exclusive)
            if name == "joints_min":
                if value != int(value):
                    raise ConfigError(f"joints_min: must be a whole number, got {getattr(self, name)!r}")
                value = int(value)
            object.__setattr__(self, name, value)
        if np.any(np.asarray(self.posture_gain) <= 0):
            raise ConfigError(f"posture_gain: every entry must be > 0, got {list(self.posture_gain)}")
        if self.torque_direction not in TORQUE_DIRECTIONS:
            raise ConfigError(
                f"torque_direction: must be one of {list(TORQUE_DIRECTIONS)}, got {self.torque_direction!r}"
            )


TORQUE_DIRECTIONS = ("closing", "any")  # SequenceParams.torque_direction

# (minimum, exclusive) of each number of SequenceParams
_SEQUENCE_BOUNDS: dict[str, tuple[float, bool]] = {
    "torque_min": (0.0, True),
    "joints_min": (1.0, False),
    "hold_time": (0.0, False),
    "break_time": (0.0, False),
    "blend_time": (0.0, True),
    "pour_time": (0.0, False),
    "place_time": (0.0, False),
    "lift_speed": (0.0, False),
}
