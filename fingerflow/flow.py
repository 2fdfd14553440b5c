"""The semi-tangent flow ``f_t(x)`` of Sec. 4.2-4.3 and App. B: the object's velocity field.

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
incompatible when ``a_1 > a_3``):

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

Inside the extended hull (``Γ < 1``) the reference is zero: the object is taken as caged
(the behaviour the paper reports in Sec. 6.4.3 for objects in a hollow of the hull).
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum

import numpy as np

from fingerflow._checks import FloatArray
from fingerflow.hull import HandHull
from fingerflow.profile import cone_direction
from fingerflow.transition import transition


class Region(IntEnum):
    """Where the object is, and so which law gives its flow."""

    CONE = 0  #: ``R_0`` (with ``D_a``): the linear flow, Eq. (3)/(9)
    PALMAR = 1  #: ``R_1``: the semi-tangent flow on the dynamic plane, Eq. (5)/(16)
    DORSAL = 2  #: ``D_2``: the static-plane flow, Eq. (11)
    INSIDE = 3  #: inside the extended hull: zero


@dataclass(frozen=True)
class FlowParams:
    """Parameters of the translational flow (Table D.9 defaults).

    Attributes:
        a1, a3: ``A = diag(a1, a1, a3)`` [1/s] (Eq. (10)), ``a1 ≥ a3 > 0`` (Eq. (4)).
        attractor_height: ``x3*`` [m]; the attractor is ``x* = (0, 0, x3*)``.
        sigma1, gamma0: ``σ_1``, ``Γ_0`` of Eq. (B.14).
        eta_form: ``"renormalised"`` (η = 1 on the boundary) or ``"paper"``.
        s1_blend: ``κ`` of the blend ``β`` at ``s_1``; 0 switches it off (paper's flow).
    """

    a1: float = 5.0
    a3: float = 3.0
    attractor_height: float = 0.02
    sigma1: float = 0.01
    gamma0: float = 150.0
    eta_form: str = "renormalised"
    s1_blend: float = 1.0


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
    """``f_t(x)`` of Eq. (18) at the rows of ``points`` (N, 3) [m], for a posed ``hull``."""
    mer, prof, near = hull.nearest(points)
    z1, z2 = mer.rho, mer.x3
    ca, sa = np.cos(mer.alpha), np.sin(mer.alpha)
    x1, x2 = points[:, 0], points[:, 1]
    dz = z2 - p.attractor_height
    eta = transition(near.gamma, p.sigma1, p.gamma0, p.eta_form)
    inside = near.gamma < 1.0
    dorsal = z2 < 0.0

    # palmar side, on the dynamic plane
    fx, fy = -p.a1 * z1, -p.a3 * dz
    ex, ey = -near.ny, near.nx
    gamma_0 = np.arctan2(fx * ey - fy * ex, fx * ex + fy * ey)
    d1x, d1y = cone_direction(prof, p.attractor_height)
    along = z1 * d1x + dz * d1y
    across = d1x * dz - d1y * z1
    in_cone = across >= 0.0
    d_s = np.where(along > 0.0, np.abs(across), np.hypot(z1, dz))
    d_h = prof.half_width * np.maximum(np.sqrt(np.maximum(near.gamma, 0.0)) - 1.0, 0.0)
    denominator = d_s + p.s1_blend * d_h
    beta = np.where(denominator > 0.0, d_s / np.where(denominator > 0.0, denominator, 1.0), 1.0)
    angle_p = np.where(in_cone, 0.0, eta * beta * gamma_0)
    c, s = np.cos(angle_p), np.sin(angle_p)
    vz1 = c * fx - s * fy
    vz2 = s * fx + c * fy
    palmar = np.stack([vz1 * ca, vz1 * sa, vz2], axis=1)

    # dorsal side, on the static plane x1 x3, with the hull's 3-D normal
    n3 = hull.surface_normal(mer, near)
    n3x, n3y, n3z = n3[:, 0], n3[:, 1], n3[:, 2]
    ns = np.hypot(n3x, n3z)
    flat = ns < 1e-12
    nsafe = np.where(flat, 1.0, ns)
    esx = np.where(flat, 1.0, -n3z / nsafe)
    esz = np.where(flat, 0.0, n3x / nsafe)
    gx, gz = -p.a1 * x1, -p.a3 * dz
    angle_d = eta * np.arctan2(gx * esz - gz * esx, gx * esx + gz * esz)
    c, s = np.cos(angle_d), np.sin(angle_d)
    v1 = c * gx - s * gz
    v3 = s * gx + c * gz
    v2 = -p.a1 * x2
    weight = np.minimum(1.0, 1.0 / np.maximum(near.gamma, 1e-12)) ** 2
    normal = n3y * v2 * weight
    dorsal_v = np.stack([v1 - normal * n3x, v2 - normal * n3y, v3 - normal * n3z], axis=1)

    velocity = np.where(dorsal[:, None], dorsal_v, palmar)
    velocity = np.where(inside[:, None], 0.0, velocity)
    region = np.where(dorsal, Region.DORSAL, np.where(in_cone, Region.CONE, Region.PALMAR))
    region = np.where(inside & ~(in_cone & ~dorsal), Region.INSIDE, region)
    angle = np.where(dorsal, angle_d, angle_p)
    # the cone is hull-free by construction; keep its linear flow even where Γ < 1 numerically
    velocity = np.where((in_cone & ~dorsal)[:, None], palmar, velocity)
    return FlowField(velocity=velocity, region=region, gamma=near.gamma, eta=eta, angle=angle)
