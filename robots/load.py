"""Loading a robot: ``robots/<name>/robot.yaml`` validated into a
:class:`~fingerflow.robots.spec.RobotSpec` (every error names the field), its URDF a file or
composed at load time by the robot's own module (``urdf: compose.py``)."""

from __future__ import annotations

import importlib
from pathlib import Path
from typing import Any

from fingerflow.robots.spec import (
    FINGER_CONFIGURATIONS,
    ROBOTS_DIR,
    PadContact,
    PlantSettings,
    RobotSpec,
    ServoGains,
)

from fingerflow._yaml import ConfigError, Fields, load_mapping
from fingerflow.params import FINGERS, FingerFlowParams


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
    ik_raw = f.raw("ik", None)
    if ik_raw is not None and (not isinstance(ik_raw, str) or not (base / ik_raw).is_file()):
        raise ConfigError(f"robot.ik: must name the robot's IK file (over controllers/ik.yaml), got {ik_raw!r}")

    frames = Fields(f.raw("frames"), "robot.frames")
    hand_frame, camera_frame, palm_link = frames.raw("hand"), frames.raw("camera"), frames.raw("palm")
    tips = _name_map(frames, "tips")
    body_links = _names(frames, "body") if frames.raw("body", None) is not None else ()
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
    grasp_depth = _grasp_depth(f)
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
        body_links=body_links,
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
        ik_file=None if ik_raw is None else base / ik_raw,
        grasp_depth=grasp_depth,
    )


def _grasp_depth(f: Fields) -> tuple[tuple[float, float], ...]:
    """``grasp_depth: {radius: [...], depth: [...]}`` (optional) as ``(r_o, δ)`` pairs, one
    depth per radius (the values are checked by :class:`RobotSpec`)."""
    if not f.has("grasp_depth"):
        return ()
    g = Fields(f.raw("grasp_depth"), "robot.grasp_depth")
    radii = g.vector("radius", None)
    depths = g.vector("depth", radii.size)
    g.done()
    return tuple((float(r), float(d)) for r, d in zip(radii, depths, strict=True))
