"""The controller API: one call per control tick turns the tracked object into references.

Algorithm 1 of the paper, with the finger law of Sec. 5:

1. pose the hull with the measured finger joints (App. A);
2. the semi-tangent flow of the object ``f_t(x)`` (Eq. (18));
3. the orientation regulator ``ω_r`` (Eq. (20));
4. reverse the flow for the hand, ``v_r = -f_t(x)`` (Eq. (19)). Eq. (19) holds for the hand
   point at the object; the hand origin's velocity is ``v_r - ω_r × x``, which we use by
   default (``compensate_rotation``) so that the object's motion relative to the hand is
   exactly ``f_t`` while the hand turns (``ẋ = -v - ω × x``). The paper maps ``v_r`` itself
   (``compensate_rotation: false``); then turning the hand moves the object by ``-ω × x``
   and the guarantees of Theorems 1-2 hold only once the orientation has converged;
5. the body twist ``χ_r = [v_r; ω_r]`` (Eq. (21)), plus the object's twist ``χ_o`` if known;
6. the finger references ``q_{f,r}`` (Eq. (32)-(33)).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fingerflow._checks import FloatArray, as_array
from fingerflow._yaml import ConfigError
from fingerflow.extent import extent_flow
from fingerflow.fingers import finger_targets
from fingerflow.flow import Region, semi_tangent_flow
from fingerflow.hull import HandHull
from fingerflow.orientation import co_stiffness, nearest_desired_rotation, nearest_rotation
from fingerflow.params import FingerFlowParams
from fingerflow.point import PointHull, point_flow

_EYE = np.eye(3)
# An object farther than this from the hand [m] is taken at this distance in the same
# direction: far from the hull the flow is the linear flow toward x*, which the speed limit
# saturates anyway, and Γ (quadratic in the distance) stays finite for any finite input.
FAR_DISTANCE = 1.0e3
# The object's feed-forward twist is clipped to this per element [m/s, rad/s] (no tracker
# reports more), so adding it can never overflow.
MAX_OBJECT_TWIST = 1.0e6


def _frozen(array: FloatArray) -> FloatArray:
    array.flags.writeable = False
    return array


@dataclass(frozen=True)
class StepResult:
    """References of one control tick (read-only arrays).

    Attributes:
        hand_twist: ``[v; ω]`` (6,) [m/s, rad/s], the hand's body twist in ``{H}`` (Eq. (21)).
        finger_targets: ``q_{f,r}`` (n_finger_joints,) [rad] (Eq. (32)).
        object_velocity: ``f_t(x)`` (3,) [m/s], the object's reference in ``{H}`` (Eq. (18)).
        region: which law applied (:class:`~fingerflow.flow.Region`).
        gamma: ``Γ`` at the object. eta: ``η``. angle: ``γ`` [rad]. closing: ``ε``.
        saturated: whether the twist was scaled down (as a whole) to the speed bounds.
        free_axis: with ``object_symmetry: axis``, the object's axis ``ᴴR_O e_3`` (3,) in
            ``{H}``: a rotation of the hand about it is the cylinder's spin, which the
            regulator leaves free, so an arm need not give the twist's ``ω`` along it; else
            ``None``.
    """

    hand_twist: FloatArray
    finger_targets: FloatArray
    object_velocity: FloatArray
    region: Region
    gamma: float
    eta: float
    angle: float
    closing: float
    saturated: bool
    free_axis: FloatArray | None = None


class FingerFlow:
    """Finger Flow: reactive reach-while-grasp references for an arm and a multi-fingered hand."""

    def __init__(self, params: FingerFlowParams) -> None:
        self.params = params
        self._g = co_stiffness(params.stiffness)
        self._finger_gain = tuple(float(g) for g in params.finger_gain)
        # Eq. (20) as ω = vee(asym(ᴴR_O · (ᴴR_dᵀ G))): the constant product once
        self._rd_g = params.desired_rotation.T @ self._g
        hull = self.hull(params.hand_cage)
        palm_gap = params.flow.attractor_height - (hull.params.palm_height + hull.half_width)
        if palm_gap <= 0.0:
            raise ConfigError(
                f"attractor: x3* = {params.flow.attractor_height} m lies inside the extended palm "
                f"(its top is at {params.flow.attractor_height - palm_gap:.4f} m); raise it or lower hull.palm.height"
            )

    @staticmethod
    def default() -> FingerFlow:
        """Finger Flow with the paper's parameters (Table D.9) and the neoDavid hull."""
        return FingerFlow(FingerFlowParams.default())

    @staticmethod
    def from_yaml(path: str | Path) -> FingerFlow:
        return FingerFlow(FingerFlowParams.from_yaml(path))

    @property
    def attractor(self) -> FloatArray:
        """``x*`` (3,) [m] in ``{H}``."""
        return np.array([0.0, 0.0, self.params.flow.attractor_height])

    def hull(self, q_fingers: FloatArray) -> HandHull:
        """The hull posed at ``q_fingers``, inflated by the object radius (Eq. (A.13))."""
        return HandHull(self.params.hull, q_fingers, self.params.object_radius)

    def object_flow(self, x: FloatArray, q_fingers: FloatArray) -> FloatArray:
        """``f_t(x)`` (3,) [m/s] of Eq. (18) for one object position ``x`` (3,) [m] in ``{H}``."""
        point = as_array("x", x, (3,))
        q = as_array("q_fingers", q_fingers, (self.params.hull.n_finger_joints,))
        hull = PointHull(self.params.hull, q.tolist(), self.params.object_radius)
        return np.array(point_flow(hull, point[0], point[1], point[2], self.params.flow)[0])

    def object_flow_batch(self, points: FloatArray, q_fingers: FloatArray) -> FloatArray:
        """``f_t`` (N, 3) [m/s] at the rows of ``points`` (N, 3) [m], one hull for all."""
        pts = as_array("points", points, (None, 3))
        return semi_tangent_flow(self.hull(q_fingers), pts, self.params.flow).velocity

    def step(
        self,
        object_position: FloatArray,
        object_rotation: FloatArray,
        q_fingers: FloatArray,
        object_twist: FloatArray | None = None,
    ) -> StepResult:
        """References for one tick.

        Args:
            object_position: ``x`` (3,) [m], the object's centre in ``{H}``.
            object_rotation: ``ᴴR_O`` (3, 3); a matrix that is not a rotation is replaced by
                the nearest rotation.
            q_fingers: measured finger joints (n_finger_joints,) [rad].
            object_twist: optional ``χ_o`` (6,) [m/s, rad/s], the object's twist in ``{H}``,
                added as feed-forward (Sec. 4.3.2), each element clipped to
                ``MAX_OBJECT_TWIST``.

        Any finite input gives a finite command within the speed limits: an object farther
        than ``FAR_DISTANCE`` is taken at that distance in its direction. Raises
        ``ValueError`` naming the argument for anything but finite real numbers of the right
        shape (text, complex, ragged, NaN, integers beyond the float range).
        """
        p = self.params
        x = as_array("object_position", object_position, (3,))
        rotation = as_array("object_rotation", object_rotation, (3, 3))
        q = as_array("q_fingers", q_fingers, (p.hull.n_finger_joints,))
        x1, x2, x3 = x.tolist()
        largest = max(abs(x1), abs(x2), abs(x3))
        if largest > FAR_DISTANCE:  # same direction, at FAR_DISTANCE (computed without overflow)
            unit = x / largest
            x = unit * (FAR_DISTANCE / float(np.linalg.norm(unit)))
            x1, x2, x3 = x.tolist()
        size = float(np.abs(rotation).max())
        if size > 2.0:  # not a rotation: its scale off first, so the check cannot overflow
            rotation = rotation / size
        if np.abs(rotation.T @ rotation - _EYE).max() > 1e-9:
            rotation = nearest_rotation(rotation)
        flow, region, gamma, eta, angle = point_flow(PointHull(p.hull, q.tolist(), p.object_radius), x1, x2, x3, p.flow)
        angular = self.angular_velocity(rotation)  # Eq. (20), once per tick
        if p.object_extent == "capsule":
            hull, axis = self.hull(q), rotation[:, 2]
            corrected, _ = extent_flow(
                hull,
                x,
                axis,
                p.object_half_length,
                np.array(flow),
                p.object_radius,
                p.flow.barrier,
                spin=np.array(angular),
                compensated=p.compensate_rotation,
            )
            flow = (float(corrected[0]), float(corrected[1]), float(corrected[2]))
        twist, saturated, epsilon, targets = self.references(x, rotation, flow, object_twist, angular)
        return StepResult(
            hand_twist=_frozen(twist),
            finger_targets=_frozen(targets),
            object_velocity=_frozen(np.array(flow)),
            region=region,
            gamma=gamma,
            eta=eta,
            angle=angle,
            closing=epsilon,
            saturated=saturated,
            free_axis=_frozen(rotation[:, 2].copy()) if p.object_symmetry == "axis" else None,
        )

    def angular_velocity(self, object_rotation: FloatArray) -> tuple[float, float, float]:
        """``ω`` [rad/s] of Eq. (20) in ``{H}``, before the speed limit: the axial vector of
        ``ᴴR_O (ᴴR_d)ᵀ G`` (``G`` the orientation gain), toward the nearest of the cylinder's
        desired orientations with ``object_symmetry: axis``."""
        p = self.params
        if p.object_symmetry == "axis":
            rd_g = nearest_desired_rotation(object_rotation, p.desired_rotation).T @ self._g
        else:
            rd_g = self._rd_g
        (_, e01, e02), (e10, _, e12), (e20, e21, _) = (np.asarray(object_rotation) @ rd_g).tolist()
        return 0.5 * (e21 - e12), 0.5 * (e02 - e20), 0.5 * (e10 - e01)

    def references(
        self,
        object_position: FloatArray,
        object_rotation: FloatArray,
        object_flow: tuple[float, float, float] | FloatArray,
        object_twist: FloatArray | None = None,
        angular: tuple[float, float, float] | None = None,
    ) -> tuple[FloatArray, bool, float, FloatArray]:
        """Hand and finger references for a given object flow ``f`` (Eq. (19)-(21), (32)-(33)):
        ``(twist, saturated, ε, q_{f,r})`` with ``v = -f`` (``- ω × x``), ``ω`` of Eq. (20).

        :meth:`step` calls it with the semi-tangent flow; a baseline (PBVS) with its own law.
        Inputs are taken as already checked (``object_rotation`` a rotation); ``angular`` is
        :meth:`angular_velocity`'s ``ω`` when the caller has it already.
        """
        p = self.params
        x1, x2, x3 = (float(v) for v in object_position)
        w1, w2, w3 = self.angular_velocity(object_rotation) if angular is None else angular
        v1, v2, v3 = -float(object_flow[0]), -float(object_flow[1]), -float(object_flow[2])
        if p.compensate_rotation:  # v - ω × x
            v1 -= w2 * x3 - w3 * x2
            v2 -= w3 * x1 - w1 * x3
            v3 -= w1 * x2 - w2 * x1
        twist = np.array([v1, v2, v3, w1, w2, w3])
        if object_twist is not None:
            given = as_array("object_twist", object_twist, (6,))
            twist += np.clip(given, -MAX_OBJECT_TWIST, MAX_OBJECT_TWIST)
        # one factor for the whole twist keeps the object's relative motion along f_t
        linear_norm = math.hypot(twist[0], twist[1], twist[2])
        angular_norm = math.hypot(twist[3], twist[4], twist[5])
        scale = min(1.0, p.max_linear_speed / max(linear_norm, 1e-300), p.max_angular_speed / max(angular_norm, 1e-300))
        saturated = scale < 1.0
        if saturated:
            twist *= scale
        e1, e2, e3 = x1, x2, x3 - p.flow.attractor_height
        g1, g2, g3 = self._finger_gain
        epsilon = math.exp(-(g1 * e1 * e1 + g2 * e2 * e2 + g3 * e3 * e3))  # Eq. (33)
        return twist, saturated, epsilon, finger_targets(epsilon, p.hand_cage, p.power_grasp)
