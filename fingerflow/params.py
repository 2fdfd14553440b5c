"""Parameters of Finger Flow, loaded from YAML over ``fingerflow/data/finger_flow.yaml`` (Table
D.9's values: the one source of every default) and validated by the types themselves."""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from fingerflow._checks import FloatArray
from fingerflow._yaml import ConfigError, Fields, check_number, check_vector, deep_merge, load_mapping
from fingerflow.flow import INSIDE_LAWS, S1_CONTINUITY, FlowParams
from fingerflow.hull_params import DATA, HullParams
from fingerflow.orientation import SYMMETRIES
from fingerflow.transition import ETA_FORMS

FINGERS = ("thumb", "index", "middle", "ring", "little")
EXTENTS = ("point", "capsule")
HOLD_TOUCHES = ("opposition", "any")
DEFAULTS = DATA / "finger_flow.yaml"


def axis_angle(axis: FloatArray, angle: float) -> FloatArray:
    """Rodrigues' formula, Eq. (12): ``R = I + sin γ [n]× + (1 - cos γ) [n]×²``."""
    n = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    k = np.array([[0.0, -n[2], n[1]], [n[2], 0.0, -n[0]], [-n[1], n[0], 0.0]])
    result: FloatArray = np.eye(3) + np.sin(angle) * k + (1.0 - np.cos(angle)) * (k @ k)
    return result


def spun(rotation: FloatArray, spin_deg: float) -> FloatArray:
    """``R_z(θ) R``: ``rotation`` turned by ``spin_deg`` [deg] about the palm normal ``x3``
    (exactly ``rotation`` for ``θ = 0``)."""
    if spin_deg == 0.0:
        return np.asarray(rotation, dtype=float)
    result: FloatArray = axis_angle(np.array([0.0, 0.0, 1.0]), np.deg2rad(spin_deg)) @ rotation
    return result


@dataclass(frozen=True)
class FingerFlowParams:
    """Everything Finger Flow needs besides the measured state.

    Attributes:
        flow: the translational flow (``A``, ``x*``, ``σ_1``, ``Γ_0``, ...).
        hull: the hand hull.
        object_radius: ``r_o`` [m] (Assumption 1), inflates the hull (Eq. (A.13)).
        object_extent: ``"point"`` (the paper: the object is its centre's circle of radius
            ``r_o``, Assumption 1) or ``"capsule"`` (ours, after Sec. 7: the capsule of radius
            ``r_o`` about the axis segment of half-length ``object_half_length``; the flow is
            corrected where that axis comes near the hull, :mod:`fingerflow.extent`).
        object_half_length: ``L`` [m] of that segment (a cylinder of height ``h``: ``h/2 - r_o``).
        desired_rotation: ``ᴴR_d``, the object's desired orientation in ``{H}`` (Eq. (20));
            the YAML gives it as ``R_z(spin_deg) R(axis, angle_deg)``, the spin a turn about
            the palm normal ``x3`` (the grasp pose's rules, :mod:`fingerflow.cage`).
        stiffness: ``K = diag(k_1, k_2, k_3)`` [1/s] of the orientation regulator (Eq. (20)).
            Not in the paper; the default ``20`` makes orientation (rate ``k/2 = 10``) twice
            as fast as translation (``a_1 = 5``), as Sec. 4.3.2 asks (the rule's check:
            :func:`fingerflow.orientation.orientation_speed_up`).
        object_symmetry: ``"none"`` (the paper: Eq. (20) turns the object to ``ᴴR_d``
            exactly) or ``"axis"`` (ours: the object is symmetric about its own ``z`` axis, a
            cylinder, so ``ᴴR_d`` is taken up to a spin about that axis, the one nearest the
            object's; the hand then never chases the object's spin).
        finger_gain: ``Q_f`` diagonal [1/m²] (Eq. (33)).
        closing_time_constant: ``τ_ε`` [s] of the first-order low-pass the fingers' ``ε``
            passes through (:class:`fingerflow.fingers.ClosingFilter`; ours). ``0``: the
            paper's law, ``ε`` of Eq. (33) as it is.
        closing_hold: ``ε_h`` in ``[0, 1]``: once the fingers' ``ε`` has reached it, it does
            not fall while the thumb and another finger both feel the object, and rises at
            ``closing_hold_rate`` (the same filter; ours). ``None``: the paper's law, the
            fingers follow ``ε`` of Eq. (33) whether they feel the object or not.
        closing_hold_rate: ``ρ`` [1/s] at which held fingers close on toward the power grasp
            (``0``: they only keep their ``ε``).
        closing_hold_touch: what the fingers must feel for the hold: ``"opposition"`` (the
            thumb and another finger, :func:`fingerflow.controllers.grasp.opposed`) or
            ``"any"`` (a joint of any finger, :func:`fingerflow.controllers.grasp.touched`);
            the caller senses it (ours; docs/results.md, version 0.16.0).
        closing_open_rate: ``ρ_o`` [1/s] > 0: the fingers' ``ε`` falls at most this fast, so
            they reopen on an object that leaves the cage at most at this rate (the same
            filter; ours). ``None``: the paper's law, no bound.
        hand_cage, power_grasp: ``q_{f,o}``, ``q_{f,d}`` [rad] (Eq. (32)).
        compensate_rotation: send ``v = -f_t(x) - ω × x`` instead of ``-f_t(x)``, so the
            object's motion relative to the turning hand is ``f_t`` (ours; paper: false).
        max_linear_speed, max_angular_speed: norms [m/s], [rad/s] above which the whole hand
            twist is scaled down by one factor (a safety bound of ours).
    """

    # no defaults here: the one source of every default is DEFAULTS (FingerFlowParams.default())
    flow: FlowParams
    hull: HullParams
    object_radius: float
    object_extent: str
    object_half_length: float
    desired_rotation: FloatArray
    stiffness: FloatArray
    object_symmetry: str
    finger_gain: FloatArray
    closing_time_constant: float
    closing_hold: float | None
    closing_hold_rate: float
    closing_hold_touch: str
    closing_open_rate: float | None
    hand_cage: FloatArray
    power_grasp: FloatArray
    compensate_rotation: bool
    max_linear_speed: float
    max_angular_speed: float

    def __post_init__(self) -> None:
        """Every check of a field, whichever way the parameters are built (a file,
        :meth:`with_changes`, the constructor): the same message for the same bad value.
        Numbers are stored as floats, vectors as float arrays."""
        set_ = object.__setattr__
        for name, minimum, exclusive in (
            ("object_radius", 0.0, False),
            ("object_half_length", 0.0, False),
            ("closing_time_constant", 0.0, False),
            ("closing_hold_rate", 0.0, False),
            ("max_linear_speed", 0.0, True),
            ("max_angular_speed", 0.0, True),
        ):
            set_(self, name, check_number(name, getattr(self, name), minimum, exclusive))
        if self.closing_hold is not None:
            set_(self, "closing_hold", check_number("closing_hold", self.closing_hold, 0.0, False, maximum=1.0))
        if self.closing_open_rate is not None:
            set_(self, "closing_open_rate", check_number("closing_open_rate", self.closing_open_rate, 0.0, True))
        for name, choices in (
            ("object_extent", EXTENTS),
            ("object_symmetry", SYMMETRIES),
            ("closing_hold_touch", HOLD_TOUCHES),
        ):
            if getattr(self, name) not in choices:
                raise ConfigError(f"{name}: must be one of {list(choices)}, got {getattr(self, name)!r}")
        if not isinstance(self.compensate_rotation, bool):
            raise ConfigError(f"compensate_rotation: must be true or false, got {self.compensate_rotation!r}")
        for name in ("stiffness", "finger_gain"):
            values = _vector(name, getattr(self, name), 3)
            if np.any(values <= 0.0):
                raise ConfigError(f"{name}: every entry must be > 0, got {list(values)}")
            set_(self, name, values)
        for name in ("hand_cage", "power_grasp"):
            values = _vector(name, getattr(self, name), None)
            if values.size != self.hull.n_finger_joints:
                raise ConfigError(f"{name}: must give {self.hull.n_finger_joints} finger joints, got {values.size}")
            set_(self, name, values)
        flat = _vector("desired_rotation", self.desired_rotation, None)
        if flat.size != 9:
            raise ConfigError(f"desired_rotation: must be a 3x3 rotation, got {flat.size} entries")
        rotation = flat.reshape(3, 3)
        if np.abs(rotation.T @ rotation - np.eye(3)).max() > 1e-9 or np.linalg.det(rotation) < 0.0:
            raise ConfigError(f"desired_rotation: must be a rotation matrix, got {rotation.tolist()}")
        set_(self, "desired_rotation", rotation)

    def with_changes(self, **changes: Any) -> FingerFlowParams:
        """A copy with some fields replaced, checked as a file's are."""
        return replace(self, **changes)

    @staticmethod
    def default() -> FingerFlowParams:
        return FingerFlowParams.from_dict(load_mapping(DEFAULTS), base=DATA)

    @staticmethod
    def from_yaml(path: str | Path) -> FingerFlowParams:
        """Load a parameter file over the paper's defaults: a field it leaves out keeps the
        value of ``fingerflow/data/finger_flow.yaml``. ``hull`` is a mapping or a path
        relative to the file."""
        file = Path(path)
        return FingerFlowParams.from_dict(load_mapping(file), base=file.parent)

    @staticmethod
    def from_dict(data: Any, base: Path = DATA) -> FingerFlowParams:
        """Parameters from a mapping laid over the defaults (unknown fields are errors)."""
        if not isinstance(data, dict):
            raise ConfigError(f"the parameters must be a mapping, got {data!r}")
        merged = layered(load_mapping(DEFAULTS), data)
        f = Fields(merged, "")
        raw_hull = f.raw("hull")
        if isinstance(raw_hull, str):
            hull = HullParams.from_yaml((base if "hull" in data else DATA) / raw_hull)
        else:
            hull = HullParams.from_dict(raw_hull, where="hull")
        attractor = f.vector("attractor", 3)
        if attractor[0] != 0.0 or attractor[1] != 0.0:
            raise ConfigError(f"attractor: must lie on the hand axis (0, 0, x3*), got {list(attractor)}")
        gain = f.vector("gain", 3)
        if gain[0] != gain[1] or not gain[0] >= gain[2] > 0.0:
            raise ConfigError(f"gain: must be [a1, a1, a3] with a1 >= a3 > 0 (Eq. (4), (10)), got {list(gain)}")
        flow = FlowParams(
            a1=float(gain[0]),
            a3=float(gain[2]),
            attractor_height=float(attractor[2]),
            sigma1=f.number("sigma1", minimum=0.0, exclusive=True),
            gamma0=f.number("gamma0", minimum=0.0),
            eta_form=f.text("eta_form", ETA_FORMS),
            s1_continuity=f.text("s1_continuity", S1_CONTINUITY),
            s1_blend=f.number("s1_blend", minimum=0.0),
            barrier=f.number("barrier", minimum=0.0),
            inside=f.text("inside", INSIDE_LAWS),
        )
        rot = Fields(f.raw("desired_rotation"), "desired_rotation")
        axis = rot.vector("axis", 3)
        if np.linalg.norm(axis) == 0.0:
            raise ConfigError(f"desired_rotation.axis: must be non-zero, got {list(axis)}")
        desired = axis_angle(axis, np.deg2rad(rot.number("angle_deg")))
        desired = spun(desired, rot.number("spin_deg"))  # R_z(spin) R(axis, angle)
        rot.done()
        # the fields' checks are the type's (__post_init__); the file's defaults are DEFAULTS'
        params = FingerFlowParams(
            flow=flow,
            hull=hull,
            object_radius=f.raw("object_radius"),
            object_extent=f.raw("object_extent"),
            object_half_length=f.raw("object_half_length"),
            desired_rotation=desired,
            stiffness=f.raw("stiffness"),
            object_symmetry=f.raw("object_symmetry"),
            finger_gain=f.raw("finger_gain"),
            closing_time_constant=f.raw("closing_time_constant"),
            closing_hold=f.raw("closing_hold"),
            closing_hold_rate=f.raw("closing_hold_rate"),
            closing_hold_touch=f.raw("closing_hold_touch"),
            closing_open_rate=f.raw("closing_open_rate"),
            hand_cage=_finger_vector(f, "hand_cage"),
            power_grasp=_finger_vector(f, "power_grasp"),
            compensate_rotation=f.raw("compensate_rotation"),
            max_linear_speed=f.raw("max_linear_speed"),
            max_angular_speed=f.raw("max_angular_speed"),
        )
        f.done()
        return params


WHOLE = ("hull", "hand_cage", "power_grasp")  # given whole: a hand's configuration is never merged


def layered(base: dict[str, Any], over: dict[str, Any]) -> dict[str, Any]:
    """A parameter mapping over another: deeply merged (``desired_rotation: {angle_deg: 80}``
    keeps the axis), except the fields of ``WHOLE``, which ``over`` gives whole (a 4-finger
    hand's ``hand_cage`` must not inherit a fifth finger from the paper's)."""
    out: dict[str, Any] = deep_merge(base, {k: v for k, v in over.items() if k not in WHOLE})
    out.update({k: v for k, v in over.items() if k in WHOLE})
    return out


def _finger_vector(f: Fields, key: str) -> Any:
    """A finger configuration: a flat list, or a mapping finger name → its 4 joints."""
    raw = f.raw(key)
    if isinstance(raw, dict):
        fields = Fields(raw, f.where(key))
        names = [n for n in FINGERS if fields.has(n)]
        values = np.concatenate([fields.vector(n, 4) for n in names]) if names else np.zeros(0)
        fields.done()
        return values
    return raw


def _vector(name: str, value: Any, size: int | None) -> FloatArray:
    """``value`` as a finite float vector (any sequence or array; ``size`` entries unless None)."""
    if isinstance(value, np.ndarray):
        value = value.tolist()
    if isinstance(value, list) and value and isinstance(value[0], list):
        value = [v for row in value for v in (row if isinstance(row, list) else [row])]
    return check_vector(name, value, size)
