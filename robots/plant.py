"""The MuJoCo plant: a robot (and its scene) that takes the stack's references and reports
its encoders, finger torques and frame poses.

One :meth:`Plant.step` applies the arm's joint-velocity reference ``q̇_{a,r}`` (Eq. (22)) to
the integrated-velocity servos and the finger targets ``q_{f,r}`` (Eq. (32)) to the finger
position servos, then advances the physics by one timestep. The integrated reference is
kept within ``MAX_REFERENCE_LEAD`` of the joint (anti-windup): an arm blocked by a collision
pushes with a bounded force instead of winding its reference up to the joint limit.
"""

from __future__ import annotations

import mujoco
import numpy as np
from fingerflow.robots.mujoco_model import build_model
from fingerflow.robots.scene import Scene
from fingerflow.robots.spec import RobotSpec

from fingerflow._checks import FloatArray, as_array

MAX_REFERENCE_LEAD = 0.05  # [rad] the arm servos' integrated reference stays this close to q

_CONTACT_TYPES = (
    mujoco.mjtConstraint.mjCNSTR_CONTACT_FRICTIONLESS,
    mujoco.mjtConstraint.mjCNSTR_CONTACT_PYRAMIDAL,
    mujoco.mjtConstraint.mjCNSTR_CONTACT_ELLIPTIC,
)


class Plant:
    """A robot in MuJoCo. Configurations are full (stack order, ``robots.spec``)."""

    def __init__(self, robot: RobotSpec, scene: Scene | None = None) -> None:
        self.robot = robot
        self.scene = scene or Scene()
        self.model, self.index = build_model(robot, self.scene)
        self.data = mujoco.MjData(self.model)
        self._n_active = len(robot.arm_active)
        self._n_arm = len(robot.arm_joints)
        self._arm_dofs = self.index.dof[: self._n_arm]
        self._velocity_limit = np.array(
            [
                self.model.actuator_ctrlrange[a, 1] if self.model.actuator_ctrllimited[a] else np.inf
                for a in self.index.arm_actuators[: self._n_active]
            ]
        )
        self._arm_act = self.model.actuator_actadr[self.index.arm_actuators]  # the servos' activations
        self._arm_qpos = self.index.qpos[: self._n_arm]
        # the robot's bodies: everything below the world that is not the scene's
        scene_bodies = {"table", "bottle", "holder"}
        self._is_robot = np.array(
            [
                b > 0 and self.model.body(self.model.body_rootid[b]).name not in scene_bodies
                for b in range(self.model.nbody)
            ]
        )
        self._is_hand = np.zeros(self.model.nbody, dtype=bool)
        self._is_hand[list(self.index.hand_bodies)] = True
        self.reset(robot.home())

    @property
    def time(self) -> float:
        return float(self.data.time)

    @property
    def timestep(self) -> float:
        return float(self.model.opt.timestep)

    def reset(self, q_full: FloatArray) -> None:
        """Put the robot at rest at ``q_full`` with its servos holding it there; the scene's
        bodies go back to their initial poses."""
        q = as_array("q_full", q_full, (len(self.robot.full_joints),))
        mujoco.mj_resetData(self.model, self.data)
        self.data.qpos[self.index.qpos] = q
        self.data.act[self._arm_act] = q[: self._n_arm]
        self.data.ctrl[self.index.finger_actuators] = q[self._n_arm :]
        mujoco.mj_forward(self.model, self.data)

    def q(self) -> FloatArray:
        """Joint encoders, full configuration [rad]."""
        out: FloatArray = self.data.qpos[self.index.qpos].copy()
        return out

    def qdot(self) -> FloatArray:
        out: FloatArray = self.data.qvel[self.index.dof].copy()
        return out

    def arm_reference(self) -> FloatArray:
        """The arm servos' integrated position references (active, then locked) [rad]."""
        out: FloatArray = self.data.act[self._arm_act].copy()
        return out

    def step(self, arm_velocity: FloatArray, finger_targets: FloatArray, steps: int = 1) -> None:
        """Apply ``q̇_{a,r}`` (active arm joints) [rad/s] and ``q_{f,r}`` [rad] for ``steps``
        timesteps. The locked arm joints get a zero velocity reference."""
        n_fingers = len(self.robot.finger_joints)
        v = as_array("arm_velocity", arm_velocity, (self._n_active,))
        f = as_array("finger_targets", finger_targets, (n_fingers,))
        ctrl = self.data.ctrl
        ctrl[self.index.arm_actuators] = 0.0
        ctrl[self.index.arm_actuators[: self._n_active]] = np.clip(v, -self._velocity_limit, self._velocity_limit)
        ctrl[self.index.finger_actuators] = f
        mujoco.mj_step(self.model, self.data, nstep=steps)
        # anti-windup: a blocked arm (a collision) must not integrate its reference away
        act = self._arm_act
        q = self.data.qpos[self._arm_qpos]
        self.data.act[act] = np.clip(self.data.act[act], q - MAX_REFERENCE_LEAD, q + MAX_REFERENCE_LEAD)

    def frame_pose(self, frame: str) -> FloatArray:
        """World pose (4×4) of a named frame (``hand``, ``camera``, ``<finger>_tip``)."""
        if frame not in self.index.frames:
            raise ValueError(f"frame {frame!r} is unknown; robot {self.robot.name!r} has {list(self.index.frames)}")
        return self._pose(self.index.frames[frame])

    def body_pose(self, name: str) -> FloatArray:
        """World pose (4×4) of any body (``bottle``, ...)."""
        body = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, name)
        if body < 0:
            raise ValueError(f"body {name!r} is not in the plant")
        return self._pose(body)

    def _pose(self, body: int) -> FloatArray:
        out = np.eye(4)
        out[:3, :3] = self.data.xmat[body].reshape(3, 3)
        out[:3, 3] = self.data.xpos[body]
        return out

    def sees(self, body: str, frame: str = "camera") -> bool:
        """Whether the line of sight from a frame (the head camera) to a body's centre meets
        that body first (``mj_ray`` over all geoms but the camera's own)."""
        target = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, body)
        if target < 0:
            raise ValueError(f"body {body!r} is not in the plant")
        eye = self.frame_pose(frame)[:3, 3]
        direction = self.data.xpos[target] - eye
        geom = np.array([-1], dtype=np.int32)
        distance = mujoco.mj_ray(self.model, self.data, eye, direction, None, 1, self.index.frames[frame], geom)
        return bool(distance >= 0 and int(self.model.geom_bodyid[geom[0]]) == target)

    def contact_torques(self, touching: str | None = None) -> FloatArray:
        """``τ_ext``: the generalised force on each joint (full order) [N m] of the contacts
        with the world outside the robot, ``Jᵀ f`` over those contact constraints (what the
        paper's external torque estimate sees); the robot touching itself is internal. With
        ``touching`` (a body name), only the contacts with that body count."""
        data, model = self.data, self.model
        contact = np.isin(data.efc_type, _CONTACT_TYPES)
        forces = np.where(contact, data.efc_force, 0.0)
        if contact.any():
            rows = np.flatnonzero(contact)
            ids = data.efc_id[rows]
            a, b = model.geom_bodyid[data.contact.geom1[ids]], model.geom_bodyid[data.contact.geom2[ids]]
            internal = self._is_robot[a] & self._is_robot[b]
            if touching is not None:
                only = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, touching)
                internal |= (a != only) & (b != only)
            forces[rows[internal]] = 0.0
        result = np.zeros(self.model.nv)
        if forces.size:
            mujoco.mj_mulJacTVec(self.model, self.data, result, forces)
        out: FloatArray = result[self.index.dof]
        return out

    def hand_link_touching(self, body: int) -> str | None:
        """The first hand link (in contact order) touching body ``body`` (an id), or ``None``."""
        n = self.data.ncon
        if n == 0:
            return None
        a = self.model.geom_bodyid[self.data.contact.geom1[:n]]
        b = self.model.geom_bodyid[self.data.contact.geom2[:n]]
        other = np.where(a == body, b, np.where(b == body, a, 0))  # 0, the world, is not the hand
        hits = np.flatnonzero(self._is_hand[other])
        return str(self.model.body(int(other[hits[0]])).name) if hits.size else None

    def finger_torques(self, touching: str | None = None) -> FloatArray:
        """``τ_ext`` of the finger joints [N m] (grasp confirmation, Sec. 6)."""
        return self.contact_torques(touching)[self._n_arm :]
