"""Differential IK: from the hand twist of Finger Flow to the active arm joints' velocities.

The decision variable is ``q̇`` of the active joints (neoDavid: 5; footnote 6); every other
joint gets exactly zero. With ``J = [J_v; J_ω]`` the Jacobian of ``{H}`` in its own frame
(Pinocchio ``LOCAL``, at the measured configuration) and the body twist ``[v; ω]`` of
``FingerFlow.step``, the IK has three priorities (footnote 7: 5 joints cannot track 6-D):

1. translation, exactly: the equality constraint ``J_v q̇ = s v`` with ``s = 1`` whenever
   the limits allow it, else the largest ``s ∈ [0, 1]`` they allow (``w_s s`` in the cost):
   the hand then moves slower but keeps the flow's direction, which is what keeps the object
   off the hull;
2. orientation, in what the translation leaves free: ``w_r |W (J_ω q̇ - ω)|²``, with
   ``W = I`` or, given a free axis ``a`` (a cylinder's axis, about which its spin does not
   matter), ``W = I - (1 - √w_a) a aᵀ``: with ``w_a = 0`` 5 joints have the 3 + 2 they need
   (the spin about ``a`` then follows from them), with ``w_a > 0`` the spin costs ``w_a w_r``;
3. posture, below both: ``w_p |q̇ - K_p (q_pref - q)|²``, plus damping ``λ |q̇|²``;

subject to the joint limits over one control period, ``q_min + m ≤ q + q̇ dt ≤ q_max - m``
(a joint already inside the margin may stay, not go deeper), and ``|q̇| ≤ q̇_max``: one QP in
``[q̇; s]`` per tick. Its mode is ``exact`` (``s = 1``, no limit active), ``limited``
(``s = 1``, some limit active) or ``scaled`` (``s < 1``). A limit can block the flow's
direction outright (``s`` near 0: the hand would stall against it); below ``s_min`` the IK
also solves the *soft* QP, translation weighted ``w_t = 10³`` instead of exact, and takes it
if it makes more progress along ``v`` (mode ``soft``: the hand slides along the limit). If
the solver fails, the command is damped least squares scaled into the limits (``fallback``).
:meth:`DifferentialIK.solve` never raises: bad input (anything but finite real numbers of the
right shape) gives a zero command (``bad_input``); finite inputs of any magnitude are scaled
into ``MAX_LINEAR``, ``MAX_ANGULAR``, ``MAX_POINT_DISTANCE`` first; the command always lies in
the joint limits' box; every mode is counted in :attr:`DifferentialIK.counts`.
"""

from __future__ import annotations

import math
from collections import Counter
from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin
from fingerflow.controllers.params import CONTROL_RATE_HZ, IKParams
from fingerflow.controllers.qp import QPSolver, make_solver
from fingerflow.robots.pinocchio_model import PinocchioRobot

from fingerflow._checks import FloatArray, as_array

TRANSLATION_WEIGHT = 1e3  # w_t of the soft QP
# Inputs beyond any arm's reach are scaled down in their direction before the QP, so that its
# numbers stay well conditioned for any finite input: twists above these norms [m/s], [rad/s]
# (far beyond any joint's velocity limit, so the command is the same), a point farther [m].
MAX_LINEAR = 100.0
MAX_ANGULAR = 100.0
MAX_POINT_DISTANCE = 100.0
_SQRT3 = math.sqrt(3.0)
SCALE_WEIGHT = 1e4  # w_s: the translation's scale s outweighs any orientation or posture cost


@dataclass(frozen=True)
class IKResult:
    """One IK command.

    Attributes:
        velocity: ``q̇`` of the active joints [rad/s].
        mode: ``exact``, ``limited``, ``scaled``, ``soft``, ``fallback`` or ``bad_input`` (module docstring).
        scale: ``s``, the share of the translation tracked (1 in modes exact and limited).
        jacobian, twist: what it solved for (for the errors below).
    """

    velocity: FloatArray
    mode: str
    scale: float
    jacobian: FloatArray
    twist: FloatArray

    @property
    def translation_error(self) -> float:
        """``|J_v q̇ - v|`` [m/s]."""
        return float(np.linalg.norm(self.jacobian[:3] @ self.velocity - self.twist[:3]))


class ArmModel:
    """Pinocchio model of the active joints alone: the robot's model with every other joint
    locked at its home (or locked) value; ``{H}`` does not depend on the fingers."""

    def __init__(self, robot: PinocchioRobot, frame: str = "hand", active: tuple[str, ...] | None = None) -> None:
        spec = robot.spec
        self.active = tuple(active) if active is not None else spec.arm_active
        unknown = [name for name in self.active if name not in spec.full_joints]
        if unknown:
            raise ValueError(
                f"active joint {unknown[0]!r} is unknown; robot {spec.name!r} has {list(spec.full_joints)}"
            )
        model = robot.full.model
        reference = robot.full.to_pin(spec.home())
        lock = [model.getJointId(n) for n in spec.full_joints if n not in self.active]
        self.model = pin.buildReducedModel(model, lock, reference)
        self.data = self.model.createData()
        link = spec.frames.get(frame, frame)
        if not self.model.existFrame(link):
            raise ValueError(f"frame {frame!r} is unknown to robot {spec.name!r}")
        self.frame = int(self.model.getFrameId(link))
        order = [self.model.joints[self.model.getJointId(n)].idx_q for n in self.active]
        self._order = np.array(order)
        self.n = len(self.active)
        lim = robot.limits()
        index = [spec.full_joints.index(n) for n in self.active]
        self.lower, self.upper, self.velocity_limit = lim.lower[index], lim.upper[index], lim.velocity[index]
        self.home = spec.home()[index]

    def preferred(self, posture: FloatArray | None = None) -> FloatArray:
        """A preferred posture of the active joints [rad] (``home`` by default), checked."""
        out = self.home if posture is None else np.asarray(posture, dtype=np.float64)
        if out.shape != (self.n,) or not np.all(np.isfinite(out)):
            raise ValueError(f"posture must be {self.n} finite joint values, got {posture!r}")
        return out

    def model_configuration(self, q: FloatArray) -> FloatArray:
        """``q`` (``active`` order) as this Pinocchio model's configuration vector."""
        q_pin = np.empty(self.n)
        q_pin[self._order] = q
        return q_pin

    def active_order(self, values: FloatArray) -> FloatArray:
        """A vector in this Pinocchio model's order (a configuration, a velocity) in ``active`` order."""
        out: FloatArray = np.asarray(values)[self._order]
        return out

    def jacobian(self, q: FloatArray) -> FloatArray:
        """``J`` (6, n) of the frame in its own axes (``LOCAL``), columns in ``active`` order."""
        jac = pin.computeFrameJacobian(self.model, self.data, self.model_configuration(q), self.frame, pin.LOCAL)
        out: FloatArray = jac[:, self._order]
        return out


Box = tuple[FloatArray, FloatArray, FloatArray, FloatArray]  # -q̇_max, q̇_max, q_min + m, q_max - m


def limit_box(arm: ArmModel, params: IKParams) -> Box:
    vmax = arm.velocity_limit * params.velocity_scale
    return -vmax, vmax, arm.lower + params.limit_margin, arm.upper - params.limit_margin


def bounds_into(box: Box, q: FloatArray, rate: float, lower: FloatArray, upper: FloatArray) -> None:
    """Box on ``q̇`` at ``q``, written into ``lower``, ``upper``: the position limits (with the
    margin) over one period ``1/rate`` and the velocity limits. It always holds 0: a joint
    inside the margin may stay but not go deeper."""
    vmin, vmax, low, high = box
    np.maximum(vmin, np.minimum(0.0, (low - q) * rate), out=lower)
    np.minimum(vmax, np.maximum(0.0, (high - q) * rate), out=upper)


def velocity_bounds(
    arm: ArmModel, q: FloatArray, params: IKParams, rate_hz: float = CONTROL_RATE_HZ
) -> tuple[FloatArray, FloatArray]:
    """The box on ``q̇`` at ``q`` for a command held one period ``1/rate_hz`` [s] (see
    :func:`bounds_into`)."""
    lower, upper = np.empty(arm.n), np.empty(arm.n)
    bounds_into(limit_box(arm, params), q, rate_hz, lower, upper)
    return lower, upper


def _solve3(m: FloatArray, r: FloatArray) -> FloatArray | None:
    """``m⁻¹ r`` for a 3×3 ``m`` by Cramer's rule (numpy's solver costs ~10 µs here)."""
    (a, b, c), (d, e, f), (g, h, i) = m.tolist()
    det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g)
    if abs(det) < 1e-300:
        return None
    x, y, z = r.tolist()
    return np.array(
        [
            (x * (e * i - f * h) - b * (y * i - f * z) + c * (y * h - e * z)) / det,
            (a * (y * i - f * z) - x * (d * i - f * g) + c * (d * z - y * g)) / det,
            (a * (e * z - y * h) - b * (d * z - y * g) + x * (d * h - e * g)) / det,
        ]
    )


def _bounded_twist(twist: FloatArray) -> FloatArray:
    """``twist`` scaled down, direction kept, so that ``|v| <= MAX_LINEAR`` and ``|ω| <=
    MAX_ANGULAR`` (computed without overflow for any finite input)."""
    largest = float(np.abs(twist).max())
    if largest * _SQRT3 <= min(MAX_LINEAR, MAX_ANGULAR):  # both norms within bounds: every tick's case
        return twist
    unit = twist / largest
    factor = min(
        1.0,
        MAX_LINEAR / (largest * math.hypot(*unit[:3]) or 1.0),
        MAX_ANGULAR / (largest * math.hypot(*unit[3:]) or 1.0),
    )
    return twist * factor if factor < 1.0 else twist


def scale_into(velocity: FloatArray, lower: FloatArray, upper: FloatArray) -> FloatArray:
    """The largest ``s ∈ [0, 1]`` times ``velocity`` inside the box (which holds 0)."""
    scale = 1.0
    for v, lo, hi in zip(velocity, lower, upper, strict=True):
        if v > hi:
            scale = min(scale, hi / v)
        elif v < lo:
            scale = min(scale, lo / v)
    return np.clip(scale * velocity, lower, upper)


class ArmIK:
    """What every differential IK of the stack holds: its parameters, the arm model of the
    active joints for ``frame``, the preferred posture and the control rate [Hz] (each command
    is held ``1/rate_hz`` [s], over which the limits must hold)."""

    def __init__(
        self,
        robot: PinocchioRobot,
        params: IKParams | None = None,
        frame: str = "hand",
        active: tuple[str, ...] | None = None,
        posture: FloatArray | None = None,
        rate_hz: float = CONTROL_RATE_HZ,
    ) -> None:
        self.params = params or IKParams.default()
        self.arm = ArmModel(robot, frame, active)
        if not (isinstance(rate_hz, (int, float)) and math.isfinite(rate_hz) and rate_hz > 0.0):
            raise ValueError(f"rate_hz must be a finite rate > 0 [Hz], got {rate_hz!r}")
        self.rate_hz = float(rate_hz)
        self.posture = self.arm.preferred(posture)


class DifferentialIK(ArmIK):
    """The QP differential IK (module docstring) for one robot, frame and set of active joints."""

    def __init__(self, robot: PinocchioRobot, params: IKParams | None = None, **arm: Any) -> None:
        """``arm``: :class:`ArmIK`'s ``frame``, ``active``, ``posture``, ``rate_hz``."""
        super().__init__(robot, params, **arm)
        n = self.arm.n
        if n < 4:
            raise ValueError(f"the IK needs at least 4 active joints (3 for the translation), got {n}")
        self.solver_name = self.params.solver
        self._qp: QPSolver = make_solver(self.params.solver, n + 1, 3)
        self._soft: QPSolver = make_solver(self.params.solver, n, 0)
        self._no_rows, self._no_values = np.zeros((0, n)), np.zeros(0)
        p = self.params
        self._reg2 = 2.0 * (p.posture_weight + p.damping) * np.eye(n)
        self._hess = np.zeros((n + 1, n + 1))
        self._hess[n, n] = 2.0  # s ∈ [0, 1] with pull w_s ≫ 1: at its bound 1 whenever feasible
        self._grad = np.zeros(n + 1)
        self._grad[n] = -SCALE_WEIGHT
        rate = p.posture_weight * p.posture_gain
        self._two_rate, self._two_pull = 2.0 * rate, 2.0 * rate * self.posture
        self._two_wr = 2.0 * p.orientation_weight
        self._spin_cut = 1.0 - math.sqrt(p.free_axis_weight)
        self._rate = self.rate_hz
        self._lower = np.zeros(n + 1)  # s ∈ [0, 1]
        self._upper = np.ones(n + 1)
        self._rows = np.zeros((3, n + 1))
        self._zero3 = np.zeros(3)
        self._box = limit_box(self.arm, p)
        self.counts: Counter[str] = Counter()

    @property
    def n(self) -> int:
        return self.arm.n

    def solve(
        self, q: FloatArray, twist: FloatArray, point: FloatArray | None = None, free_axis: FloatArray | None = None
    ) -> IKResult:
        """``q̇`` for the active joints at their measured values ``q`` (n,) [rad] and the body
        twist ``[v; ω]`` (6,) of the frame [m/s, rad/s]. Never raises.

        With ``point`` (a point of the frame, in its axes [m]: the object's position ``x``), the
        exact translation is that of the hand-fixed point there, ``v + ω × x``, with the
        Jacobian ``J_v - [x]× J_ω``. Then the object moves relative to the hand exactly as the
        twist says even when the arm cannot give the rotation (5 joints): with Finger Flow's
        ``v = -f - ω × x`` (``compensate_rotation``) that is ``ẋ = f`` whatever ``ω`` turns out.

        With ``free_axis`` (a direction in the frame's axes, e.g. ``StepResult.free_axis``) the
        orientation cost leaves the rotation about it free (module docstring).
        """
        n = self.n
        try:
            q = as_array("q", q, (n,))
            twist = as_array("twist", twist, (6,))
            if point is not None:
                point = as_array("point", point, (3,))
            if free_axis is not None:
                free_axis = as_array("free_axis", free_axis, (3,))
        except ValueError:
            self.counts["bad_input"] += 1
            return IKResult(np.zeros(n), "bad_input", float("nan"), np.zeros((6, n)), np.zeros(6))
        if float(np.abs(q).max()) > 1e300:  # so that the limits' box cannot overflow
            q = np.clip(q, -1e300, 1e300)
        twist = _bounded_twist(twist)
        if point is not None:
            size = float(np.abs(point).max())
            if size > MAX_POINT_DISTANCE:  # same direction, at MAX_POINT_DISTANCE
                unit = point / size
                point = unit * (MAX_POINT_DISTANCE / float(np.linalg.norm(unit)))
        jac = self.arm.jacobian(q)
        if point is not None:  # the Jacobian and the target of the hand-fixed point at x
            x1, x2, x3 = point.tolist()
            skew = np.array([[0.0, -x3, x2], [x3, 0.0, -x1], [-x2, x1, 0.0]])
            jac = jac.copy()
            jac[:3] -= skew @ jac[3:]
            twist = twist.copy()
            twist[:3] += np.cross(twist[3:], point)
        j_v, j_w = jac[:3], jac[3:]
        v = twist[:3]
        n1 = n + 1
        # the QP ½ xᵀ P x + cᵀ x in x = [q̇; s]: P, c are twice the cost q̇ᵀ H q̇ + 2 gᵀ q̇ of
        # orientation, posture and damping, minus w_s s; J_v q̇ - s v = 0; the box
        hess, grad, rows, lower_s, upper_s = self._hess, self._grad, self._rows, self._lower, self._upper
        w = twist[3:]
        if free_axis is not None:  # |W e|² with W = I - (1 - √w_a) a aᵀ: J_ω and ω through W
            size = math.hypot(*free_axis.tolist())
            if size > 0.0 and math.isfinite(size):
                a = free_axis / size
                j_w = j_w - self._spin_cut * np.outer(a, a @ j_w)
                w = w - self._spin_cut * float(a @ w) * a
        hess[:n, :n] = self._two_wr * (j_w.T @ j_w) + self._reg2
        grad[:n] = self._two_rate * q - (self._two_wr * (j_w.T @ w) + self._two_pull)
        rows[:, :n] = j_v
        rows[:, n] = -v
        lower, upper = lower_s[:n], upper_s[:n]
        bounds_into(self._box, q, self._rate, lower, upper)
        velocity, scale, mode = None, float("nan"), "fallback"
        x = self._qp.solve(hess, grad, rows, self._zero3, lower_s, upper_s)
        if x is not None and x.shape == (n1,):
            velocity, scale = self._finish(x, j_v, v)
            active = (velocity <= lower + 1e-12).any() or (velocity >= upper - 1e-12).any()
            mode = "scaled" if scale < 1.0 else "limited" if active else "exact"
        if scale < self.params.scale_min or velocity is None:
            # the flow's direction is (nearly) blocked: slide along the limits instead
            soft_hess = hess[:n, :n] + (2.0 * TRANSLATION_WEIGHT) * (j_v.T @ j_v)
            soft_grad = grad[:n] - (2.0 * TRANSLATION_WEIGHT) * (j_v.T @ v)
            y = self._soft.solve(soft_hess, soft_grad, self._no_rows, self._no_values, lower, upper)
            progress = float(v @ (j_v @ y)) if y is not None and y.shape == (n,) else -math.inf
            if velocity is None or progress > (scale + 1e-6) * float(v @ v):
                velocity, mode = y, "soft"
                scale = progress / max(float(v @ v), 1e-300)
        if velocity is None or not np.isfinite(velocity).all():
            mode, scale = "fallback", float("nan")
            try:
                damped = jac.T @ np.linalg.solve(jac @ jac.T + 1e-4 * np.eye(6), twist)
            except np.linalg.LinAlgError:
                damped = np.zeros(n)
            velocity = scale_into(damped, lower, upper) if np.isfinite(damped).all() else np.zeros(n)
        velocity = np.minimum(np.maximum(velocity, lower), upper)  # solver tolerances never cross a limit
        self.counts[mode] += 1
        return IKResult(velocity, mode, scale, jac, twist)

    def joint_velocity(self, result: IKResult, names: tuple[str, ...]) -> FloatArray:
        """``result``'s velocity spread over the joints ``names`` (e.g. all arm joints): the
        active ones get theirs, every other joint exactly zero."""
        out = np.zeros(len(names))
        for i, name in enumerate(self.arm.active):
            if name in names:
                out[names.index(name)] = result.velocity[i]
        return out

    def _finish(self, x: FloatArray, j_v: FloatArray, v: FloatArray) -> tuple[FloatArray, float]:
        """``(q̇, s)`` from the QP's solution, the equality made exact for inexact solvers."""
        n = self.n
        velocity, scale = x[:n], float(min(1.0, max(0.0, x[n])))
        if scale > 1.0 - 1e-9:
            scale = 1.0
        if self._qp.exact:  # active-set solvers meet equalities to rounding
            return velocity, scale
        # ADMM and interior-point solvers leave ~their tolerance on J_v q̇ = s v
        residual = scale * v - j_v @ velocity
        if float(residual @ residual) > 1e-20 * (1.0 + float(v @ v)):
            correction = _solve3(j_v @ j_v.T, residual)
            if correction is not None:
                velocity = velocity + j_v.T @ correction
        return velocity, scale
