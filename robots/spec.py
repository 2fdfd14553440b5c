"""What the stack knows about a robot: ``robots/<name>/robot.yaml``, validated on load.

A robot is a URDF (the single source of its kinematics, dynamics and geometry), the Finger
Flow parameters of its hand (with the hull fitted to it), the frames the controller uses
(hand ``{H}``, camera ``{C}``, fingertips), named joint groups, a home configuration and
the settings of its MuJoCo plant.

Joint order, used everywhere in the stack:

* **full** configuration: every arm joint (active then locked, as listed), then the finger
  joints finger by finger in the order of ``joints.fingers``;
* **reduced** configuration: the active arm joints, then the finger joints.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from fingerflow._checks import FloatArray
from fingerflow._yaml import ConfigError, load_mapping
from fingerflow.params import FingerFlowParams, layered

ROBOTS_DIR = Path(__file__).resolve().parent
FINGER_CONFIGURATIONS = ("hand_cage", "power_grasp")
MOUNTS = ("arm", "floating")
ARM_TRACKING = ("servo", "exact")


@dataclass(frozen=True)
class ServoGains:
    """A MuJoCo servo: stiffness ``kp`` [N m/rad] and damping ratio (critical = 1)."""

    kp: float
    dampratio: float


@dataclass(frozen=True)
class PadContact:
    """Contact parameters of the hand's soft, high-friction cover (MuJoCo ``friction``,
    ``solref``, ``solimp``)."""

    friction: tuple[float, float, float]
    solref: tuple[float, float]
    solimp: tuple[float, float, float, float, float]


@dataclass(frozen=True)
class PlantSettings:
    """MuJoCo plant settings. ``finger_damping`` [N m s/rad] and ``finger_friction`` [N m],
    when given, replace the URDF's ``<dynamics>`` of the finger joints (some public URDFs
    carry values that make the fingers crawl).

    ``mount`` and ``arm_tracking`` say what carries the hand (the rungs of the ladder study,
    which remove one layer at a time on the same starts):

    * ``mount: arm`` (default): the arm of the URDF; ``floating``: the hand alone on a free
      joint whose pose and velocity follow the commanded twist exactly every timestep (the
      arm's bodies are removed; the torso, head and camera stay). Contacts see the hand's
      velocity, unlike a mocap body's, so it drags an object by friction as an arm would.
    * ``arm_tracking: servo`` (default): the arm's integrated-velocity servos track the
      velocity reference; ``exact``: the active arm joints follow it exactly (integrated
      within their position limits every timestep), locked joints hold.
    """

    timestep: float
    arm_servo: ServoGains
    finger_servo: ServoGains
    pads: PadContact
    finger_damping: float | None = None
    finger_friction: float | None = None
    mount: str = "arm"
    arm_tracking: str = "servo"

    def __post_init__(self) -> None:
        if self.mount not in MOUNTS:
            raise ConfigError(f"robot.mount: must be one of {', '.join(MOUNTS)}, got {self.mount!r}")
        if self.arm_tracking not in ARM_TRACKING:
            raise ConfigError(
                f"robot.arm_tracking: must be one of {', '.join(ARM_TRACKING)}, got {self.arm_tracking!r}"
            )


@dataclass(frozen=True)
class RobotSpec:
    """A robot as the stack sees it (see the module docstring for the joint order).

    Attributes:
        name: the robot's name (its folder under ``robots/``).
        urdf: path of the URDF file.
        finger_flow: Finger Flow parameters of this hand, hull included.
        hand_frame, camera_frame: URDF link names of ``{H}`` and ``{C}``.
        palm_link: the link that carries the palm; it and its subtree are the hand.
        tip_frames: finger name → URDF link name of its fingertip.
        body_links: URDF links of the robot's own body (torso, head) that the IK keeps the
            arm's links clear of (``controllers/body_clearance.py``); empty: none.
        arm_active: names of the active arm joints.
        arm_locked: name → value [rad] of the arm joints held fixed.
        fingers: finger name → its joint names, in the order of the finger-joint vector.
        home_arm: active arm joints at home [rad]; home_fingers: finger joints at home [rad].
        plant: MuJoCo plant settings.
        package_dirs: folders that ``package://`` mesh paths resolve against.
        folder: the robot's folder (its ``robot.yaml``); finger_flow_file: its Finger Flow file.
        unlocked: the arm joints locked in ``robot.yaml`` and made active (:meth:`with_unlocked`).
        sequence_file: the robot's grasp-sequence file (``sequence.yaml``: the pouring and
            placing postures of its active arm joints, how many finger joints confirm a grasp).
        ik_file: the robot's IK file over ``controllers/ik.yaml`` (``ik.yaml``), or ``None``.
        grasp_depth: ``(r_o, δ)`` pairs [m, rad], ``r_o`` increasing: how much deeper than
            ``finger_flow.power_grasp`` the power grasp closes on an object of radius ``r_o``
            (:meth:`power_grasp_for`; chosen by the depth rule, ``robots/grip.py``); empty: the
            power grasp is the same for every object.
    """

    name: str
    urdf: Path
    finger_flow: FingerFlowParams
    hand_frame: str
    camera_frame: str
    palm_link: str
    tip_frames: dict[str, str]
    body_links: tuple[str, ...]
    arm_active: tuple[str, ...]
    arm_locked: dict[str, float]
    fingers: dict[str, tuple[str, ...]]
    home_arm: FloatArray
    home_fingers: FloatArray
    plant: PlantSettings
    package_dirs: tuple[Path, ...] = ()
    folder: Path = ROBOTS_DIR
    finger_flow_file: Path = ROBOTS_DIR
    unlocked: tuple[str, ...] = ()
    sequence_file: Path = ROBOTS_DIR
    ik_file: Path | None = None
    grasp_depth: tuple[tuple[float, float], ...] = ()

    def __post_init__(self) -> None:
        radii = np.array([r for r, _ in self.grasp_depth], dtype=float)
        depths = np.array([d for _, d in self.grasp_depth], dtype=float)
        if self.grasp_depth and (np.any(radii <= 0.0) or np.any(np.diff(radii) <= 0.0)):
            raise ConfigError(f"robot.grasp_depth.radius: must be radii > 0 in increasing order, got {radii.tolist()}")
        if np.any(~np.isfinite(depths)) or np.any(np.abs(depths) > 1.0):
            raise ConfigError(f"robot.grasp_depth.depth: each must lie in [-1, 1] rad, got {depths.tolist()}")

    def with_unlocked(self, names: tuple[str, ...] | list[str]) -> RobotSpec:
        """This robot with some locked arm joints made active (appended to ``arm_active`` in
        the order of ``arm_locked``, starting at their locked values): neoDavid's wrist is
        fixed on the real robot (footnote 6) but free in the paper's simulation study (a 7-DoF
        arm, Sec. 6.4). The full configuration's joint order does not change."""
        for name in names:
            if name not in self.arm_locked:
                raise ConfigError(
                    f"robot.unlock: {name!r} is not a locked arm joint of {self.name}: {list(self.arm_locked)}"
                )
        moved = [n for n in self.arm_locked if n in names]
        return replace(
            self,
            arm_active=self.arm_active + tuple(moved),
            arm_locked={n: v for n, v in self.arm_locked.items() if n not in names},
            home_arm=np.concatenate([self.home_arm, [self.arm_locked[n] for n in moved]]),
            unlocked=self.unlocked + tuple(moved),
        )

    def with_plant(self, **changes: Any) -> RobotSpec:
        """This robot with some plant settings replaced (``mount``, ``arm_tracking``, ...)."""
        return replace(self, plant=replace(self.plant, **changes))

    def finger_flow_with(self, overrides: dict[str, Any]) -> FingerFlowParams:
        """This robot's Finger Flow file with some fields replaced (a scenario's, a replay's)."""
        return FingerFlowParams.from_dict(layered(load_mapping(self.finger_flow_file), overrides), base=self.folder)

    @property
    def finger_joints(self) -> tuple[str, ...]:
        return tuple(name for names in self.fingers.values() for name in names)

    def finger_mask(self, finger: str) -> np.ndarray:
        """Which entries of the finger-joint vector are ``finger``'s joints (bool, all false
        for a finger the hand does not have)."""
        names = set(self.fingers.get(finger, ()))
        return np.array([name in names for name in self.finger_joints], dtype=bool)

    @property
    def arm_joints(self) -> tuple[str, ...]:
        return self.arm_active + tuple(self.arm_locked)

    @property
    def full_joints(self) -> tuple[str, ...]:
        """Joint names in the order of the full configuration vector."""
        return self.arm_joints + self.finger_joints

    @property
    def reduced_joints(self) -> tuple[str, ...]:
        """Joint names in the order of the reduced configuration vector."""
        return self.arm_active + self.finger_joints

    @property
    def frames(self) -> dict[str, str]:
        """Every named frame: ``hand``, ``camera`` and ``<finger>_tip`` → URDF link."""
        out = {"hand": self.hand_frame, "camera": self.camera_frame}
        out.update({f"{finger}_tip": link for finger, link in self.tip_frames.items()})
        return out

    def finger_configuration(self, name: str) -> FloatArray:
        """``hand_cage`` (``q_{f,o}``) or ``power_grasp`` (``q_{f,d}``) of Table D.9 [rad]."""
        if name == "hand_cage":
            return self.finger_flow.hand_cage.copy()
        if name == "power_grasp":
            return self.finger_flow.power_grasp.copy()
        raise KeyError(f"finger configuration {name!r} is unknown; known: {', '.join(FINGER_CONFIGURATIONS)}")

    def deepened(self, grasp: FloatArray, depth: float) -> FloatArray:
        """``grasp`` with ``depth`` [rad] added to the metacarpal flexion (each finger's second
        joint) of every finger but the thumb: how the power grasp closes deeper."""
        out = np.array(grasp, dtype=float)
        for finger in self.fingers:
            if finger != "thumb":
                out[np.flatnonzero(self.finger_mask(finger))[1]] += depth
        return out

    def grasp_depth_for(self, radius: float) -> float:
        """``δ(r_o)`` [rad]: ``grasp_depth`` interpolated linearly in the radius [m], held at
        its first and last entries beyond them (0 without a table)."""
        if not self.grasp_depth:
            return 0.0
        radii, depths = zip(*self.grasp_depth, strict=True)
        return float(np.interp(radius, radii, depths))

    def power_grasp_for(self, radius: float) -> FloatArray:
        """``q_{f,d}`` for an object of radius ``radius`` [m]: ``finger_flow.power_grasp``
        deepened by :meth:`grasp_depth_for`."""
        return self.deepened(self.finger_flow.power_grasp, self.grasp_depth_for(radius))

    def home(self) -> FloatArray:
        """The full configuration at home: active arm, locked arm, fingers [rad]."""
        return np.concatenate([self.home_arm, list(self.arm_locked.values()), self.home_fingers])
