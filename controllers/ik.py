"""Differential IK: from the hand twist of Finger Flow to the active arm joints' velocities.

The decision variable is ``q̇`` of the active joints (neoDavid: 5; footnote 6); every other
joint gets exactly zero. With ``J = [J_v; J_ω]`` the Jacobian of ``{H}`` in its own frame
(Pinocchio ``LOCAL``, at the measured configuration) and the body twist ``[v; ω]`` of
``FingerFlow.step``, the IK has three priorities (footnote 7: 5 joints cannot track 6-D):

1. the translation's direction, exactly: the equality constraint ``J_v q̇ = s v``, with the
   share ``s ∈ [0, 1]`` of its speed in the cost as ``s² - w_s s``, a pull of unit weight
   toward ``s₀ = w_s / 2``: the hand keeps the flow's direction, which is what keeps the object
   off the hull, at a speed the orientation may take from;
2. the orientation: ``w_r |W (J_ω q̇ - ω)|²``, with ``W = I`` or, given a free axis ``a`` (a
   cylinder's axis, about which its spin does not matter), ``W = I - (1 - √w_a) a aᵀ``: with
   ``w_a = 0`` 5 joints have the 3 + 2 they need (the spin about ``a`` then follows from them),
   with ``w_a > 0`` the spin costs ``w_a w_r``. With ``w_s ≫ 2`` (10⁴, 0.9.0's constant) the
   translation comes first at the flow's full speed (``s = 1`` whenever the limits allow it)
   and the hand turns with whatever joint speed that leaves; on neoDavid that turns the
   cylinder's axis away from ``ᴴR_d`` while the velocity limits bind. neoDavid's arm runs
   ``w_s = 2`` (``s₀ = 1``): the flow's full speed where nothing binds, traded against the turn
   where the limits bind (docs/results.md, "The IK follows the flow's speed"; 0.10.0-0.19.0:
   ``w_s = 1``, half the flow's speed, "The arm gives the turn time");
3. posture, below both: ``w_p |q̇ - K_p (q_pref - q)|²``, plus damping ``λ |q̇|²``;

subject to the joint limits over one control period, ``q_min + m ≤ q + q̇ dt ≤ q_max - m``
(a joint already inside the margin may stay, not go deeper), ``|q̇| ≤ q̇_max`` and, where the
robot names its body (``robot.yaml`` ``frames.body``), the velocity dampers that keep the
arm's links off it (:mod:`fingerflow.controllers.body_clearance`): one QP in ``[q̇; s]`` per
tick. Its mode is ``exact`` (``s = 1``, no limit active), ``limited``
(``s = 1``, some limit active) or ``scaled`` (``s < 1``). A limit can block the flow's
direction outright (``s`` near 0: the hand would stall against it); below ``s_min`` the IK
also solves the *soft* QP, translation weighted ``w_t = 10³`` instead of exact, and takes it
if it makes more progress along ``v`` (mode ``soft``: the hand slides along the limit). If
the solver fails, the command is damped least squares scaled into the limits (``fallback``).
The QP goes to the configured solver (:mod:`fingerflow.controllers.qp`); with the default,
``active_set`` (ours), the tick's QP is set up, solved and read back in one compiled call
(:func:`fingerflow.controllers.ik_kernel.prepare_solve_finish`).
:meth:`DifferentialIK.solve` never raises: bad input (anything but finite real numbers of the
right shape) gives a zero command (``bad_input``); finite inputs of any magnitude are scaled
into ``ik_kernel.MAX_LINEAR``, ``MAX_ANGULAR``, ``MAX_POINT_DISTANCE`` first; the command always lies in
the joint limits' box; every mode is counted in :attr:`DifferentialIK.counts`.
"""

from __future__ import annotations

import math
from collections import Counter
from typing import Any, NamedTuple

import numpy as np
import pinocchio as pin
from fingerflow.controllers import ik_kernel
from fingerflow.controllers.body_clearance import BodyClearance
from fingerflow.controllers.params import CONTROL_RATE_HZ, IKParams
from fingerflow.controllers.qp import QP, QPSolver, make_solver
from fingerflow.robots.pinocchio_model import PinocchioRobot, load_geometry

from fingerflow._checks import FloatArray, as_array, ready

TRANSLATION_WEIGHT = 1e3  # w_t of the soft QP
_MODES = {ik_kernel.EXACT: "exact", ik_kernel.LIMITED: "limited", ik_kernel.SCALED: "scaled"}


class IKResult(NamedTuple):
    """One IK command (a named tuple: cheap to build every tick).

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
        self.geometry: pin.GeometryModel | None = None  # collision geometry, where the robot names its body
        if spec.body_links:
            full_geometry = load_geometry(spec, model, pin.COLLISION)
            self.model, self.geometry = pin.buildReducedModel(model, full_geometry, lock, reference)
        else:
            self.model = pin.buildReducedModel(model, lock, reference)
        self.data = self.model.createData()
        link = spec.frames.get(frame, frame)
        if not self.model.existFrame(link):
            raise ValueError(f"frame {frame!r} is unknown to robot {spec.name!r}")
        self.frame = int(self.model.getFrameId(link))
        order = [self.model.joints[self.model.getJointId(n)].idx_q for n in self.active]
        self.order = np.array(order)
        self._in_order = bool(np.array_equal(self.order, np.arange(len(order))))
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
        q_pin[self.order] = q
        return q_pin

    def active_order(self, values: FloatArray) -> FloatArray:
        """A vector in this Pinocchio model's order (a configuration, a velocity) in ``active`` order."""
        out: FloatArray = np.asarray(values)[self.order]
        return out

    def jacobian(self, q: FloatArray) -> FloatArray:
        """``J`` (6, n) of the frame in its own axes (``LOCAL``), columns in ``active`` order."""
        if self._in_order:
            jac: FloatArray = pin.computeFrameJacobian(self.model, self.data, q, self.frame, pin.LOCAL)
            return jac
        jac = pin.computeFrameJacobian(self.model, self.data, self.model_configuration(q), self.frame, pin.LOCAL)
        out: FloatArray = jac[:, self.order]
        return out


def limit_box(arm: ArmModel, params: IKParams) -> FloatArray:
    """``[-q̇_max, q̇_max, q_min + m, q_max - m]`` (4, n): the joint box the IK keeps."""
    vmax = arm.velocity_limit * params.velocity_scale
    return np.ascontiguousarray([-vmax, vmax, arm.lower + params.limit_margin, arm.upper - params.limit_margin])


def velocity_bounds(
    arm: ArmModel, q: FloatArray, params: IKParams, rate_hz: float = CONTROL_RATE_HZ
) -> tuple[FloatArray, FloatArray]:
    """The box on ``q̇`` at ``q`` for a command held one period ``1/rate_hz`` [s]: the position
    limits (with the margin) over that period and the velocity limits. It always holds 0: a
    joint inside the margin may stay but not go deeper (:func:`fingerflow.controllers.ik_kernel.joint_box`)."""
    lower, upper = np.empty(arm.n), np.empty(arm.n)
    q = np.ascontiguousarray(q, dtype=np.float64)
    ik_kernel.joint_box(q, limit_box(arm, params), float(rate_hz), lower, upper)
    return lower, upper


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
        p = self.params
        spec = robot.spec
        self.clearance: BodyClearance | None = None
        if self.arm.geometry is not None:
            self.clearance = BodyClearance(
                self.arm.model, self.arm.geometry, robot.full.model, spec.arm_joints, spec.body_links, self.arm.order, p
            )
        k = 0 if self.clearance is None else self.clearance.k
        self._qp: QPSolver = make_solver(self.params.solver, n + 1, 3, k)
        self._soft: QPSolver = make_solver(self.params.solver, n, 0, k)
        self._compiled = self._qp.name == "active_set"  # ours: the tick's QP solved inside the compiled kernel
        self._solution = np.zeros(n + 1)
        self._no_rows, self._no_values = np.zeros((0, n)), np.zeros(0)
        self._g, self._h = np.zeros((k, n + 1)), np.full(k, np.inf)  # the body's rows in [q̇; s]
        self._reg2 = 2.0 * (p.posture_weight + p.damping) * np.eye(n)
        self._hess = np.zeros((n + 1, n + 1))
        self._hess[n, n] = 2.0  # s² - w_s s, s ∈ [0, 1]: a pull toward w_s / 2
        self._grad = np.zeros(n + 1)
        self._grad[n] = -p.scale_weight
        rate = p.posture_weight * p.posture_gain
        self._two_pull = 2.0 * rate * self.posture
        self._weights = np.array(
            [self.rate_hz, 2.0 * p.orientation_weight, 2.0 * rate, 1.0 - math.sqrt(p.free_axis_weight)]
        )
        self._none = np.zeros(0)  # no point, no free axis
        self._lower = np.zeros(n + 1)  # s ∈ [0, 1]
        self._upper = np.ones(n + 1)
        self._lower_q, self._upper_q = self._lower[:n], self._upper[:n]  # the joints' box: views, refilled each tick
        self._rows = np.zeros((3, n + 1))
        self._zero3 = np.zeros(3)
        self._box = limit_box(self.arm, p)
        # the two QPs, refilled in place each tick: [q̇; s] with J_v q̇ - s v = 0, and the soft one in q̇
        self._main = QP(self._hess, self._grad, self._rows, self._zero3, self._g, self._h, self._lower, self._upper)
        self._slide = QP(self._hess[:n, :n], self._grad[:n], self._no_rows, self._no_values, self._g[:, :n], self._h,
                         self._lower[:n], self._upper[:n])  # fmt: skip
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
        if not (
            ready(q, (n,))
            and ready(twist, (6,))
            and (point is None or ready(point, (3,)))
            and (free_axis is None or ready(free_axis, (3,)))
        ):
            try:
                q = np.ascontiguousarray(as_array("q", q, (n,)))
                twist = np.ascontiguousarray(as_array("twist", twist, (6,)))
                if point is not None:
                    point = np.ascontiguousarray(as_array("point", point, (3,)))
                if free_axis is not None:
                    free_axis = np.ascontiguousarray(as_array("free_axis", free_axis, (3,)))
            except ValueError:
                return self._bad_input()
        hess, grad, rows, lower_s, upper_s = self._hess, self._grad, self._rows, self._lower, self._upper
        lower, upper = self._lower_q, self._upper_q
        if self.clearance is not None:
            self.clearance.rows(self.arm.model_configuration(q), self._g[:, :n], self._h)
        velocity: FloatArray | None = None
        if self._compiled:  # prepare, QP and finish in one compiled call
            status, solved, scale, code, jac, twist = ik_kernel.prepare_solve_finish(
                q, twist, self._none if point is None else point, self._none if free_axis is None else free_axis,
                self.arm.jacobian(q), self._box, self._weights, self._reg2, self._two_pull, hess, grad, rows, lower_s,
                upper_s, self._zero3, self._g, self._h, self._solution,
            )  # fmt: skip
            if status == 1:
                return self._bad_input()
            if status == 0 and code >= 0:
                velocity = solved
        else:
            status, jac, twist = ik_kernel.prepare(
                q, twist, self._none if point is None else point, self._none if free_axis is None else free_axis,
                self.arm.jacobian(q), self._box, self._weights, self._reg2, self._two_pull, hess, grad, rows, lower_s,
                upper_s,
            )  # fmt: skip
            if status:
                return self._bad_input()
            x = self._qp.solve(self._main)
            scale, code = float("nan"), -1
            if x is not None and x.shape == (n + 1,):
                solved, scale, code = ik_kernel.finish(x, jac, twist, self._qp.exact, lower, upper)
                if code >= 0:
                    velocity = solved
        if velocity is not None and scale >= self.params.scale_min:  # every tick's case: done
            mode = _MODES[code]
            self.counts[mode] += 1
            return IKResult(velocity, mode, scale, jac, twist)
        return self._slide_or_fall_back(q, jac, twist, velocity, scale, code)

    def _slide_or_fall_back(
        self, q: FloatArray, jac: FloatArray, twist: FloatArray, velocity: FloatArray | None, scale: float, code: int
    ) -> IKResult:
        """The rare ticks: the main QP's ``velocity`` (mode ``code``) moves less than ``s_min`` of
        the flow (or there is none): the soft QP if it makes more progress, else the damped least
        squares fallback (module docstring)."""
        n = self.n
        hess, grad = self._hess, self._grad
        lower, upper = self._lower_q, self._upper_q
        mode = _MODES[code] if velocity is not None else "fallback"
        if scale < self.params.scale_min or velocity is None:
            # the flow's direction is (nearly) blocked: slide along the limits instead
            j_v, v = jac[:3], twist[:3]
            soft_hess = hess[:n, :n] + (2.0 * TRANSLATION_WEIGHT) * (j_v.T @ j_v)
            soft_grad = grad[:n] - (2.0 * TRANSLATION_WEIGHT) * (j_v.T @ v)
            self._slide.P, self._slide.c = soft_hess, soft_grad
            y = self._soft.solve(self._slide)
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

    def _bad_input(self) -> IKResult:
        self.counts["bad_input"] += 1
        n = self.n
        return IKResult(np.zeros(n), "bad_input", float("nan"), np.zeros((6, n)), np.zeros(6))

    def joint_velocity(self, result: IKResult, names: tuple[str, ...]) -> FloatArray:
        """``result``'s velocity spread over the joints ``names`` (e.g. all arm joints): the
        active ones get theirs, every other joint exactly zero."""
        out = np.zeros(len(names))
        for i, name in enumerate(self.arm.active):
            if name in names:
                out[names.index(name)] = result.velocity[i]
        return out
