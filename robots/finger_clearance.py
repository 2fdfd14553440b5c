"""The hand's real fingers against the object: the closing rule's geometry.

The closing rule (:mod:`fingerflow.closing`) asks that the closing fingers not touch the
object before it is caged. The method sees the fingers through its hull; this module gives
the robot's own collision geometry (the primitives of every link below the palm, the palm
itself left out: the object rests on it in the grasp) at a finger configuration, posed in ``{H}`` with
the arm at home, and the object as the capsule of radius ``r_o`` about the segment
``c + s a``, ``|s| ≤ L`` (a cylinder of height ``h`` has ``L = h/2 - r_o``; ``L = 0`` is the
paper's sphere). The clearance is

    d = min_i min_s φ_i(c + s a) - r_o    [m],

``φ_i`` the signed distance to primitive ``i`` (negative inside), over axis points at most
``r_o / 8`` apart: ``d < 0`` where a finger overlaps the object.
"""

from __future__ import annotations

from fingerflow.robots.coverage import Primitive, hand_primitives
from fingerflow.robots.pinocchio_model import PinocchioRobot
from fingerflow.robots.spec import RobotSpec

from fingerflow._checks import FloatArray
from fingerflow.cage import axis_points


class FingerClearance:
    """``(centre, axis, q_fingers) -> d`` [m] for one robot and one object (a
    :data:`fingerflow.kinematic.FingerClearance`)."""

    def __init__(self, spec: RobotSpec, object_radius: float, half_length: float = 0.0) -> None:
        if not object_radius > 0.0 or not half_length >= 0.0:
            raise ValueError(
                f"object_radius must be > 0 and half_length >= 0 [m], got {object_radius!r}, {half_length!r}"
            )
        self.spec = spec
        self.robot = PinocchioRobot(spec)
        self.radius = float(object_radius)
        self.half_length = float(half_length)

    def fingers(self, q_fingers: FloatArray) -> list[Primitive]:
        """The fingers' collision primitives at ``q_fingers`` [rad] in ``{H}`` (the palm's left out)."""
        q = self.spec.home()
        q[len(self.spec.arm_joints) :] = q_fingers
        return [prim for prim in hand_primitives(self.robot, q) if prim.link != self.spec.palm_link]

    def __call__(self, centre: FloatArray, axis: FloatArray, q_fingers: FloatArray) -> float:
        points = axis_points(centre, axis, self.half_length, self.radius / 8.0)
        return min(float(prim.signed_distance(points).min()) for prim in self.fingers(q_fingers)) - self.radius
