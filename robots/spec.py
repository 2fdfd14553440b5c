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

import importlib
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from fingerflow._checks import FloatArray
from fingerflow._yaml import ConfigError, Fields, load_mapping
from fingerflow.params import FINGERS, FingerFlowParams, layered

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
    """

    name: str
    urdf: Path
    finger_flow: FingerFlowParams
    hand_frame: str
    camera_frame: str
    palm_link: str
    tip_frames: dict[str, str]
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

    def home(self) -> FloatArray:
        """The full configuration at home: active arm, locked arm, fingers [rad]."""
        return np.concatenate([self.home_arm, list(self.arm_locked.values()), self.home_fingers])


def available() -> tuple[str, ...]:
    """Names of the robots under ``robots/`` (folders holding a ``robot.yaml``)."""
    return tuple(sorted(p.parent.name for p in ROBOTS_DIR.glob("*/robot.yaml")))


def load_spec(name_or_path: str | Path) -> RobotSpec:
    """Load a robot by name (``neodavid``) or by the path of its ``robot.yaml``."""
    path = Path(name_or_path)
    if path.suffix not in (".yaml", ".yml"):
        if str(name_or_path) not in available():
            raise ConfigError(f"robot {str(name_or_path)!r} is unknown; known: {', '.join(available())}")
        path = ROBOTS_DIR / str(name_or_path) / "robot.yaml"
    return spec_from_dict(load_mapping(path), path.parent)


def _names(fields: Fields, key: str) -> tuple[str, ...]:
    raw = fields.raw(key)
    if not isinstance(raw, list) or not raw or not all(isinstance(n, str) and n for n in raw):
        raise ConfigError(f"{fields.where(key)}: must be a non-empty list of names, got {raw!r}")
    if len(set(raw)) != len(raw):
        raise ConfigError(f"{fields.where(key)}: names must be unique, got {raw!r}")
    return tuple(raw)


def _name_map(fields: Fields, key: str) -> dict[str, Any]:
    raw = fields.raw(key)
    if not isinstance(raw, dict) or not raw:
        raise ConfigError(f"{fields.where(key)}: must be a non-empty mapping, got {raw!r}")
    return dict(raw)


def _optional(fields: Fields, key: str) -> float | None:
    return fields.number(key, minimum=0.0) if fields.has(key) else fields.raw(key, None)


def spec_from_dict(data: Any, base: Path) -> RobotSpec:
    """Validate a ``robot.yaml`` mapping; paths in it are relative to ``base``."""
    f = Fields(data, "robot")
    name = f.raw("name")
    if not isinstance(name, str) or not name:
        raise ConfigError(f"robot.name: must be a non-empty string, got {name!r}")
    urdf_raw = f.raw("urdf")
    package_dirs: tuple[Path, ...] = ()
    if isinstance(urdf_raw, str) and urdf_raw.endswith(".py"):
        # A URDF composed at load time from installed robot data: the module's
        # ``compose()`` writes it and returns its path and its mesh folders.
        composer = base / urdf_raw
        if not composer.is_file():
            raise ConfigError(f"robot.urdf: composer {str(composer)!r} does not exist")
        module = importlib.import_module(f"fingerflow.robots.{base.name}.{composer.stem}")
        urdf, package_dirs = module.compose()
    elif isinstance(urdf_raw, str):
        urdf = base / urdf_raw
    else:
        raise ConfigError(f"robot.urdf: must be a file name, got {urdf_raw!r}")
    if not urdf.is_file():
        raise ConfigError(f"robot.urdf: URDF file {str(urdf)!r} does not exist")
    ff_raw = f.raw("finger_flow")
    if not isinstance(ff_raw, str):
        raise ConfigError(f"robot.finger_flow: must be a file name, got {ff_raw!r}")
    finger_flow = FingerFlowParams.from_yaml(base / ff_raw)
    sequence_raw = f.raw("sequence")
    if not isinstance(sequence_raw, str) or not (base / sequence_raw).is_file():
        raise ConfigError(f"robot.sequence: must name the robot's grasp-sequence file, got {sequence_raw!r}")

    frames = Fields(f.raw("frames"), "robot.frames")
    hand_frame, camera_frame, palm_link = frames.raw("hand"), frames.raw("camera"), frames.raw("palm")
    tips = _name_map(frames, "tips")
    frames.done()

    joints = Fields(f.raw("joints"), "robot.joints")
    arm_active = _names(joints, "arm_active")
    locked_raw = joints.raw("arm_locked", {})
    locked = Fields(locked_raw, "robot.joints.arm_locked")
    arm_locked = {str(k): locked.number(k) for k in locked_raw}
    locked.done()
    fingers_f = Fields(joints.raw("fingers"), "robot.joints.fingers")
    fingers = {str(k): _names(fingers_f, k) for k in _name_map(joints, "fingers")}
    fingers_f.done()
    joints.done()
    order = [name for name in FINGERS if name in fingers]
    if list(fingers) != order:
        raise ConfigError(
            f"robot.joints.fingers: fingers must be named from {list(FINGERS)} and listed in that order "
            f"(the order of the Finger Flow parameters), got {list(fingers)}"
        )
    if set(tips) != set(fingers):
        raise ConfigError(f"robot.frames.tips: must name a tip for each finger {sorted(fingers)}, got {sorted(tips)}")
    n_fingers = sum(len(v) for v in fingers.values())
    if n_fingers != finger_flow.hull.n_finger_joints:
        raise ConfigError(
            f"robot.joints.fingers: {n_fingers} finger joints, but the hull of robot.finger_flow "
            f"expects {finger_flow.hull.n_finger_joints}"
        )
    all_names = list(arm_active) + list(arm_locked) + [n for v in fingers.values() for n in v]
    repeated = sorted({n for n in all_names if all_names.count(n) > 1})
    if repeated:
        raise ConfigError(f"robot.joints: joint names listed twice: {repeated}")

    home = Fields(f.raw("home"), "robot.home")
    home_arm = home.vector("arm", len(arm_active))
    fingers_raw = home.raw("fingers")
    if isinstance(fingers_raw, str):
        if fingers_raw not in FINGER_CONFIGURATIONS:
            raise ConfigError(
                f"robot.home.fingers: must be one of {', '.join(FINGER_CONFIGURATIONS)} or "
                f"{n_fingers} values, got {fingers_raw!r}"
            )
        home_fingers = (finger_flow.hand_cage if fingers_raw == "hand_cage" else finger_flow.power_grasp).copy()
    else:
        home_fingers = home.vector("fingers", n_fingers)
    home.done()

    plant_f = Fields(f.raw("plant"), "robot.plant")
    servos = {}
    for key in ("arm_servo", "finger_servo"):
        s = Fields(plant_f.raw(key), f"robot.plant.{key}")
        servos[key] = ServoGains(s.number("kp", minimum=0.0, exclusive=True), s.number("dampratio", minimum=0.0))
        s.done()
    pads = Fields(plant_f.raw("pads"), "robot.plant.pads")
    fr, sr, si = pads.vector("friction", 3), pads.vector("solref", 2), pads.vector("solimp", 5)
    pads.done()
    plant = PlantSettings(
        timestep=plant_f.number("timestep", minimum=1e-5, maximum=0.01),  # 100 Hz .. 100 kHz
        arm_servo=servos["arm_servo"],
        finger_servo=servos["finger_servo"],
        pads=PadContact(
            friction=(fr[0], fr[1], fr[2]), solref=(sr[0], sr[1]), solimp=(si[0], si[1], si[2], si[3], si[4])
        ),
        finger_damping=_optional(plant_f, "finger_damping"),
        finger_friction=_optional(plant_f, "finger_friction"),
    )
    plant_f.done()
    f.done()
    for key, value in (("hand", hand_frame), ("camera", camera_frame), ("palm", palm_link)):
        if not isinstance(value, str) or not value:
            raise ConfigError(f"robot.frames.{key}: must be a link name, got {value!r}")
    return RobotSpec(
        name=name,
        urdf=urdf,
        finger_flow=finger_flow,
        hand_frame=str(hand_frame),
        camera_frame=str(camera_frame),
        palm_link=str(palm_link),
        tip_frames={str(k): str(v) for k, v in tips.items()},
        arm_active=arm_active,
        arm_locked=arm_locked,
        fingers=fingers,
        home_arm=home_arm,
        home_fingers=home_fingers,
        plant=plant,
        package_dirs=package_dirs,
        folder=base,
        finger_flow_file=base / ff_raw,
        sequence_file=base / sequence_raw,
    )
