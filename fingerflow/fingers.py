"""The finger motion generator of Sec. 5: closing from the hand cage to the power grasp
(Eq. (32)-(33), computed by :mod:`fingerflow.kernel`), and what of ours the closing ratio the
fingers follow may pass through (:class:`ClosingFilter`: a low-pass, and a hold that closes
the fingers on what the thumb and a finger feel)."""

from __future__ import annotations

import numpy as np

from fingerflow import kernel
from fingerflow._checks import FloatArray


def closing_ratio(error: FloatArray, finger_gain: FloatArray) -> FloatArray:
    """``ε(x) = exp(-x̃ᵀ Q_f x̃)`` of Eq. (33), ``Q_f = diag(finger_gain)`` [1/m²].

    ``error`` is ``x̃ = x - x*`` [m], shape (3,) or (N, 3); returns a scalar or (N,), in ``(0, 1]``.
    """
    e = np.asarray(error, dtype=np.float64)
    rows = np.ascontiguousarray(e.reshape(-1, 3))
    result: FloatArray = kernel.closing_batch(rows, np.asarray(finger_gain, dtype=np.float64))
    return result.reshape(e.shape[:-1])


def finger_targets(epsilon: float, hand_cage: FloatArray, power_grasp: FloatArray) -> FloatArray:
    """``q_{f,r} = ε q_{f,d} + (1 - ε) q_{f,o}`` [rad], Eq. (32)."""
    result: FloatArray = kernel.finger_targets(
        float(epsilon), np.asarray(hand_cage, dtype=np.float64), np.asarray(power_grasp, dtype=np.float64)
    )
    return result


def closing_direction(hand_cage: FloatArray, power_grasp: FloatArray) -> FloatArray:
    """``d = sign(q_{f,d} - q_{f,o})``: the way each finger joint moves as Eq. (32) closes the
    fingers from the hand cage to the power grasp (``+1``, ``-1``, or ``0`` for a joint that
    does not move)."""
    out: FloatArray = np.sign(np.asarray(power_grasp, dtype=np.float64) - np.asarray(hand_cage, dtype=np.float64))
    return out


def engaged(torques: FloatArray, torque_min: float, direction: FloatArray | None = None) -> np.ndarray:
    """The finger joints that feel the object: Sec. 6's ``τ_{i,ext} ≥ τ_{i,min}`` (a mask).

    With the closing ``direction`` ``d`` (:func:`closing_direction`), joint ``i`` counts when its
    external torque ``τ_i`` [N m] resists its closing by at least ``τ_min`` [N m],
    ``-d_i τ_i ≥ τ_min``: an object held in the hand pushes the closing fingers open, one
    pressed on the back of a finger pushes it closed. A joint that does not move in the
    closing (``d_i = 0``, a finger's abduction) has no closing to resist and counts by
    ``|τ_i| ≥ τ_min``. Without ``direction`` every joint counts so (0.22.0's reading). NaN
    never counts."""
    tau = np.asarray(torques, dtype=np.float64)
    if direction is None:
        return np.abs(tau) >= torque_min
    return np.where(direction == 0.0, np.abs(tau), -direction * tau) >= torque_min


class ClosingFilter:
    """The closing ratio the fingers follow: ``ε`` of Eq. (33) through a first-order low-pass
    of time constant ``τ_ε`` [s], sampled at the control period ``Δt`` [s], and closing on
    toward the power grasp at the rate ``ρ`` [1/s] while the object is felt between the thumb
    and a finger, and falling at most at the rate ``ρ_o`` [1/s] (all ours):

        ε_l(k) = ε_f(k-1) + (1 - exp(-Δt / τ_ε)) (ε(k) - ε_f(k-1)),
        ε_c(k) = min(1, max(ε_l(k), ε_f(k-1) + ρ Δt))  if o(k) and ε_f(k-1) ≥ ε_h,  else ε_l(k),
        ε_f(k) = max(ε_c(k), ε_f(k-1) - ρ_o Δt),

    ``ε_f(0) = ε(0)``, and ``q_{f,r} = ε_f q_{f,d} + (1 - ε_f) q_{f,o}`` (Eq. (32)). ``o(k)`` is
    the opposition the caller senses (:func:`fingerflow.controllers.grasp.opposed`: the thumb
    and another finger both feel an external torque).

    ``ε`` is a steep function of the tracked position (``Q_f``): the tracker's sample steps
    and noise reach the fingers at once, and a grasped object pushed off ``x*`` by the
    closing itself opens them (docs/results.md, "Version 0.6.0", "version 0.7.0"). The
    low-pass smooths both and lags the closing. The hold keeps fingers that have the object
    between them from reopening and closes them on to the power grasp ``q_{f,d}`` (``ρ = 0``
    only keeps them: that freezes fingertip pinches the paper's law would reopen; a step to
    ``q_{f,d}`` squeezes a large slippery bottle out: docs/results.md, "The hold closes the
    fingers"), and lets them reopen (the paper's recovery) once the thumb or every finger has
    lost the object. The bound on the opening keeps fingers closing on an object that the
    closing itself pushes off ``x*`` (a standing bottle the thumb tips away: ``ε`` of Eq. (33)
    falls with it faster than the other fingers reach it; docs/results.md, version 0.24.0)
    while an object that leaves the cage is still let go, at ``ρ_o``. ``τ_ε = 0`` passes
    ``ε`` through, ``ε_h = None`` never holds and ``ρ_o = None`` bounds nothing: the paper's
    law. ``ε_f`` stays in ``[0, 1]``; a value that is not finite leaves ``ε_f`` where it was.
    """

    def __init__(
        self,
        time_constant: float,
        period: float,
        hold: float | None = None,
        hold_rate: float = 0.0,
        open_rate: float | None = None,
    ) -> None:
        if not (np.isfinite(time_constant) and time_constant >= 0.0):
            raise ValueError(f"time_constant: must be a finite number >= 0 [s], got {time_constant!r}")
        if not (np.isfinite(period) and period > 0.0):
            raise ValueError(f"period: must be a finite number > 0 [s], got {period!r}")
        if hold is not None and not (np.isfinite(hold) and 0.0 <= hold <= 1.0):
            raise ValueError(f"hold: must be a number in [0, 1] or None, got {hold!r}")
        if not (np.isfinite(hold_rate) and hold_rate >= 0.0):
            raise ValueError(f"hold_rate: must be a finite number >= 0 [1/s], got {hold_rate!r}")
        if open_rate is not None and not (np.isfinite(open_rate) and open_rate > 0.0):
            raise ValueError(f"open_rate: must be a finite number > 0 [1/s] or None, got {open_rate!r}")
        self.time_constant, self.period = float(time_constant), float(period)
        self.hold, self.hold_rate = (None if hold is None else float(hold)), float(hold_rate)
        self.open_rate = None if open_rate is None else float(open_rate)
        self._gain = 1.0 if time_constant == 0.0 else -float(np.expm1(-period / time_constant))
        self._value: float | None = None

    @property
    def value(self) -> float | None:
        """``ε_f``, or ``None`` before the first :meth:`update`."""
        return self._value

    def update(self, epsilon: float, opposed: bool = False) -> float:
        """Advance one period with the closing ratio ``ε`` of this tick and the sensed
        opposition ``o`` (the thumb and a finger on the object); return ``ε_f``."""
        e = float(epsilon)
        if not np.isfinite(e):
            return 0.0 if self._value is None else self._value
        e = min(max(e, 0.0), 1.0)
        last = self._value
        if last is None or self._gain == 1.0:
            value = e
        else:
            value = last + self._gain * (e - last)
        if last is not None and opposed and self.hold is not None and last >= self.hold:
            value = min(1.0, max(value, last + self.hold_rate * self.period))
        if last is not None and self.open_rate is not None:
            value = max(value, last - self.open_rate * self.period)
        self._value = value
        return value

    def reset(self) -> None:
        """Forget the past: the next :meth:`update` starts from its own ``ε``."""
        self._value = None
