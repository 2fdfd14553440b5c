"""The MuJoCo model of a robot, compiled from the same URDF as the Pinocchio model.

``mujoco.MjSpec.from_file`` reads the URDF; this module then adds what a URDF cannot say:

* actuators: every arm joint gets an integrated-velocity servo (``intvelocity``: the
  activation integrates the velocity reference and a stiff PD tracks it), which is how the
  paper's impedance-controlled arm tracks ``q̇_{a,r}``; every finger joint a position
  servo. Both are force-limited by the URDF efforts (MuJoCo ``actfrcrange``);
* gravity compensation of every robot body (the arm's controller compensates gravity);
* the hand's silicone cover: soft, high-friction contacts on the palm and phalanges;
* contact exclusions: bodies joined through bodies without geometry (welded neighbours,
  finger bases) and pairs that overlap in the home configuration (adjacent finger roots);
* frames as bodies (``fusestatic`` off), so ``{H}``, ``{C}`` and the tips are bodies;
* the scene (table, bottle) of ``robots.scene``.

With ``plant.mount: floating`` the arm's bodies are removed and the palm link with its
subtree (the hand) hangs from the world on a free joint ``hand_free``; the torso, head and
camera stay where they are.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
from fingerflow.robots.scene import Scene, add_scene
from fingerflow.robots.spec import RobotSpec


@dataclass(frozen=True)
class MujocoIndex:
    """Where the robot's joints and frames live in a compiled ``MjModel`` (stack order)."""

    qpos: np.ndarray  # (n_full,) qpos address of each joint
    dof: np.ndarray  # (n_full,) dof address of each joint
    arm_actuators: np.ndarray  # (n_arm,) actuator ids, arm joints in full order
    finger_actuators: np.ndarray  # (n_fingers,)
    frames: dict[str, int]  # frame name (``hand``, ``camera``, ``thumb_tip``, ...) → body id
    hand_bodies: tuple[int, ...]  # bodies of the hand (palm and fingers)
    excluded: tuple[tuple[str, str], ...]  # body pairs whose contacts are excluded
    hand_free: int = -1  # the floating hand's free joint (``mount: floating``), else -1


def _robot_spec(robot: RobotSpec) -> mujoco.MjSpec:
    spec = mujoco.MjSpec.from_file(str(robot.urdf))
    spec.compiler.fusestatic = False
    spec.compiler.discardvisual = True
    spec.compiler.balanceinertia = True  # some public URDFs (Allegro) break A + B >= C
    spec.option.timestep = robot.plant.timestep
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    return spec


FREE_JOINT = "hand_free"
HAND_TARGET, HAND_SERVO = "hand_target", "hand_servo"
HAND_SERVO_SOLREF = (0.002, 1.0)  # [s, -]: the stiffest weld a 1 ms step resolves (2 timesteps)


def _float_hand(spec: mujoco.MjSpec, robot: RobotSpec) -> None:
    """Remove the arm and put the palm link (the hand) on a free joint under the world, held
    by a stiff weld (``hand_servo``) to a mocap target (``hand_target``) that the plant moves.

    The palm is an ordinary dynamic body: contacts see its velocity (a mocap body's they do
    not, so a hand on a mocap body drags nothing), and the weld's finite stiffness lets it
    yield to a contact that would crush it. Imposing the palm's pose and velocity every
    timestep instead left the solver moving it within the step (an object held by friction
    slid out), and drove fingers through pinned objects until the simulation diverged."""
    root = spec.joint(robot.arm_joints[0]).parent  # the arm's first moving link
    donor = _robot_spec(robot)
    spec.delete(root)
    prefix = "floating/"
    hand = spec.worldbody.add_frame().attach_body(donor.body(robot.palm_link), prefix, "")
    for element in [hand, *hand.find_all(mujoco.mjtObj.mjOBJ_BODY), *hand.find_all(mujoco.mjtObj.mjOBJ_JOINT)]:
        element.name = element.name.removeprefix(prefix)  # the only copy keeps the URDF's names
    hand.add_freejoint(name=FREE_JOINT)
    spec.worldbody.add_body(name=HAND_TARGET, mocap=True)
    servo = spec.add_equality(name=HAND_SERVO, type=mujoco.mjtEq.mjEQ_WELD, objtype=mujoco.mjtObj.mjOBJ_BODY)
    servo.name1, servo.name2 = HAND_TARGET, hand.name
    servo.data = [0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 1, 0]  # the palm's frame on the target's
    servo.solref = list(HAND_SERVO_SOLREF)


def _hand_body_names(spec: mujoco.MjSpec, robot: RobotSpec) -> set[str]:
    hand = spec.body(robot.palm_link)
    if hand is None:
        raise ValueError(f"link {robot.palm_link!r} (robot.frames.palm) is not a link of the URDF")
    names = {hand.name}
    names.update(b.name for b in hand.find_all(mujoco.mjtObj.mjOBJ_BODY))
    return names


def _geom_neighbours(spec: mujoco.MjSpec) -> list[tuple[str, str]]:
    """Pairs (body, nearest ancestor with geometry) joined through geometry-less bodies."""
    pairs = []
    for body in spec.bodies:
        if body.name == "world" or not body.geoms:
            continue
        parent = body.parent
        skipped = False
        while parent is not None and parent.name != "world" and not parent.geoms:
            parent, skipped = parent.parent, True
        if skipped and parent is not None and parent.name != "world":
            pairs.append((parent.name, body.name))
    return pairs


def _overlapping(model: mujoco.MjModel, qpos_sets: list[np.ndarray], robot_bodies: set[int]) -> set[tuple[int, int]]:
    data = mujoco.MjData(model)
    pairs: set[tuple[int, int]] = set()
    for qpos in qpos_sets:
        data.qpos[:] = qpos
        mujoco.mj_forward(model, data)
        for c in data.contact[: data.ncon]:
            b1, b2 = int(model.geom_bodyid[c.geom1]), int(model.geom_bodyid[c.geom2])
            if b1 in robot_bodies and b2 in robot_bodies and c.dist < 0:
                pairs.add((min(b1, b2), max(b1, b2)))
    return pairs


def build_model(robot: RobotSpec, scene: Scene | None = None) -> tuple[mujoco.MjModel, MujocoIndex]:
    """Compile the robot's plant (and the scene): the model and the index into it."""
    spec = _robot_spec(robot)
    floating = robot.plant.mount == "floating"
    if floating:
        _float_hand(spec, robot)
    joint_names = robot.finger_joints if floating else robot.full_joints
    for body in spec.bodies:
        if body.name != "world":
            body.gravcomp = 1.0
    hand_names = _hand_body_names(spec, robot)
    pads = robot.plant.pads
    friction = list(pads.friction)
    if scene is not None and scene.bottle is not None and scene.bottle.hand_friction is not None:
        friction[0] = scene.bottle.hand_friction  # the one object the hand touches
    for geom in spec.geoms:
        if geom.parent.name in hand_names:
            geom.friction = friction
            geom.solref = list(pads.solref)
            geom.solimp = list(pads.solimp)
            geom.condim = 4
            geom.priority = 1  # the pad's parameters win against the object's
    joints = {j.name: j for j in spec.joints}
    for name in joint_names:
        if name not in joints:
            raise ValueError(f"joint {name!r} is not in the URDF {robot.urdf}")
    for name in robot.finger_joints:
        if robot.plant.finger_damping is not None:
            joints[name].damping = [robot.plant.finger_damping, 0.0, 0.0]
        if robot.plant.finger_friction is not None:
            joints[name].frictionloss = robot.plant.finger_friction
    arm_gains, finger_gains = robot.plant.arm_servo, robot.plant.finger_servo
    for name in () if floating else robot.arm_joints:
        act = spec.add_actuator(name=f"{name}_servo", target=name, trntype=mujoco.mjtTrn.mjTRN_JOINT)
        act.set_to_intvelocity(kp=arm_gains.kp, dampratio=arm_gains.dampratio, inheritrange=True)
    for name in robot.finger_joints:
        act = spec.add_actuator(name=f"{name}_servo", target=name, trntype=mujoco.mjtTrn.mjTRN_JOINT)
        act.set_to_position(kp=finger_gains.kp, dampratio=finger_gains.dampratio, inheritrange=True)

    excluded = _geom_neighbours(spec)
    for a, b in excluded:
        spec.add_exclude(bodyname1=a, bodyname2=b)
    # Pairs in contact at home (cage and power grasp, for every object radius the robot's
    # grasp_depth names): modelling overlaps, not collisions.
    probe = spec.compile()
    qpos_sets = []
    power = robot.finger_configuration("power_grasp")
    grasps = [robot.finger_configuration("hand_cage"), power, *(robot.deepened(power, d) for _, d in robot.grasp_depth)]
    for fingers in grasps:
        q = robot.home()
        q[len(robot.arm_joints) :] = fingers
        qpos = probe.qpos0.copy()
        for name, value in zip(robot.full_joints, q, strict=True):
            if floating and name not in robot.finger_joints:
                continue
            qpos[probe.jnt_qposadr[probe.joint(name).id]] = value
        qpos_sets.append(qpos)
    robot_bodies = set(range(1, probe.nbody))
    names = []
    for b1, b2 in sorted(_overlapping(probe, qpos_sets, robot_bodies)):
        n1, n2 = probe.body(b1).name, probe.body(b2).name
        spec.add_exclude(bodyname1=n1, bodyname2=n2)
        names.append((n1, n2))
    if scene is not None:
        add_scene(spec, scene)
    model = spec.compile()
    return model, _index(model, robot, hand_names, tuple(excluded) + tuple(names))


def _index(
    model: mujoco.MjModel, robot: RobotSpec, hand_names: set[str], excluded: tuple[tuple[str, str], ...]
) -> MujocoIndex:
    floating = robot.plant.mount == "floating"
    ids = [model.joint(name).id for name in (robot.finger_joints if floating else robot.full_joints)]
    frames = {}
    for key, link in robot.frames.items():
        body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, link)
        if body < 0:
            raise ValueError(f"frame {key!r} (link {link!r}) is not a body of the MuJoCo model")
        frames[key] = body
    return MujocoIndex(
        qpos=np.array([model.jnt_qposadr[j] for j in ids]),
        dof=np.array([model.jnt_dofadr[j] for j in ids]),
        arm_actuators=np.array([model.actuator(f"{n}_servo").id for n in (() if floating else robot.arm_joints)], int),
        finger_actuators=np.array([model.actuator(f"{n}_servo").id for n in robot.finger_joints]),
        frames=frames,
        hand_bodies=tuple(sorted(model.body(n).id for n in hand_names)),
        excluded=excluded,
        hand_free=model.joint(FREE_JOINT).id if floating else -1,
    )
