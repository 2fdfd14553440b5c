"""Version 0.3.0's profile, vectorised (the oracle of tests/test_kernel.py)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fingerflow._checks import FloatArray
from fingerflow.hull_params import HullParams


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
