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
from fingerflow.cone import cone_direction
from fingerflow.hull import HandHull, MeridianPoints, rows_of
from fingerflow.nearest import Nearest
from fingerflow.profile import Feature, Profile
from fingerflow.transition import ETA_FORMS, transition
from fingerflow.virtual_ellipse import virtual_ellipse_normal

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


def _barrier_weight(gamma: FloatArray, slope: FloatArray, width: float) -> FloatArray:
    """1 on and inside the boundary, falling linearly to 0 at ``width`` [m] outside it.

    The distance to the boundary is taken to first order, ``(Γ - 1)/|∇Γ|``: Γ is no distance
    (along a short fingertip it grows fast), and a skin measured in Γ would be paper-thin there.
    """
    if width <= 0.0:
        return np.where(gamma <= 1.0, 1.0, 0.0)
    distance = (gamma - 1.0) / np.maximum(slope, 1e-12)
    result: FloatArray = np.clip(1.0 - distance / width, 0.0, 1.0)
    return result


def semi_tangent_flow(hull: HandHull, points: FloatArray, p: FlowParams) -> FlowField:
    """``f_t(x)`` of Eq. (18) at the rows of ``points`` (N, 3) [m], for a posed ``hull``."""
    n = len(points)
    velocity = np.zeros((n, 3))
    angle = np.zeros(n)
    gamma = np.empty(n)
    eta = np.empty(n)
    region = np.empty(n, dtype=np.int64)
    dorsal = points[:, 2] < 0.0
    for rows, law in ((np.flatnonzero(~dorsal), _palmar), (np.flatnonzero(dorsal), _dorsal)):
        if rows.size:
            subset = points[rows]
            mer, prof, near = hull.nearest(subset)
            e = transition(near.gamma, p.sigma1, p.gamma0, p.eta_form)
            v, a, r = law(hull, subset, mer, prof, near, e, p)
            velocity[rows], angle[rows], region[rows], gamma[rows], eta[rows] = v, a, r, near.gamma, e
    return FlowField(velocity=velocity, region=region, gamma=gamma, eta=eta, angle=angle)


Law = tuple[FloatArray, FloatArray, np.ndarray]


def _palmar(
    hull: HandHull,
    points: FloatArray,
    mer: MeridianPoints,
    prof: Profile,
    near: Nearest,
    eta: FloatArray,
    p: FlowParams,
) -> Law:
    """Eq. (5)-(8), (16)-(17) on the dynamic plane, with the blend β at ``s_1`` and the skin."""
    z1 = mer.rho
    dz = mer.x3 - p.attractor_height
    fx, fy = -p.a1 * z1, -p.a3 * dz
    d1x, d1y = cone_direction(prof, p.attractor_height)
    nx, ny = near.nx, near.ny
    if p.s1_continuity == "virtual_ellipse":
        vx, vy, in_tip = virtual_ellipse_normal(prof, z1, mer.x3, p.attractor_height, d1x, d1y, p.a1, p.a3)
        tip = (near.feature == Feature.TIP) & in_tip
        nx, ny = np.where(tip, vx, nx), np.where(tip, vy, ny)
    ex, ey = -ny, nx
    gamma_0 = np.arctan2(fx * ey - fy * ex, fx * ex + fy * ey)
    along = z1 * d1x + dz * d1y
    across = d1x * dz - d1y * z1
    in_cone = across >= 0.0
    d_s = np.where(along > 0.0, np.abs(across), np.hypot(z1, dz))
    d_h = prof.half_width * np.maximum(np.sqrt(np.maximum(near.gamma, 0.0)) - 1.0, 0.0)
    denominator = d_s + p.s1_blend * d_h
    beta = np.where(denominator > 0.0, d_s / np.where(denominator > 0.0, denominator, 1.0), 1.0)
    if p.s1_continuity == "virtual_ellipse":
        beta = np.ones_like(beta)
    angle = np.where(in_cone, 0.0, eta * beta * gamma_0)
    c, s = np.cos(angle), np.sin(angle)
    vz1 = c * fx - s * fy
    vz2 = s * fx + c * fy
    inward = (
        np.minimum(vz1 * near.nx + vz2 * near.ny, 0.0) * _barrier_weight(near.gamma, near.slope, p.barrier) * ~in_cone
    )
    vz1 = vz1 - inward * near.nx
    vz2 = vz2 - inward * near.ny
    inside = (near.gamma < 1.0) & ~in_cone  # the cone is hull-free by construction
    keep = ~inside | (p.inside == "slide")
    velocity = np.stack([vz1 * np.cos(mer.alpha) * keep, vz1 * np.sin(mer.alpha) * keep, vz2 * keep], axis=1)
    region = np.where(in_cone, Region.CONE, np.where(inside, Region.INSIDE, Region.PALMAR))
    return velocity, angle, region


def _dorsal(
    hull: HandHull,
    points: FloatArray,
    mer: MeridianPoints,
    prof: Profile,
    near: Nearest,
    eta: FloatArray,
    p: FlowParams,
) -> Law:
    """Eq. (9)-(13) on the static plane ``x1 x3``, with the hull's 3-D normal off the plane."""
    n3 = hull.surface_normal(mer, prof, near)
    n3x, n3y, n3z = n3[:, 0], n3[:, 1], n3[:, 2]
    ns = np.hypot(n3x, n3z)
    flat = ns < 1e-12
    nsafe = np.where(flat, 1.0, ns)
    esx = np.where(flat, 1.0, -n3z / nsafe)
    esz = np.where(flat, 0.0, n3x / nsafe)
    gx, gz = -p.a1 * points[:, 0], -p.a3 * (mer.x3 - p.attractor_height)
    angle = eta * np.arctan2(gx * esz - gz * esx, gx * esx + gz * esz)
    c, s = np.cos(angle), np.sin(angle)
    v1 = c * gx - s * gz
    v3 = s * gx + c * gz
    v2 = -p.a1 * points[:, 1]
    weight = np.minimum(1.0, 1.0 / np.maximum(near.gamma, 1e-12)) ** 2
    normal = n3y * v2 * weight
    v1, v2, v3 = v1 - normal * n3x, v2 - normal * n3y, v3 - normal * n3z
    # the skin of the nearest primitive A
    inward = np.minimum(v1 * n3x + v2 * n3y + v3 * n3z, 0.0) * _barrier_weight(near.gamma, near.slope, p.barrier)
    v1, v2, v3 = v1 - inward * n3x, v2 - inward * n3y, v3 - inward * n3z
    # and of the runner-up B: moving in α, the object can meet a primitive that sweeps in
    # faster than the nearest (a fingertip growing between knots). The correction runs along
    # B's normal projected onto A's tangent plane, so the flow stays tangent to A.
    assert near.second is not None
    weight_b = _barrier_weight(near.second.gamma, near.second.slope, p.barrier)
    rows = np.flatnonzero(weight_b > 0.0)
    if rows.size:
        m3 = hull.surface_normal(rows_of(mer, rows), rows_of(prof, rows), rows_of(near.second, rows))
        mx, my, mz = m3[:, 0], m3[:, 1], m3[:, 2]
        ax, ay, az = n3x[rows], n3y[rows], n3z[rows]
        b1, b2, b3 = v1[rows], v2[rows], v3[rows]
        cos_ab = mx * ax + my * ay + mz * az
        room = 1.0 - cos_ab * cos_ab
        inward = np.minimum(b1 * mx + b2 * my + b3 * mz, 0.0) * weight_b[rows]
        push = np.where(room > 1e-3, inward / np.maximum(room, 1e-3), 0.0)
        v1[rows] = b1 - push * (mx - cos_ab * ax)
        v2[rows] = b2 - push * (my - cos_ab * ay)
        v3[rows] = b3 - push * (mz - cos_ab * az)
    outside = near.gamma >= 1.0
    keep = outside | (p.inside == "slide")
    velocity = np.stack([v1 * keep, v2 * keep, v3 * keep], axis=1)
    region = np.where(outside, Region.DORSAL, Region.INSIDE)
    return velocity, angle, region
