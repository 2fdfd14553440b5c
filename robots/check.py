"""``fingerflow robot check``: one model, three loaders, and the hull's coverage of the hand.

* Kinematics: for random configurations within the joint limits, Pinocchio, MuJoCo and
  yourdfpy must agree on the world pose of ``{H}``, ``{C}`` and every fingertip.
* Limits: MuJoCo's joint ranges and force limits equal Pinocchio's (both from the URDF).
* Coverage (``robots.coverage``) at the hand cage, at the power grasp and at configurations
  in between; at ``ε`` = 0, 0.25, 0.5, 0.75, 1 of Eq. (32) the coverage (at least 95 % at each:
  ``coverage_passed``), the clearance (an object of the robot's ``r_o`` at ``Γ = 1`` does not
  overlap the hand), each finger's drift off its knot's meridian plane and its joints' excess
  over the hull's joint bounds.
* The closing rule (``fingerflow.closing``): with the robot's ``Q_f``, the object is caged
  before the fingers close, hull and real fingers alike
  (``robots.finger_clearance``), from every start of the ``verify`` sweep.
* The orientation rule (Sec. 4.3.2, ``fingerflow.orientation.orientation_speed_up``): the
  robot's ``K`` turns the object at least twice as fast as ``A`` moves it.
"""

from __future__ import annotations

import logging
import warnings
from typing import Any

import mujoco
import numpy as np
import yourdfpy
from fingerflow.robots.coverage import clearance, coverage, joint_excess, knot_drift
from fingerflow.robots.finger_clearance import FingerClearance
from fingerflow.robots.mujoco_model import build_model
from fingerflow.robots.pinocchio_model import PinocchioRobot
from fingerflow.robots.spec import RobotSpec

from fingerflow._checks import FloatArray
from fingerflow.cage import STAGES
from fingerflow.closing import closing_check, closing_starts
from fingerflow.controller import FingerFlow
from fingerflow.orientation import ORIENTATION_SPEED_UP, orientation_speed_up


def rotation_angle(a: FloatArray, b: FloatArray) -> float:
    """Angle [rad] of the rotation between two rotation matrices."""
    m = a.T @ b
    sine = 0.5 * np.linalg.norm([m[2, 1] - m[1, 2], m[0, 2] - m[2, 0], m[1, 0] - m[0, 1]])
    return float(np.arctan2(sine, (np.trace(m) - 1.0) / 2.0))


def random_configurations(robot: PinocchioRobot, n: int, rng: np.random.Generator) -> FloatArray:
    """``n`` full configurations uniform within the joint limits (n, n_full)."""
    lim = robot.limits()
    return rng.uniform(lim.lower, lim.upper, (n, robot.nq_full))


class YourdfpyLoad:
    """The URDF loaded by yourdfpy, with every warning it logged or raised."""

    def __init__(self, spec: RobotSpec) -> None:
        records: list[str] = []

        class _Collect(logging.Handler):
            def emit(self, record: logging.LogRecord) -> None:
                if record.levelno >= logging.WARNING:
                    records.append(record.getMessage())

        handler = _Collect()
        logger = logging.getLogger("yourdfpy")
        logger.addHandler(handler)
        try:
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                self.urdf = yourdfpy.URDF.load(
                    str(spec.urdf), load_meshes=False, build_scene_graph=True, mesh_dir=str(spec.urdf.parent)
                )
        finally:
            logger.removeHandler(handler)
        self.warnings = records + [str(w.message) for w in caught]
        self.spec = spec

    def frame_pose(self, q_full: FloatArray, frame: str) -> FloatArray:
        cfg = dict(zip(self.spec.full_joints, q_full, strict=True))
        self.urdf.update_cfg(cfg)
        out: FloatArray = self.urdf.get_transform(self.spec.frames[frame], self.urdf.base_link)
        return out


def kinematics(spec: RobotSpec, n: int, rng: np.random.Generator) -> dict[str, Any]:
    """Largest disagreement of MuJoCo and yourdfpy with Pinocchio over ``n`` configurations."""
    pin_robot = PinocchioRobot(spec)
    model, index = build_model(spec)
    data = mujoco.MjData(model)
    urdf = YourdfpyLoad(spec)
    errors = {"mujoco_m": 0.0, "mujoco_rad": 0.0, "yourdfpy_m": 0.0, "yourdfpy_rad": 0.0}
    for q in random_configurations(pin_robot, n, rng):
        pin_robot.forward(q)
        data.qpos[index.qpos] = q
        mujoco.mj_kinematics(model, data)
        for frame, body in index.frames.items():
            ref = pin_robot.pose(frame)
            rot_mj = data.xmat[body].reshape(3, 3)
            errors["mujoco_m"] = max(errors["mujoco_m"], float(np.linalg.norm(data.xpos[body] - ref[:3, 3])))
            errors["mujoco_rad"] = max(errors["mujoco_rad"], rotation_angle(rot_mj, ref[:3, :3]))
        for frame in index.frames:
            ref = pin_robot.pose(frame)
            other = urdf.frame_pose(q, frame)
            errors["yourdfpy_m"] = max(errors["yourdfpy_m"], float(np.linalg.norm(other[:3, 3] - ref[:3, 3])))
            errors["yourdfpy_rad"] = max(errors["yourdfpy_rad"], rotation_angle(other[:3, :3], ref[:3, :3]))
    ids = [model.joint(name).id for name in spec.full_joints]
    lim = pin_robot.limits()
    range_error = float(np.max(np.abs(model.jnt_range[ids] - np.column_stack([lim.lower, lim.upper]))))
    effort_error = float(np.max(np.abs(model.jnt_actfrcrange[ids, 1] - lim.effort)))
    return {
        "configurations": n,
        "fk_max_error_m": max(errors["mujoco_m"], errors["yourdfpy_m"]),
        "fk_max_error_rad": max(errors["mujoco_rad"], errors["yourdfpy_rad"]),
        "mujoco_max_error_m": errors["mujoco_m"],
        "mujoco_max_error_rad": errors["mujoco_rad"],
        "yourdfpy_max_error_m": errors["yourdfpy_m"],
        "yourdfpy_max_error_rad": errors["yourdfpy_rad"],
        "limits_max_error": range_error,
        "effort_max_error": effort_error,
        "yourdfpy_warnings": len(urdf.warnings),
    }


COVERAGE_MIN = 0.95  # the share of the hand's surface a hull that "covers the fingers" (App. A) must cover


def hull_coverage(spec: RobotSpec, rng: np.random.Generator, between: int = 10) -> dict[str, Any]:
    """Coverage and void at the hand cage, the power grasp and ``between`` configurations
    spaced evenly between them; at the five closings of Eq. (32) (:data:`STAGES`) the coverage
    with its least covered link, the clearance with its least cleared link, each finger's drift
    off its knot's plane and its joints' excess over the hull's bounds (the arm at home).
    ``coverage_passed``: the coverage is at least :data:`COVERAGE_MIN` at every closing."""
    robot = PinocchioRobot(spec)
    cage, power = spec.finger_configuration("hand_cage"), spec.finger_configuration("power_grasp")
    n_arm = len(spec.arm_joints)

    def at(fingers: FloatArray) -> FloatArray:
        q = spec.home()
        q[n_arm:] = fingers
        return q

    c_cage = coverage(robot, at(cage), rng)
    c_power = coverage(robot, at(power), rng)
    mids = [coverage(robot, at(cage + (power - cage) * s), rng) for s in np.linspace(0, 1, between + 2)[1:-1]]
    r_o = spec.finger_flow.object_radius
    hull = spec.finger_flow.hull
    fingers = {e: cage + (power - cage) * e for e in STAGES}  # the closings of Eq. (32) (fingerflow.cage's)
    covered = {
        e: c_cage if e == 0.0 else c_power if e == 1.0 else coverage(robot, at(f), rng, volume_samples=1000)
        for e, f in fingers.items()
    }
    clear = {e: clearance(robot, at(f), rng, r_o) for e, f in fingers.items()}
    drift = {e: knot_drift(robot, at(f), rng) for e, f in fingers.items()}
    excess = {e: joint_excess(hull, f) for e, f in fingers.items()}

    def least(by_link: dict[str, float]) -> tuple[str, float]:
        return min(by_link.items(), key=lambda item: item[1])

    return {
        "coverage_cage": c_cage.coverage,
        "void_cage": c_cage.void,
        "coverage_power": c_power.coverage,
        "void_power": c_power.void,
        "coverage_between_min": min(c.coverage for c in mids),
        "coverage_between_median": float(np.median([c.coverage for c in mids])),
        "void_between_median": float(np.median([c.void for c in mids])),
        "worst_outside_cage_m": c_cage.worst_outside_m,
        "surface_points": c_cage.points,
        **{f"coverage_eps_{e:g}": c.coverage for e, c in covered.items()},
        # the link least covered at each closing and its share (where the hull leaves the hand)
        **{f"coverage_eps_{e:g}_worst_link": least(c.by_link)[0] for e, c in covered.items()},
        **{f"coverage_eps_{e:g}_worst_link_share": least(c.by_link)[1] for e, c in covered.items()},
        "coverage_passed": all(c.coverage >= COVERAGE_MIN for c in covered.values()),
        "clearance_object_radius_m": r_o,
        **{f"clearance_eps_{e:g}": c.clearance for e, c in clear.items()},
        "clearance_worst_overlap_cage_m": clear[0.0].worst_overlap_m,
        # the link least cleared at each closing and its share (where a hull's tuning starts)
        **{f"clearance_eps_{e:g}_worst_link": least(c.by_link)[0] for e, c in clear.items()},
        **{f"clearance_eps_{e:g}_worst_link_share": least(c.by_link)[1] for e, c in clear.items()},
        # each finger's distal link off its knot's meridian plane at the five closings [deg]
        **{f"knot_drift_{knot}_deg": [drift[e][knot] for e in STAGES] for knot in drift[0.0]},
        # each knot's finger joints beyond the hull's [q_min, q_max] at the five closings [rad]
        **{f"joint_excess_{knot}_rad": [excess[e][knot] for e in STAGES] for knot in excess[0.0]},
    }


def closing_rule(spec: RobotSpec, starts: int, seed: int) -> dict[str, Any]:
    """The closing rule's check with the robot's own Finger Flow parameters and its fingers
    (the object a sphere of its ``r_o``; ``fingerflow robot closing`` takes a cylinder)."""
    ff = FingerFlow(spec.finger_flow)
    fingers = FingerClearance(spec, spec.finger_flow.object_radius)
    report = closing_check(ff, closing_starts(ff, starts, seed), seed, finger_clearance=fingers)
    return {
        "closing_finger_gain": list(report.finger_gain),
        "closing_starts": report.starts,
        "closing_reached": report.reached,
        "closing_entered_before_caged": report.entered,
        "closing_touched_before_caged": report.touched,
        "closing_passed": report.passed,
    }


def orientation_rule(spec: RobotSpec) -> dict[str, Any]:
    """The orientation rule with the robot's own Finger Flow parameters: the regulator's slowest
    rate ``k_i / 2`` over the flow's fastest ``a_i`` (Sec. 4.3.2: "significantly faster")."""
    p = spec.finger_flow
    ratio = orientation_speed_up(p.stiffness, p.flow.gain)
    return {
        "orientation_stiffness": p.stiffness.tolist(),
        "orientation_speed_up": ratio,
        "orientation_passed": ratio >= ORIENTATION_SPEED_UP,
    }
