"""Parameters of a hand hull (App. A): knots, finger joints that feed them, lengths, palm.

A hull is described on half-planes at angle ``α`` around the hand axis ``x3``. At each
*knot* angle ``α_k`` (Table A.6) three estimated flexion joints ``q̂^k`` and three segment
lengths ``l̂^k`` are given; in between they are interpolated (Eq. (A.8)-(A.9)).
A knot takes its joints from three entries of the finger-joint vector, or holds them at
``q_min`` (the auxiliary knots that cover the interdigital and hypothenar regions).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from fingerflow._yaml import ConfigError, Fields, check_number, check_vector, load_mapping

DATA = Path(__file__).resolve().parent / "data"


@dataclass(frozen=True)
class Knot:
    """One knot of the α-interpolation (a column of Table A.6).

    Attributes:
        name: what the knot covers (``middle``, ``aux1``, ...).
        alpha: knot angle ``α_k`` [rad], in ``[0, 2π)``.
        joints: indices into the finger-joint vector of the three flexion joints that feed
            ``q̂_1..3`` at this knot, or ``None`` to hold them at ``q_min``.
        lengths: segment lengths ``l̂_1..3`` [m] (Table A.7).
        offsets: added to the joints [rad] before bounding (ours; zero in the paper), for
            hands whose joint zero does not lie along the palm, like the Allegro thumb.
    """

    name: str
    alpha: float
    joints: tuple[int, int, int] | None
    lengths: tuple[float, float, float]
    offsets: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class HullParams:
    """Everything that shapes a hand hull (App. A.2-A.3).

    Attributes:
        knots: knots in increasing ``α``; the last interval wraps to ``α_0 + 2π``.
        thickness: ``l_{w,0}`` [m], the full (non-inflated) thickness of every segment.
        inflation: share of the object radius added to each side of a segment. ``0.5`` is
            the paper's Eq. (A.12)-(A.13) (full thickness ``r_o + l_{w,0}``); ``1.0`` is a
            Minkowski sum with the object.
        palm_radius: radial distance [m] of ``p_0``, the static point where the first
            estimated finger joint sits (half the radial width of the palm).
        palm_height: ``x3`` [m] of the palm's centre line in the hand frame ``{H}``.
        joint_min: ``q_min`` [rad], lower bound of every estimated joint (Fig. 12).
        joint_max: ``q_max`` [rad], upper bound of every estimated joint (Fig. 4 (d)).
        n_finger_joints: length of the finger-joint vector the knots index into.
    """

    knots: tuple[Knot, ...]
    thickness: float
    inflation: float
    palm_radius: float
    palm_height: float
    joint_min: float
    joint_max: float
    n_finger_joints: int

    def __post_init__(self) -> None:
        validate(self)

    @staticmethod
    def default() -> HullParams:
        """The neoDavid hull of Tables A.6 and A.7 (palm values are estimates, see YAML)."""
        return HullParams.from_yaml(DATA / "neodavid_hull.yaml")

    @staticmethod
    def from_yaml(path: str | Path) -> HullParams:
        """Load and validate a hull file; errors name the field and the value."""
        return HullParams.from_dict(load_mapping(path), where="hull")

    @staticmethod
    def from_dict(data: Any, where: str = "hull") -> HullParams:
        fields = Fields(data, where)
        n_joints = int(fields.number("n_finger_joints", minimum=1))
        joint_min = fields.number("joint_min", minimum=0.0)
        joint_max = fields.number("joint_max", minimum=0.0)
        palm = Fields(fields.raw("palm"), fields.where("palm"))
        palm_radius = palm.number("radius", minimum=0.0, exclusive=True)
        palm_height = palm.number("height")
        palm.done()
        raw_knots = fields.raw("knots")
        if not isinstance(raw_knots, list) or len(raw_knots) < 2:
            raise ConfigError(f"{fields.where('knots')}: must be a list of at least 2 knots, got {raw_knots!r}")
        knots = tuple(_knot(item, f"{fields.where('knots')}[{i}]", n_joints) for i, item in enumerate(raw_knots))
        params = HullParams(
            knots=knots,
            thickness=fields.number("thickness", minimum=0.0, exclusive=True),
            inflation=fields.number("inflation", 0.5, minimum=0.0),
            palm_radius=palm_radius,
            palm_height=palm_height,
            joint_min=joint_min,
            joint_max=joint_max,
            n_finger_joints=n_joints,
        )
        fields.done()
        return params

    def with_changes(self, **changes: Any) -> HullParams:
        """A copy with some fields replaced (validated again), e.g. ``thickness=0.04``."""
        return replace(self, **changes)

    @property
    def knot_alphas(self) -> np.ndarray:
        return np.array([k.alpha for k in self.knots])

    @property
    def knot_lengths(self) -> np.ndarray:
        return np.array([k.lengths for k in self.knots])

    @property
    def knot_index(self) -> np.ndarray:
        """Each knot's finger-joint indices (K, 3); -1 for a knot without a finger."""
        return np.array([k.joints if k.joints is not None else (-1, -1, -1) for k in self.knots], dtype=np.int64)

    @property
    def knot_offsets(self) -> np.ndarray:
        """Each knot's joint offsets (K, 3) [rad]."""
        return np.array([k.offsets for k in self.knots], dtype=np.float64)

    @property
    def knot_ext(self) -> np.ndarray:
        """The knot angles with the first repeated at ``+2π`` (K + 1,) [rad]."""
        alphas = self.knot_alphas
        return np.append(alphas, alphas[0] + 2.0 * np.pi).astype(np.float64)


def _knot(data: Any, where: str, n_joints: int) -> Knot:
    fields = Fields(data, where)
    name = fields.raw("name")
    if not isinstance(name, str) or not name:
        raise ConfigError(f"{fields.where('name')}: must be a non-empty string, got {name!r}")
    alpha = np.deg2rad(fields.number("alpha_deg", minimum=0.0))
    if alpha >= 2 * np.pi:
        raise ConfigError(f"{fields.where('alpha_deg')}: must be < 360, got {fields.raw('alpha_deg')!r}")
    raw_joints = fields.raw("joints")
    joints: tuple[int, int, int] | None
    if raw_joints is None:
        joints = None
    else:
        values = check_vector(fields.where("joints"), raw_joints, 3)
        for i, v in enumerate(values):
            if v != int(v) or not 0 <= v < n_joints:
                raise ConfigError(
                    f"{fields.where('joints')}[{i}]: must be a joint index in [0, {n_joints}), got {raw_joints[i]!r}"
                )
        joints = (int(values[0]), int(values[1]), int(values[2]))
    lengths = check_vector(fields.where("lengths"), fields.raw("lengths"), 3)
    for i, v in enumerate(lengths):
        check_number(f"{fields.where('lengths')}[{i}]", v, 0.0, True)
    offsets = fields.vector("offsets", 3, [0.0, 0.0, 0.0])
    if joints is None and np.any(offsets != 0.0):
        raise ConfigError(f"{fields.where('offsets')}: a knot without joints takes no offsets, got {list(offsets)}")
    fields.done()
    return Knot(
        name=name,
        alpha=float(alpha),
        joints=joints,
        lengths=(lengths[0], lengths[1], lengths[2]),
        offsets=(float(offsets[0]), float(offsets[1]), float(offsets[2])),
    )


def validate(params: HullParams) -> None:
    """Check the cross-field rules of a hull; raise :class:`ConfigError` naming the field."""
    check_number("hull.thickness", params.thickness, 0.0, True)
    check_number("hull.inflation", params.inflation, 0.0)
    check_number("hull.palm.radius", params.palm_radius, 0.0, True)
    check_number("hull.palm.height", params.palm_height)
    check_number("hull.joint_min", params.joint_min, 0.0)
    if not params.joint_min <= params.joint_max:
        raise ConfigError(f"hull.joint_max: must be >= joint_min ({params.joint_min}), got {params.joint_max!r}")
    if len(params.knots) < 2:
        raise ConfigError(f"hull.knots: need at least 2 knots, got {len(params.knots)}")
    alphas = [k.alpha for k in params.knots]
    for i in range(1, len(alphas)):
        if not alphas[i] > alphas[i - 1]:
            raise ConfigError(
                f"hull.knots[{i}].alpha_deg: must be greater than the previous knot's "
                f"({np.rad2deg(alphas[i - 1]):g}), got {np.rad2deg(alphas[i]):g}"
            )
