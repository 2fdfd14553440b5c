"""Finger Flow: reactive reach-while-grasp for an arm with a multi-fingered hand.

The method of Wang et al. (DLR), on numpy and one compiler (numba), for embedding in any robot
stack::

    from fingerflow import FingerFlow
    ff = FingerFlow.default()
    out = ff.step(object_position, object_rotation, q_fingers)
    out.hand_twist, out.finger_targets
"""

from fingerflow._yaml import ConfigError
from fingerflow.controller import FingerFlow, StepResult
from fingerflow.flow import FlowParams, Region
from fingerflow.hull import HandHull
from fingerflow.hull_params import HullParams, Knot
from fingerflow.params import FingerFlowParams

__all__ = [
    "ConfigError",
    "FingerFlow",
    "FingerFlowParams",
    "FlowParams",
    "HandHull",
    "HullParams",
    "Knot",
    "Region",
    "StepResult",
]
