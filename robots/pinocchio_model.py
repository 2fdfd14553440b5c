"""A robot in Pinocchio: the full model, the reduced model of the controller, frames, limits.

The reduced model locks the arm joints listed in ``joints.arm_locked`` (neoDavid's two wrist
joints, paper footnote 6) at their given values; it keeps the 5 active arm joints and the
finger joints. Configurations use the stack's order (``robots.spec``), not Pinocchio's;
this module maps between them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from fingerflow.robots.spec import RobotSpec

from fingerflow._checks import FloatArray, as_array


@dataclass(frozen=True)
class Limits:
    """Joint limits in the stack's order: position [rad], velocity [rad/s], effort [N m]."""

    lower: FloatArray
    upper: FloatArray
    velocity: FloatArray
    effort: FloatArray


def load_geometry(spec: RobotSpec, model: pin.Model, kind: pin.GeometryType) -> pin.GeometryModel:
    """The robot's collision or visual geometry from its URDF (meshes found through its package
    folders)."""
    dirs = [str(p) for p in spec.package_dirs]
    if dirs:
        return pin.buildGeomFromUrdf(model, str(spec.urdf), kind, package_dirs=dirs)
    return pin.buildGeomFromUrdf(model, str(spec.urdf), kind)


class _Chain:
    """A Pinocchio model with the index of each of our joints in its ``q``."""

    def __init__(self, model: pin.Model, names: tuple[str, ...]) -> None:
        self.model = model
        self.data = model.createData()
        self.names = names
        movable = [model.names[j] for j in range(1, model.njoints)]
        unknown = [n for n in names if not model.existJointName(n)]
        if unknown:
            raise ValueError(f"joint {unknown[0]!r} is not in the URDF; its movable joints are {movable}")
        unlisted = sorted(set(movable) - set(names))
        if unlisted:
            raise ValueError(f"URDF joints {unlisted} are in no joint group of the robot")
        ids = [model.getJointId(n) for n in names]
        for name, j in zip(names, ids, strict=True):
            if model.joints[j].nq != 1 or model.joints[j].nv != 1:
                raise ValueError(f"joint {name!r} must have one degree of freedom, got nq={model.joints[j].nq}")
        self.index = np.array([model.joints[j].idx_q for j in ids])
        self.limits = Limits(
            lower=model.lowerPositionLimit[self.index].copy(),
            upper=model.upperPositionLimit[self.index].copy(),
            velocity=model.velocityLimit[self.index].copy(),
            effort=model.effortLimit[self.index].copy(),
        )

    def to_pin(self, q: FloatArray) -> FloatArray:
        out = np.zeros(self.model.nq)
        out[self.index] = q
        return out


class PinocchioRobot:
    """Pinocchio models of a robot (full and reduced) with the stack's joint order.

    Frames are named as in ``RobotSpec.frames`` (``hand``, ``camera``, ``thumb_tip``, ...)
    or by any URDF link name. Poses are 4×4 homogeneous matrices in the world frame [m].
    """

    def __init__(self, spec: RobotSpec) -> None:
        self.spec = spec
        model = pin.buildModelFromUrdf(str(spec.urdf))
        self.collision = load_geometry(spec, model, pin.GeometryType.COLLISION)
        self.full = _Chain(model, spec.full_joints)
        locked = [model.getJointId(n) for n in spec.arm_locked]
        reference = self.full.to_pin(spec.home())
        self.reduced = _Chain(pin.buildReducedModel(model, locked, reference), spec.reduced_joints)
        for key in spec.frames:
            self.frame_id(key)
        n_arm = len(spec.arm_active)
        self._reduced_in_full = np.r_[np.arange(n_arm), np.arange(len(spec.arm_joints), len(spec.full_joints))]
        # the arm alone (every finger joint locked): {H} and the frames before the fingers
        fingers = [model.getJointId(n) for n in spec.finger_joints]
        self.arm = _Chain(pin.buildReducedModel(model, fingers, reference), spec.arm_joints)
        self._arm_frames: dict[str, int] = {}
        self._body_pairs: tuple[pin.GeometryModel, pin.GeometryData] | None = None

    @property
    def nq_full(self) -> int:
        return len(self.spec.full_joints)

    @property
    def nq_reduced(self) -> int:
        return len(self.spec.reduced_joints)

    def _link(self, frame: str) -> str:
        return self.spec.frames.get(frame, frame)

    def frame_id(self, frame: str, reduced: bool = False) -> int:
        """Pinocchio frame id of a named frame or URDF link; a clear error if unknown."""
        return self._frame_in(self.reduced if reduced else self.full, frame)

    def _frame_in(self, chain: _Chain, frame: str) -> int:
        link = self._link(frame)
        if not chain.model.existFrame(link):
            raise ValueError(
                f"frame {frame!r} is unknown: not a frame of robot {self.spec.name!r} "
                f"({', '.join(self.spec.frames)}) nor a link of its URDF"
            )
        return int(chain.model.getFrameId(link))

    def joint_index(self, name: str) -> int:
        """Position of a joint in the full configuration vector."""
        if name not in self.spec.full_joints:
            raise ValueError(f"joint {name!r} is unknown; robot {self.spec.name!r} has {list(self.spec.full_joints)}")
        return self.spec.full_joints.index(name)

    def to_full(self, q_reduced: FloatArray) -> FloatArray:
        """Full configuration from a reduced one, the locked joints at their values."""
        q = as_array("q_reduced", q_reduced, (self.nq_reduced,))
        out = self.spec.home()
        out[self._reduced_in_full] = q
        out[len(self.spec.arm_active) : len(self.spec.arm_joints)] = list(self.spec.arm_locked.values())
        return out

    def to_reduced(self, q_full: FloatArray) -> FloatArray:
        q = as_array("q_full", q_full, (self.nq_full,))
        return q[self._reduced_in_full].copy()

    def limits(self, reduced: bool = False) -> Limits:
        return (self.reduced if reduced else self.full).limits

    def forward(self, q: FloatArray, reduced: bool = False) -> None:
        """Forward kinematics of every frame at ``q`` (full or reduced)."""
        chain = self.reduced if reduced else self.full
        name = "q_reduced" if reduced else "q_full"
        q = as_array(name, q, (len(chain.names),))
        pin.framesForwardKinematics(chain.model, chain.data, chain.to_pin(q))

    def pose(self, frame: str, reduced: bool = False) -> FloatArray:
        """World pose of a frame after :meth:`forward`: 4×4 homogeneous matrix."""
        chain = self.reduced if reduced else self.full
        out: FloatArray = chain.data.oMf[self.frame_id(frame, reduced)].homogeneous.copy()
        return out

    def frame_pose(self, q: FloatArray, frame: str, reduced: bool = False) -> FloatArray:
        """Forward kinematics and the world pose of one frame (4×4)."""
        self.forward(q, reduced)
        return self.pose(frame, reduced)

    def arm_frame_pose(self, q_full: FloatArray, frame: str = "hand") -> FloatArray:
        """World pose (4×4) of a frame that no finger moves (``hand``) at the full configuration
        ``q_full``, from the arm's joints alone: the kinematics of 7 joints, not of every frame."""
        fid = self._arm_frames.get(frame)
        if fid is None:
            fid = self._arm_frames[frame] = self._frame_in(self.arm, frame)
        chain = self.arm
        q = np.asarray(q_full, dtype=np.float64)[: len(chain.names)]
        pin.forwardKinematics(chain.model, chain.data, chain.to_pin(q))
        out: FloatArray = pin.updateFramePlacement(chain.model, chain.data, fid).homogeneous
        return out

    def jacobian(self, q: FloatArray, frame: str, reduced: bool = True) -> FloatArray:
        """Frame Jacobian (6, n) at ``q``: rows linear then angular velocity of the frame's
        origin in world axes (``LOCAL_WORLD_ALIGNED``), columns in the stack's joint order."""
        chain = self.reduced if reduced else self.full
        name = "q_reduced" if reduced else "q_full"
        q = as_array(name, q, (len(chain.names),))
        jac = pin.computeFrameJacobian(
            chain.model, chain.data, chain.to_pin(q), self.frame_id(frame, reduced), pin.LOCAL_WORLD_ALIGNED
        )
        out: FloatArray = jac[:, chain.index]
        return out

    def collision_placements(self, q_full: FloatArray) -> list[tuple[str, FloatArray]]:
        """(link name, 4×4 world pose) of every collision geometry at ``q_full``."""
        self.forward(q_full)
        data = self.collision.createData()
        pin.updateGeometryPlacements(self.full.model, self.full.data, self.collision, data)
        out = []
        for i, geom in enumerate(self.collision.geometryObjects):
            link = self.full.model.frames[geom.parentFrame].name
            out.append((link, data.oMg[i].homogeneous.copy()))
        return out

    def body_gap(self, q_full: FloatArray) -> float:
        """The smallest distance [m] at ``q_full`` between the geometry the joints move (arm,
        hand) and the robot's fixed body (the collision geometry on no joint: torso, head),
        negative where they overlap (coal's penetration depth); over the pairs whose distance the
        joints change (a sphere at the shoulder's centre keeps its own), ``inf`` if none."""
        if self._body_pairs is None:
            self._body_pairs = self._moving_body_pairs()
        geometry, data = self._body_pairs
        if not geometry.collisionPairs:
            return math.inf
        q = self.full.to_pin(as_array("q_full", q_full, (self.nq_full,)))
        pin.computeDistances(self.full.model, self.full.data, geometry, data, q)
        return float(min(result.min_distance for result in data.distanceResults))

    def _moving_body_pairs(self, samples: int = 8) -> tuple[pin.GeometryModel, pin.GeometryData]:
        """The (moving, fixed) collision pairs of :meth:`body_gap`: every such pair, kept where
        its distance differs over a few fixed configurations within the limits."""
        geometry = load_geometry(self.spec, self.full.model, pin.GeometryType.COLLISION)
        objects = geometry.geometryObjects
        fixed = [i for i, g in enumerate(objects) if g.parentJoint == 0]
        moving = [i for i, g in enumerate(objects) if g.parentJoint != 0]
        for a in moving:
            for b in fixed:
                geometry.addCollisionPair(pin.CollisionPair(a, b))
        data = pin.GeometryData(geometry)
        lim = self.full.limits
        lower, upper = np.maximum(lim.lower, -3.0), np.minimum(lim.upper, 3.0)
        seen = []
        for q in np.random.default_rng(0).uniform(lower, upper, (samples, len(lower))):
            pin.computeDistances(self.full.model, self.full.data, geometry, data, self.full.to_pin(q))
            seen.append([result.min_distance for result in data.distanceResults])
        pairs = list(geometry.collisionPairs)
        changing = np.ptp(np.array(seen), axis=0) > 1e-9
        geometry.removeAllCollisionPairs()
        for pair, keep in zip(pairs, changing, strict=True):
            if keep:
                geometry.addCollisionPair(pin.CollisionPair(pair.first, pair.second))
        return geometry, pin.GeometryData(geometry)
