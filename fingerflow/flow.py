"""The semi-tangent flow ``f_t(x)`` of Sec. 4.2-4.3 and App. B: the object's velocity field
(computed by :func:`fingerflow.kernel.point_flow`; this module gives its equations and types).

Palmar side ``x3 ≥ 0`` (Eq. (3)-(8), (14)-(17)): on the dynamic plane through the object,
``z = N x`` (Eq. (14)), the linear flow ``f = -A_∥ (z - z*)`` (Eq. (3)) is kept in the cone
``R_0`` above ``s_1`` (which holds the axis set ``D_a`` of Eq. (15)) and rotated elsewhere,

    ż = R(γ) f,   γ = η(Γ) β γ_0,   γ_0 = ∠(f, e),   e = R(π/2) n            (5)-(7), (B.1)

where ``γ_0`` is the signed angle that turns ``f`` onto the tangent flow ``e`` (the paper writes
``R^T(γ)`` with the opposite sign for the wedge: the same rotation). On the boundary
``Γ = 1``: ``η̃ = 1``, ``β = 1`` and ``ż = |f| e`` is tangent (Theorem 2). ``β ∈ [0, 1]`` blends
the rotation to zero on ``s_1``, which makes the flow continuous across ``s_1`` wherever
``R_1`` meets it (Remark 5; the paper obtains this on the fingertip with a virtual ellipse,
App. B.3, which for ``a_1 > a_3`` is tangent to ``s_v``, not to the fingertip, and so loses
tangency on the boundary; ``β`` keeps both, except at the single point ``p_t`` where they are
incompatible when ``a_1 > a_3``; ``s1_continuity="virtual_ellipse"`` gives the paper's
construction instead, on the fingertip):

    β = d_s / (d_s + κ d_h),   d_s = distance to the half-line s_1,  d_h = w (√Γ - 1)

The 3-D flow is ``ẋ = N^T ż`` (Eq. (16)): no motion in ``α``.

Dorsal side ``x3 < 0`` (Eq. (9)-(13)): ``ẋ = -R_n(γ) A x̃`` with ``n = x2``: the ``(x1, x3)`` part
of the linear flow is rotated in the static plane, ``x2`` decays as ``-a_1 x2``. ``γ`` follows
Eq. (6) with the static plane's tangent ``e_s`` (the hull's outward normal projected onto
the ``x1 x3`` plane, turned by ``π/2``). Off the static plane the hull is a solid of
revolution the static plane does not see, so ``Γ`` and the normal ``n_D`` are those of the
hull at the object's own ``α`` (``n_D = ∇Γ/|∇Γ|`` in 3-D, which has a part along ``ê_α`` where
the profile changes with ``α``), and the normal part that the ``x2`` decay adds is removed
near it: ``v ← v - min(1, 1/Γ)² n_{D,2} v_2 n_D``. On the boundary the rotated ``(x1, x3)`` part
is orthogonal to ``n_D`` by construction, so the flow is exactly tangent there; on the static
plane (``x2 = 0``, so ``n_{D,2} = 0``) this is the paper's Eq. (11) unchanged.

Skin (ours): within a distance ``b`` of the boundary (to first order, ``(Γ - 1)/|∇Γ|``) an
inward normal part of the flow is removed, weighted from 1 at the boundary to 0 at ``b``; on
the dorsal side for the nearest primitive and the runner-up, which a motion in ``α`` can
bring in faster. On the boundary the flow is already
tangent, so this changes nothing there; it keeps a discrete-time loop (or an integrator)
from cutting into the hull where the flow turns fast, near the tangent point ``p_t``.

Inside the extended hull (``Γ < 1``) the reference is zero: the object is taken as caged
(the behaviour the paper reports in Sec. 6.4.3 for objects in a hollow of the hull).
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum

import numpy as np

from fingerflow._checks import FloatArray
from fingerflow.hull import HandHull
from fingerflow.kernel import flow_batch, flow_tuple
from fingerflow.transition import ETA_FORMS

S1_CONTINUITY = ("blend", "virtual_ellipse")
INSIDE_LAWS = ("stop", "slide")


class Region(IntEnum):
    """Where the object is, and so which law gives its flow."""

    CONE = 0  #: ``R_0`` (with ``D_a``): the linear flow, Eq. (3)/(9)
    PALMAR = 1  #: ``R_1``: the semi-tangent flow on the dynamic plane, Eq. (5)/(16)
    DORSAL = 2  #: ``D_2``: the static-plane flow, Eq. (11)
    INSIDE = 3  #: inside the extended hull: zero, or the boundary's slide (``inside="slide"``)


@dataclass(frozen=True)
class FlowParams:
    """Parameters of the translational flow (Table D.9's values in
    ``fingerflow/data/finger_flow.yaml``, the one source of the defaults).

    Attributes:
        a1, a3: ``A = diag(a1, a1, a3)`` [1/s] (Eq. (10)), ``a1 ≥ a3 > 0`` (Eq. (4)).
        attractor_height: ``x3*`` [m]; the attractor is ``x* = (0, 0, x3*)``.
        sigma1, gamma0: ``σ_1``, ``Γ_0`` of Eq. (B.14).
        eta_form: ``"renormalised"`` (η = 1 on the boundary) or ``"paper"``.
        s1_continuity: how the flow is made continuous across ``s_1``: ``"blend"`` (ours, the
            rotation blended to zero at ``s_1`` by ``β``) or ``"virtual_ellipse"`` (the paper's
            App. B.3, on the fingertip only; tangent to the fingertip only if ``a_1 = a_3``).
        s1_blend: ``κ`` of the blend ``β`` at ``s_1``.
        barrier: width [m] of the skin outside the hull where an inward part of the flow is
            removed (ours).
        inside: the flow where the object's centre is inside the extended hull (``Γ < 1``,
            reached only through lag, noise or a push): ``"stop"`` (the paper: zero, so the
            reach halts there, Sec. 6.4.3) or ``"slide"`` (ours: the law of the boundary
            continued inside with its inward part removed, so the object slides along the
            hull toward the opening instead of stalling).
    """

    # no defaults here: the one source of every default is fingerflow/data/finger_flow.yaml
    # (FingerFlowParams.default().flow)
    a1: float
    a3: float
    attractor_height: float
    sigma1: float
    gamma0: float
    eta_form: str
    s1_continuity: str
    s1_blend: float
    barrier: float
    inside: str

    @property
    def gain(self) -> FloatArray:
        """``diag(A) = (a1, a1, a3)`` [1/s] of Eq. (10): the translation's rates."""
        return np.array([self.a1, self.a1, self.a3])

    def __post_init__(self) -> None:
        if not self.a1 >= self.a3 > 0.0:
            raise ValueError(f"gain: need a1 >= a3 > 0 (Eq. (4)), got a1={self.a1!r}, a3={self.a3!r}")
        for name in ("sigma1", "gamma0", "s1_blend", "barrier"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value >= 0.0) or (name == "sigma1" and value == 0.0):
                raise ValueError(f"{name}: must be finite and {'> 0' if name == 'sigma1' else '>= 0'}, got {value!r}")
        if self.eta_form not in ETA_FORMS:
            raise ValueError(f"eta_form: must be one of {list(ETA_FORMS)}, got {self.eta_form!r}")
        if self.s1_continuity not in S1_CONTINUITY:
            raise ValueError(f"s1_continuity: must be one of {list(S1_CONTINUITY)}, got {self.s1_continuity!r}")
        if self.inside not in INSIDE_LAWS:
            raise ValueError(f"inside: must be one of {list(INSIDE_LAWS)}, got {self.inside!r}")


@dataclass(frozen=True)
class FlowField:
    """The flow at N points and why: ``velocity`` (N, 3) [m/s] in ``{H}`` and diagnostics
    ``region`` (N,) :class:`Region`, ``gamma`` ``Γ``, ``eta`` ``η``, ``angle`` ``γ`` [rad]."""

    velocity: FloatArray
    region: np.ndarray
    gamma: FloatArray
    eta: FloatArray
    angle: FloatArray


def semi_tangent_flow(hull: HandHull, points: FloatArray, p: FlowParams) -> FlowField:
    """``f_t(x)`` of Eq. (18) at the rows of ``points`` (N, 3) [m], for a posed ``hull``:
    :func:`fingerflow.kernel.point_flow` at every point, in parallel."""
    rows = np.ascontiguousarray(points, dtype=np.float64)
    velocity, values, region = flow_batch(hull.posed, rows, flow_tuple(p))
    return FlowField(velocity=velocity, region=region, gamma=values[:, 0], eta=values[:, 1], angle=values[:, 2])
