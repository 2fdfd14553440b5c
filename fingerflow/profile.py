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

The equations are computed by :func:`fingerflow.kernel.profile`, one angle at a time;
:class:`Profile` holds the result for many angles.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum

import numpy as np

from fingerflow._checks import FloatArray
from fingerflow.hull_params import HullParams
from fingerflow.kernel import posed_joints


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
    ``[q_min, q_max]`` (App. A.2; the offsets are ours, zero for the paper's hand):
    :func:`fingerflow.kernel.posed_joints`."""
    q = np.asarray(q_fingers, dtype=np.float64)
    return posed_joints(params.knot_index, params.knot_offsets, q, params.joint_min, params.joint_max)


@dataclass(frozen=True)
class Profile:
    """Posed planar trees at N angles (all arrays (N,) unless noted), with the cone's border.

    Attributes:
        half_width: ``w = ½ m l_{w,0}`` [m] (scalar).
        palm_radius, palm_height: ``p_0 = (palm_radius, palm_height)`` [m] (scalars).
        px, py: joint positions ``p_0, p_1, p_2`` (N, 3) [m].
        ux, uy: unit directions of links 1..3 (N, 3).
        link: lengths of the link-1, link-2 and link-3 slabs (N, 3) [m].
        tip_x, tip_y: centre ``p_{c,3}`` of the tip ellipse [m]; tip_a: its semi-axis along
            link 3, ``½ m l̂_3`` [m] (the other semi-axis is ``w``).
        d1x, d1y: the direction ``d_1`` of ``s_1`` from ``x*`` (App. B.2).
        ptx, pty: the tangent point ``p_t`` [m] (NaN where ``s_1`` touches nothing);
        touches: where ``s_1`` touches the hull.
    """

    half_width: float
    palm_radius: float
    palm_height: float
    px: FloatArray
    py: FloatArray
    ux: FloatArray
    uy: FloatArray
    link: FloatArray
    tip_x: FloatArray
    tip_y: FloatArray
    tip_a: FloatArray
    d1x: FloatArray
    d1y: FloatArray
    ptx: FloatArray
    pty: FloatArray
    touches: np.ndarray

    @staticmethod
    def of_rows(rows: FloatArray, half_width: float, palm_radius: float, palm_height: float) -> Profile:
        """From :func:`fingerflow.kernel.profile_batch`'s (N, 23) rows."""
        return Profile(
            half_width=half_width, palm_radius=palm_radius, palm_height=palm_height,
            px=rows[:, 0:6:2], py=rows[:, 1:6:2], ux=rows[:, 6:12:2], uy=rows[:, 7:12:2], link=rows[:, 12:15],
            tip_x=rows[:, 15], tip_y=rows[:, 16], tip_a=rows[:, 17], d1x=rows[:, 18], d1y=rows[:, 19],
            ptx=rows[:, 20], pty=rows[:, 21], touches=rows[:, 22] > 0.5,
        )  # fmt: skip


def inflation_factor(params: HullParams, object_radius: float) -> float:
    """``m`` of Eq. (A.13), generalised: ``m = (l_{w,0} + 2 κ r_o) / l_{w,0}`` (κ = ½ is the paper's)."""
    return (params.thickness + 2.0 * params.inflation * object_radius) / params.thickness
