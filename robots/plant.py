"""The MuJoCo plant: a robot (and its scene) that takes the stack's references and reports
its encoders, finger torques and frame poses.

One :meth:`Plant.step` applies the arm's joint-velocity reference ``q̇_{a,r}`` (Eq. (22)) to
the integrated-velocity servos and the finger targets ``q_{f,r}`` (Eq. (32)) to the finger
position servos, then advances the physics by one timestep. A finger servo's reference moves
toward its target at most at the joint's URDF velocity limit, so a step of the target (the
tracker's 30 Hz steps reach ``q_{f,r}`` through Eq. (33)) is a ramp, as a real hand's joint
controller makes it; a bare position servo on these light phalanges flicked them at 10-30
times the limit and struck the object. The arm's integrated reference is
kept within ``MAX_REFERENCE_LEAD`` of the joint (anti-windup): an arm blocked by a collision
pushes with a bounded force instead of winding its reference up to the joint limit.

The robot's ``plant.arm_tracking: exact`` makes the active arm joints follow the velocity
reference exactly (a kinematic arm: position and velocity set every timestep, within the
position limits). With ``plant.mount: floating`` the hand alone is in the plant, on a free
joint: :meth:`Plant.step_hand` moves it along a body twist exactly, and the configuration
is the fingers'.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pinocchio as pin
from fingerflow.robots import plant_kernel
from fingerflow.robots.mujoco_model import HAND_TARGET, build_model
from fingerflow.robots.scene import Scene
from fingerflow.robots.spec import RobotSpec
from fingerflow.robots.urdf import velocity_limits

from fingerflow._checks import FloatArray, as_array, ready

MAX_REFERENCE_LEAD = 0.05  # [rad] the arm servos' integrated reference stays this close to q
# [kg m²] added to an exactly tracking arm's joints (plant.arm_tracking: exact): a contact's
# 100 N m changes their velocity by 1e-6 rad/s in a 1 ms step (~1.6e-7 rad/s measured with a
# grasped object, tests/robots/test_mount.py); 1e9 (a ratio of 1e15 to a phalanx's inertia)
# left MuJoCo's contact solver inaccurate (95 of the ladder's 100 exact trials then collided)
EXACT_ARMATURE = 1e5
MAX_HAND_LEAD = (0.01, 0.1)  # [m, rad] the floating hand's target stays this close to the palm

# Which constraint types are contacts, as a lookup table by type (np.isin cost ~140 µs a tick)
_IS_CONTACT = np.zeros(max(int(t) for t in mujoco.mjtConstraint.__members__.values()) + 1, dtype=bool)
_IS_CONTACT[
    [
        int(mujoco.mjtConstraint.mjCNSTR_CONTACT_FRICTIONLESS),
        int(mujoco.mjtConstraint.mjCNSTR_CONTACT_PYRAMIDAL),
        int(mujoco.mjtConstraint.mjCNSTR_CONTACT_ELLIPTIC),
    ]
] = True


class Plant:
    """A robot in MuJoCo. Configurations are full (stack order, ``robots.spec``)."""

    def __init__(self, robot: RobotSpec, scene: Scene | None = None) -> None:
        self.robot = robot
        self.scene = scene or Scene()
        self.model, self.index = build_model(robot, self.scene)
        self.data = mujoco.MjData(self.model)
        self.floating = robot.plant.mount == "floating"
        self._exact = robot.plant.arm_tracking == "exact" and not self.floating
        self._n_active = 0 if self.floating else len(robot.arm_active)
        self._n_arm = 0 if self.floating else len(robot.arm_joints)
        self._arm_dofs = self.index.dof[: self._n_arm]
        if self._exact:  # a kinematic arm: no force moves its joints within a step (_step_exact)
            self.model.dof_armature[self._arm_dofs] += EXACT_ARMATURE
        self._velocity_limit = np.array(
            [
                self.model.actuator_ctrlrange[a, 1] if self.model.actuator_ctrllimited[a] else np.inf
                for a in self.index.arm_actuators[: self._n_active]
            ]
        )
        limits = velocity_limits(str(robot.urdf))
        # the finger servos' references move toward their targets no faster than the URDF's
        # velocity limits (a step of the target is a ramp, as a joint controller's would be)
        speed = np.array([limits.get(name, np.inf) for name in robot.finger_joints])
        self._finger_step = speed * self.model.opt.timestep  # [rad] a reference's largest move per timestep
        self._arm_act = self.model.actuator_actadr[self.index.arm_actuators]  # the servos' activations
        self._active_actuators = np.asarray(self.index.arm_actuators[: self._n_active])
        self._locked_actuators = np.asarray(self.index.arm_actuators[self._n_active :])
        self._arm_qpos = self.index.qpos[: self._n_arm]
        active = self.model.dof_jntid[self._arm_dofs[: self._n_active]]
        self._active_range = self.model.jnt_range[active].T.copy()  # (2, n_active) [rad]
        free = self.index.hand_free
        self._free_qpos = int(self.model.jnt_qposadr[free]) if free >= 0 else -1
        self._free_dof = int(self.model.jnt_dofadr[free]) if free >= 0 else -1
        self._target = int(self.model.body(HAND_TARGET).mocapid[0]) if free >= 0 else -1
        self._hand_pose: FloatArray = np.eye(4)  # the floating hand's commanded pose of {H} in the world
        self._body_in_hand: FloatArray = np.eye(4)  # the floating body's frame in {H} (constant)
        # the robot's bodies: everything below the world that is not the scene's
        scene_bodies = {"table", "bottle", "holder"}
        self._is_robot = np.array(
            [
                b > 0 and self.model.body(self.model.body_rootid[b]).name not in scene_bodies
                for b in range(self.model.nbody)
            ]
        )
        self._bodies: dict[str, int] = {}
        self._free_dofs: dict[str, int] = {}
        self._is_hand = np.zeros(self.model.nbody, dtype=bool)
        self._is_hand[list(self.index.hand_bodies)] = True
        self._body_names = [self.model.body(i).name for i in range(self.model.nbody)]
        self.reset(robot.home(), np.eye(4) if self.floating else None)

    def is_robot_body(self, body: int) -> bool:
        """Whether body ``body`` (an id) is the robot's, not the scene's."""
        return bool(self._is_robot[body])

    @property
    def time(self) -> float:
        return float(self.data.time)

    @property
    def timestep(self) -> float:
        return float(self.model.opt.timestep)

    def reset(self, q_full: FloatArray, hand_pose: FloatArray | None = None) -> None:
        """Put the robot at rest at ``q_full`` with its servos holding it there; the scene's
        bodies go back to their initial poses. A floating hand takes its fingers from
        ``q_full`` and needs ``hand_pose``, the world pose (4×4) of ``{H}``."""
        q = as_array("q_full", q_full, (len(self.robot.full_joints),))
        mujoco.mj_resetData(self.model, self.data)
        n_arm = len(self.robot.arm_joints)
        if self.floating:
            if hand_pose is None:
                raise ValueError("a floating hand's reset needs hand_pose, the world pose of {H}")
            mujoco.mj_forward(self.model, self.data)  # the hand at its free joint's zero pose
            body = self._pose(self.model.jnt_bodyid[self.index.hand_free])
            self._body_in_hand = np.asarray(np.linalg.solve(self.frame_pose("hand"), body), dtype=np.float64)
            self._hand_pose = as_array("hand_pose", hand_pose, (4, 4)).copy()
            self._place_hand()
        self.data.qpos[self.index.qpos] = q[n_arm - self._n_arm :]
        self.data.act[self._arm_act] = q[: self._n_arm]
        self.data.ctrl[self.index.finger_actuators] = q[n_arm:]
        self._finger_target = q[n_arm:].copy()
        mujoco.mj_forward(self.model, self.data)

    def q(self) -> FloatArray:
        """Joint encoders [rad]: the full configuration (the fingers' alone for a floating hand)."""
        out: FloatArray = self.data.qpos[self.index.qpos].copy()
        return out

    def q_fingers(self) -> FloatArray:
        """Finger joint encoders [rad]."""
        out: FloatArray = self.data.qpos[self.index.qpos[self._n_arm :]].copy()
        return out

    def _target_pose(self) -> FloatArray:
        """The world pose (4×4) of the floating palm's body frame where the command puts it."""
        body: FloatArray = self._hand_pose @ self._body_in_hand
        return body

    def _set_target(self) -> None:
        body = self._target_pose()
        quat = np.empty(4)
        mujoco.mju_mat2Quat(quat, body[:3, :3].ravel())
        self.data.mocap_pos[self._target] = body[:3, 3]
        self.data.mocap_quat[self._target] = quat

    def _place_hand(self) -> None:
        """Put the palm at rest on its target (a reset)."""
        self._set_target()
        a, d = self._free_qpos, self._free_dof
        self.data.qpos[a : a + 3] = self.data.mocap_pos[self._target]
        self.data.qpos[a + 3 : a + 7] = self.data.mocap_quat[self._target]
        self.data.qvel[d : d + 6] = 0.0

    def step_hand(self, hand_twist: FloatArray, finger_targets: FloatArray, steps: int = 1) -> None:
        """Move a floating hand along the body twist ``[v; ω]`` of ``{H}`` [m/s, rad/s] with
        ``q_{f,r}`` [rad] on the finger servos: the commanded pose, integrated on SE(3) every
        timestep, is the target of the palm's stiff weld. The target never leads the palm by
        more than ``MAX_HAND_LEAD`` (m, rad): a hand held up by a contact stops there, as an
        arm's servo would, instead of winding its weld up into a crushing force."""
        if not self.floating:
            raise ValueError(f"step_hand needs plant.mount: floating; robot {self.robot.name!r} is on its arm")
        twist = as_array("hand_twist", hand_twist, (6,))
        self._finger_target[:] = as_array("finger_targets", finger_targets, (len(self.robot.finger_joints),))
        motion = pin.exp6(pin.Motion(twist * self.timestep)).homogeneous  # body twist increment
        for _ in range(steps):
            self._ramp_fingers()
            self._hand_pose = self._hand_pose @ motion
            actual = self.frame_pose("hand")
            lead = pin.log6(np.linalg.solve(actual, self._hand_pose)).vector  # [v; ω] of the lead
            linear, angular = float(np.linalg.norm(lead[:3])), float(np.linalg.norm(lead[3:]))
            scale = min(1.0, MAX_HAND_LEAD[0] / max(linear, 1e-300), MAX_HAND_LEAD[1] / max(angular, 1e-300))
            if scale < 1.0:
                self._hand_pose = actual @ pin.exp6(pin.Motion(lead * scale)).homogeneous
            self._set_target()
            self.physics()

    def step(self, arm_velocity: FloatArray, finger_targets: FloatArray, steps: int = 1) -> None:
        """Apply ``q̇_{a,r}`` (active arm joints) [rad/s] and ``q_{f,r}`` [rad] for ``steps``
        timesteps. The locked arm joints get a zero velocity reference."""
        if self.floating:
            raise ValueError(f"robot {self.robot.name!r} is a floating hand: move it with step_hand")
        v, f = arm_velocity, finger_targets
        n_fingers = len(self.index.finger_actuators)
        if not (ready(v, (self._n_active,)) and ready(f, (n_fingers,))):
            v = as_array("arm_velocity", v, (self._n_active,))
            f = as_array("finger_targets", f, (n_fingers,))
        ctrl = self.data.ctrl
        v = np.minimum(np.maximum(v, -self._velocity_limit), self._velocity_limit)
        ctrl[self._locked_actuators] = 0.0
        ctrl[self._active_actuators] = v
        self._finger_target[:] = f
        if self._exact:
            self._step_exact(v, steps)
        else:
            for _ in range(steps):
                self._ramp_fingers()
                self.physics()
        # anti-windup: a blocked arm (a collision) must not integrate its reference away
        plant_kernel.clamp_references(self.data.act, self._arm_act, self.data.qpos, self._arm_qpos, MAX_REFERENCE_LEAD)

    def _ramp_fingers(self) -> None:
        """One timestep of the finger servos' references toward ``_finger_target`` [rad], each
        at most its joint's velocity limit [rad/s] times the timestep."""
        plant_kernel.ramp_references(
            self.data.ctrl, self.index.finger_actuators, self._finger_target, self._finger_step
        )

    def physics(self, steps: int = 1) -> None:
        """``steps`` timesteps of MuJoCo under the controls as they are (``mj_step``)."""
        mujoco.mj_step(self.model, self.data, nstep=steps)

    def _step_exact(self, velocity: FloatArray, steps: int) -> None:
        """The active arm joints follow ``velocity`` exactly within their position limits:
        each timestep starts with the velocity that reaches the clipped target, and the arm's
        dofs carry ``EXACT_ARMATURE`` (``__init__``), so no force (the object's, a contact's,
        a damper's, a servo's) changes it within the step. The arm moves by its velocity, as
        the contacts see it: a hand whose positions were reset after each step instead (an
        earlier form) moved by jumps that friction does not see and lost 77 of 79 confirmed
        grasps in the pour on the ladder's exact rung."""
        qpos, dofs = self._arm_qpos[: self._n_active], self._arm_dofs
        low, high = self._active_range
        for _ in range(steps):
            q = self.data.qpos[qpos]
            target = np.clip(q + velocity * self.timestep, low, high)
            self.data.qvel[dofs] = 0.0
            self.data.qvel[dofs[: self._n_active]] = (target - q) / self.timestep
            self.data.act[self._arm_act] = self.data.qpos[self._arm_qpos]
            self._ramp_fingers()
            self.physics()

    def frame_pose(self, frame: str) -> FloatArray:
        """World pose (4×4) of a named frame (``hand``, ``camera``, ``<finger>_tip``)."""
        if frame not in self.index.frames:
            raise ValueError(f"frame {frame!r} is unknown; robot {self.robot.name!r} has {list(self.index.frames)}")
        return self._pose(self.index.frames[frame])

    def body_pose(self, name: str) -> FloatArray:
        """World pose (4×4) of any body (``bottle``, ...)."""
        return self._pose(self._body_id(name))

    def _body_id(self, name: str) -> int:
        body = self._bodies.get(name)
        if body is None:
            body = int(mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, name))
            if body < 0:
                raise ValueError(f"body {name!r} is not in the plant")
            self._bodies[name] = body
        return body

    def _pose(self, body: int) -> FloatArray:
        out = np.eye(4)
        out[:3, :3] = self.data.xmat[body].reshape(3, 3)
        out[:3, 3] = self.data.xpos[body]
        return out

    def _free_dof_of(self, body: str) -> int:
        dof = self._free_dofs.get(body)
        if dof is None:
            joint = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_JOINT, f"{body}_free")
            if joint < 0:
                raise ValueError(f"body {body!r} has no free joint {body}_free in the plant")
            dof = self._free_dofs[body] = int(self.model.jnt_dofadr[joint])
        return dof

    def body_velocity(self, body: str = "bottle") -> FloatArray:
        """The linear velocity [m/s] (world) of a free body's joint (its origin)."""
        d = self._free_dof_of(body)
        out: FloatArray = self.data.qvel[d : d + 3].copy()
        return out

    def push(self, velocity: FloatArray, body: str = "bottle") -> None:
        """Add ``velocity`` [m/s] (world) to a free body's linear velocity."""
        d = self._free_dof_of(body)
        self.data.qvel[d : d + 3] += as_array("velocity", velocity, (3,))

    def release(self, equality: str = "hold") -> None:
        """Switch off a named equality constraint (the holder's weld on the bottle)."""
        self.data.eq_active[self.model.equality(equality).id] = 0

    def unhook(self, tendon: str = "rope") -> None:
        """Switch off a named tendon's length limit (the rope a bottle hangs from): it then
        holds nothing."""
        self.model.tendon_limited[self.model.tendon(tendon).id] = 0

    def move_mocap(self, body: str, target: FloatArray, max_step: float) -> None:
        """Move a mocap body (the holder) toward ``target`` (world) [m] by at most
        ``max_step`` [m] per axis."""
        m = int(self.model.body(body).mocapid[0])
        if m < 0:
            raise ValueError(f"body {body!r} is not a mocap body")
        current = self.data.mocap_pos[m]
        self.data.mocap_pos[m] = current + np.clip(np.asarray(target) - current, -max_step, max_step)

    def visible_share(self, body: str, points: FloatArray, frame: str = "camera") -> float:
        """The share of ``points`` (n, 3), given in the body's frame [m], whose line of sight from
        a frame (the head camera) meets that body first (``mj_multiRay`` over every geom but the
        frame's own body's)."""
        target = self._body_id(body)
        eye = self.frame_pose(frame)[:3, 3].copy()
        pose = self._pose(target)
        n = len(points)
        directions = np.ascontiguousarray((points @ pose[:3, :3].T + pose[:3, 3] - eye).reshape(-1))
        geoms, distances = np.full(n, -1, dtype=np.int32), np.zeros(n)
        exclude = self.index.frames[frame]
        mujoco.mj_multiRay(
            self.model, self.data, eye, directions, None, 1, exclude, geoms, distances, None, n, mujoco.mjMAXVAL
        )
        hit = (distances >= 0) & (geoms >= 0)
        first = self.model.geom_bodyid[np.where(hit, geoms, 0)] == target
        return float(np.count_nonzero(hit & first)) / n

    def contact_torques(self, touching: str | None = None) -> FloatArray:
        """``τ_ext``: the generalised force on each joint (full order) [N m] of the contacts
        with the world outside the robot, ``Jᵀ f`` over those contact constraints (what the
        paper's external torque estimate sees); the robot touching itself is internal. With
        ``touching`` (a body name), only the contacts with that body count."""
        data, model = self.data, self.model
        only = -1
        if touching is not None:
            if touching not in self._bodies and mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, touching) < 0:
                return np.zeros(len(self.index.dof))  # a body not in the scene touches nothing
            only = self._body_id(touching)
        contacts = data.contact
        forces, left = plant_kernel.external_forces(
            data.efc_type, data.efc_force, data.efc_id, contacts.geom1, contacts.geom2, model.geom_bodyid,
            _IS_CONTACT, self._is_robot, only,
        )  # fmt: skip
        if not left:
            return np.zeros(len(self.index.dof))
        result = np.zeros(model.nv)
        mujoco.mj_mulJacTVec(model, data, result, forces)
        out: FloatArray = result[self.index.dof]
        return out

    def hand_touch(self, body: int) -> tuple[str, FloatArray] | None:
        """The first hand link (in contact order) touching body ``body`` (an id) and the
        contact's point in the world (3,) [m], or ``None``."""
        if self.data.ncon == 0:
            return None
        contacts = self.data.contact
        contact, other = plant_kernel.first_hand_contact(
            contacts.geom1[: self.data.ncon],
            contacts.geom2[: self.data.ncon],
            self.model.geom_bodyid,
            self._is_hand,
            body,
        )
        if contact < 0:
            return None
        point: FloatArray = contacts.pos[contact].copy()
        return self._body_names[other], point

    def finger_torques(self, touching: str | None = None) -> FloatArray:
        """``τ_ext`` of the finger joints [N m] (grasp confirmation, Sec. 6)."""
        return self.contact_torques(touching)[self._n_arm :]
