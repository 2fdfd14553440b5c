"""The hull's generatrix on a half-plane: a planar kinematic tree of primitive shapes.

On the half-plane at angle ``α`` the planar coordinates are ``z = (z1, z2)`` with ``z1``
the distance from the hand axis and ``z2 = x3`` (Eq. (14)). The tree (App. A.3, Fig. A.32)
is a palm segment from ``(0, h)`` to the static point ``p_0 = (r_p, h)``, then three links
at the estimated joint angles ``q̂_j`` (Eq. (A.10)):

    p_j = p_0 + Σ_{i≤j} a_i [cos θ_i, sin θ_i],   θ_i = Σ_{k≤i} q̂_k,
    a_1 = l̂_1, a_2 = l̂_2, a_3 = ½(m + 1) l̂_3                        (A.12)

thickened to the half-width ``w = ½ m l_{w,0}`` (Eq. (A.13)-(A.14)), with a sector (disc) at
each joint and the fingertip ellipse of Eq. (A.15), semi-axes ``½ m l̂_3`` and ``w``, centred at
``p_{c,3} = ½ (p_2 + p_3)`` (A.11). The solid is the union of eight primitives:

    palm slab, disc p_0, link-1 slab, disc p_1, link-2 slab, disc p_2,
    link-3 slab (p_2 to p_{c,3}), tip ellipse (beyond p_{c,3})

Every function here is vectorised: one profile per row.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum

import numpy as np

from fingerflow._checks import FloatArray
from fingerflow.hull_params import HullParams


class Feature(IntEnum):
    """The primitive nearest to a point, by the metric Γ (diagnostics and tests)."""

    PALM = 0
    JOINT_0 = 1
    LINK_1 = 2
    JOINT_1 = 3
    LINK_2 = 4
    JOINT_2 = 5
    LINK_3 = 6
    TIP = 7


def knot_joints(params: HullParams, q_fingers: FloatArray) -> FloatArray:
    """Estimated joints at each knot, ``q̂^k = q[joints] + offsets`` (K, 3), bounded to
    ``[q_min, q_max]`` (App. A.2; the offsets are ours, zero for the paper's hand)."""
    values = np.full((len(params.knots), 3), params.joint_min)
    for k, knot in enumerate(params.knots):
        if knot.joints is not None:
            values[k] = q_fingers[list(knot.joints)] + np.asarray(knot.offsets)
    bounded: FloatArray = np.clip(values, params.joint_min, params.joint_max)
    return bounded


@dataclass(frozen=True)
class Profile:
    """Posed planar trees, one per row (all arrays (N,) unless noted).

    Attributes:
        half_width: ``w = ½ m l_{w,0}`` [m] (scalar).
        palm_radius, palm_height: ``p_0 = (palm_radius, palm_height)`` [m] (scalars).
        joints: ``q̂`` (N, 3) [rad]; lengths: ``l̂`` (N, 3) [m].
        px, py: joint positions ``p_0, p_1, p_2`` (N, 3) [m].
        ux, uy: unit directions of links 1..3 (N, 3).
        link: lengths of the link-1, link-2 and link-3 slabs (N, 3) [m].
        tip_x, tip_y: centre ``p_{c,3}`` of the tip ellipse [m]; tip_a: its semi-axis along
            link 3, ``½ m l̂_3`` [m] (the other semi-axis is ``w``).
    """

    half_width: float
    palm_radius: float
    palm_height: float
    joints: FloatArray
    lengths: FloatArray
    px: FloatArray
    py: FloatArray
    ux: FloatArray
    uy: FloatArray
    link: FloatArray
    tip_x: FloatArray
    tip_y: FloatArray
    tip_a: FloatArray


def inflation_factor(params: HullParams, object_radius: float) -> float:
    """``m`` of Eq. (A.13), generalised: ``m = (l_{w,0} + 2 κ r_o) / l_{w,0}`` (κ = ½ is the paper's)."""
    return (params.thickness + 2.0 * params.inflation * object_radius) / params.thickness


def build_profile(params: HullParams, m: float, joints: FloatArray, lengths: FloatArray) -> Profile:
    """Forward kinematics of the planar tree, Eq. (A.10)-(A.15), for (N, 3) joints and lengths."""
    theta = np.cumsum(joints, axis=1)
    ux, uy = np.cos(theta), np.sin(theta)
    a = lengths.copy()
    a[:, 2] *= 0.5 * (m + 1.0)
    px = np.empty_like(a)
    py = np.empty_like(a)
    px[:, 0] = params.palm_radius
    py[:, 0] = params.palm_height
    px[:, 1] = px[:, 0] + a[:, 0] * ux[:, 0]
    py[:, 1] = py[:, 0] + a[:, 0] * uy[:, 0]
    px[:, 2] = px[:, 1] + a[:, 1] * ux[:, 1]
    py[:, 2] = py[:, 1] + a[:, 1] * uy[:, 1]
    link = np.stack([a[:, 0], a[:, 1], 0.5 * a[:, 2]], axis=1)
    return Profile(
        half_width=0.5 * m * params.thickness,
        palm_radius=params.palm_radius,
        palm_height=params.palm_height,
        joints=joints,
        lengths=lengths,
        px=px,
        py=py,
        ux=ux,
        uy=uy,
        link=link,
        tip_x=px[:, 2] + link[:, 2] * ux[:, 2],
        tip_y=py[:, 2] + link[:, 2] * uy[:, 2],
        tip_a=0.5 * m * lengths[:, 2],
    )
