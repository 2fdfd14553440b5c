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

from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from fingerflow import kernel
from fingerflow._checks import FloatArray, as_array, ready
from fingerflow._yaml import ConfigError
from fingerflow.extent import axis_offsets
from fingerflow.fingers import ClosingFilter, finger_targets
from fingerflow.flow import Region, semi_tangent_flow
from fingerflow.hull import HandHull
from fingerflow.orientation import co_stiffness, nearest_rotation
from fingerflow.params import FingerFlowParams

_REGIONS = tuple(Region)


class StepResult(NamedTuple):
    """References of one control tick (read-only arrays; a named tuple, whose construction
    costs a fifth of a frozen dataclass's in the tick).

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
        hull = self.hull(params.hand_cage)
        palm_gap = params.flow.attractor_height - (hull.params.palm_height + hull.half_width)
        if palm_gap <= 0.0:
            raise ConfigError(
                f"attractor: x3* = {params.flow.attractor_height} m lies inside the extended palm "
                f"(its top is at {params.flow.attractor_height - palm_gap:.4f} m); raise it or lower hull.palm.height"
            )
        h = params.hull
        capsule = params.object_extent == "capsule"
        axial = axis_offsets(params.object_half_length, params.object_radius) if capsule else np.zeros(0)
        # the kernel's constant inputs, packed once (fingerflow.kernel.step)
        self._constants = kernel.step_constants(params, hull.m, hull.half_width, self._g, axial)
        self._flow = kernel.flow_tuple(params.flow)
        self._no_twist = np.zeros(6)
        self._q_shape = (h.n_finger_joints,)
        self._symmetric = params.object_symmetry == "axis"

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

    def closing_filter(self, period: float) -> ClosingFilter:
        """The low-pass and hold the fingers' ``ε`` passes through at the control period
        ``period`` [s] (``closing_time_constant``, ``closing_hold``, ``closing_hold_rate``,
        ``closing_open_rate``;
        :class:`fingerflow.fingers.ClosingFilter`): feed it each tick's
        :attr:`StepResult.closing` with the sensed opposition, and send :meth:`finger_targets`
        of what it returns."""
        p = self.params
        return ClosingFilter(p.closing_time_constant, period, p.closing_hold, p.closing_hold_rate, p.closing_open_rate)

    def finger_targets(self, epsilon: float) -> FloatArray:
        """``q_{f,r}`` [rad] of Eq. (32) for the closing ratio ``epsilon``."""
        return finger_targets(epsilon, self.params.hand_cage, self.params.power_grasp)

    def object_flow(self, x: FloatArray, q_fingers: FloatArray) -> FloatArray:
        """``f_t(x)`` (3,) [m/s] of Eq. (18) for one object position ``x`` (3,) [m] in ``{H}``."""
        point = as_array("x", x, (3,))
        hull = self.hull(as_array("q_fingers", q_fingers, (self.params.hull.n_finger_joints,)))
        v1, v2, v3, *_ = kernel.point_flow(*hull.posed, point[0], point[1], point[2], self._flow)
        return np.array([v1, v2, v3])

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
        x, rotation, q = object_position, object_rotation, q_fingers
        twist = self._no_twist if object_twist is None else object_twist
        if not (ready(x, (3,)) and ready(rotation, (3, 3)) and ready(q, self._q_shape) and ready(twist, (6,))):
            x, rotation, q, twist = self._checked(x, rotation, q, object_twist)
        out = self._kernel_step(x, rotation, q, twist)
        if out[0] == 1:  # not finite: the check names the argument
            self._checked(x, rotation, q, object_twist)
        if out[0] == 2:  # not a rotation: its scale off first, so the fix cannot overflow
            size = float(np.abs(rotation).max())
            rotation = nearest_rotation(rotation / size if size > 2.0 else rotation)
            out = self._kernel_step(x, rotation, q, twist)
        _, region, r = out
        r.flags.writeable = False  # and so every view of it
        at = self._q_shape[0] + 6
        gamma, eta, angle, epsilon, saturated = r[at + 6 :].tolist()
        return StepResult(
            hand_twist=r[:6],
            finger_targets=r[6:at],
            object_velocity=r[at : at + 3],
            region=_REGIONS[region],
            gamma=gamma,
            eta=eta,
            angle=angle,
            closing=epsilon,
            saturated=saturated > 0.0,
            free_axis=r[at + 3 : at + 6] if self._symmetric else None,
        )

    def _kernel_step(self, x: FloatArray, rotation: FloatArray, q: FloatArray, twist: FloatArray) -> tuple[Any, ...]:
        index, floats, sizes = self._constants
        result: tuple[Any, ...] = kernel.step(index, floats, sizes, self._flow, q, x, rotation, twist)
        return result

    def _checked(
        self, x: object, rotation: object, q: object, twist: object
    ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """The inputs as the kernel takes them; ``ValueError`` naming the first bad one."""
        return (
            np.ascontiguousarray(as_array("object_position", x, (3,))),
            np.ascontiguousarray(as_array("object_rotation", rotation, (3, 3))),
            np.ascontiguousarray(as_array("q_fingers", q, self._q_shape)),
            self._no_twist if twist is None else np.ascontiguousarray(as_array("object_twist", twist, (6,))),
        )

    def angular_velocity(self, object_rotation: FloatArray) -> tuple[float, float, float]:
        """``ω`` [rad/s] of Eq. (20) in ``{H}``, before the speed limit: the axial vector of
        ``ᴴR_O (ᴴR_d)ᵀ G`` (``G`` the orientation gain), toward the nearest of the cylinder's
        desired orientations with ``object_symmetry: axis`` (:func:`fingerflow.kernel.angular_velocity`)."""
        p = self.params
        rotation = np.ascontiguousarray(object_rotation, dtype=np.float64)
        result: tuple[float, float, float] = kernel.angular_velocity(
            rotation, p.desired_rotation, self._g, p.object_symmetry == "axis"
        )
        return result

    def references(
        self,
        object_position: FloatArray,
        object_rotation: FloatArray,
        object_flow: FloatArray | tuple[float, float, float],
        object_twist: FloatArray | None = None,
    ) -> tuple[FloatArray, bool, float, FloatArray]:
        """Hand and finger references for a given object flow ``f`` (Eq. (19)-(21), (32)-(33)):
        ``(twist, saturated, ε, q_{f,r})`` with ``v = -f`` (``- ω × x``), ``ω`` of Eq. (20)
        (:func:`fingerflow.kernel.references`).

        :meth:`step` computes them with the semi-tangent flow; a baseline (PBVS) with its own
        law. Inputs are taken as already checked (``object_rotation`` a rotation).
        """
        p = self.params
        given = self._no_twist if object_twist is None else as_array("object_twist", object_twist, (6,))
        result: tuple[FloatArray, bool, float, FloatArray] = kernel.references(
            np.asarray(object_position, dtype=np.float64), np.asarray(object_flow, dtype=np.float64),
            self.angular_velocity(object_rotation), given, p.compensate_rotation, p.max_linear_speed,
            p.max_angular_speed, p.flow.attractor_height, p.finger_gain, p.hand_cage, p.power_grasp,
        )  # fmt: skip
        return result
