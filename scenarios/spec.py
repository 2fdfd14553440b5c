"""Scenario files: what a run simulates, validated on load; every error names the field.

    kind: roly_poly             # tabletop | swinging_bottle | handover | roly_poly
    robot: neodavid             # or {name: neodavid, unlock: [wrist_1, wrist_2]}: a 7-DoF arm;
                                # mount: arm | floating, arm_tracking: servo | exact (the ladder)
    trials: 50
    seed: 0
    duration: 8.0               # [s] of simulated time per trial
    output: results/roly_poly   # relative to the working directory
    controller:
      kind: ff                  # ff | pbvs | open_loop_ff
      rate_hz: 1000
      ik: {solver: daqp}        # any field of controllers/ik.yaml or the robot's ik.yaml
      finger_flow: {}           # any Finger Flow field over the robot's (the paper's by default)
      object_velocity: false    # true: feed the tracked object's velocity forward (χ_o of Eq. (21))
    object: {radius: 0.025, height: 0.3, mass: 0.5, friction: 0.8, com_offset: 0.0, round_base: false}
                                # hand_friction: against the hand's pads (default: the pads')
    tracker: {rate_hz: 30}      # any field of the tracker model
    sequence: {}                # any field of controllers/sequence.yaml or the robot's sequence.yaml
    torque_source: external     # external: every contact outside the robot (the paper's
                                # estimate); object: only the object's (ideal sensing)
    setup: {...}                # the kind's own parameters (its task's setup_defaults, scenarios/tasks/)

Everything but ``kind`` has a default; ``setup`` takes only its kind's fields.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from fingerflow.controllers.params import CONTROL_RATE_HZ, IKParams, SequenceParams
from fingerflow.robots.load import available, load_spec
from fingerflow.robots.scene import GraspObject
from fingerflow.robots.spec import ARM_TRACKING, MOUNTS, RobotSpec
from fingerflow.scenarios.task import COMMON_SETUP, SETUP_MAXIMA, TASKS, task_for
from fingerflow.scenarios.tracker import TrackerParams

from fingerflow._yaml import ConfigError, Fields, load_mapping
from fingerflow.cage import cylinder_half_length
from fingerflow.params import FingerFlowParams

HERE = Path(__file__).resolve().parent
KINDS = ("tabletop", "swinging_bottle", "handover", "roly_poly")  # the shipped kinds, in the paper's order
SHIPPED = {kind: HERE / f"{kind}.yaml" for kind in KINDS}  # one scenario file per shipped kind
CONTROLLERS = ("ff", "pbvs", "open_loop_ff")
# What a run may ask for: a mistyped count must not exhaust memory or never end (the paper's
# largest study has 294 trials, its longest trial lasts seconds).
MAX_TRIALS = 100_000
MAX_DURATION_S = 3600.0
MAX_SEED = 2**63 - 1
# The object's defaults unless the kind (its task's object_defaults) or the file says otherwise:
# the paper's ketchup bottle, as robots.scene.GraspObject defines it (one source).
_BOTTLE = GraspObject()
OBJECT = {key: getattr(_BOTTLE, key) for key in ("radius", "height", "mass", "friction", "com_offset", "round_base")}


def kinds() -> tuple[str, ...]:
    """The registered scenario kinds (``scenarios/tasks/`` and any registered since)."""
    task_for("tabletop")  # registers the shipped kinds
    return (*KINDS, *(k for k in TASKS if k not in KINDS))


@dataclass(frozen=True)
class ControllerSpec:
    """``object_velocity``: add the object's linear velocity, from the tracker's last two
    measurements, to the hand twist (``χ_o`` of Eq. (21), its translational part); the paper
    takes ``χ_o = 0`` because differencing a 30 Hz pose is too noisy (Sec. 4.3.2)."""

    kind: str
    rate_hz: float
    ik: IKParams
    finger_flow: FingerFlowParams
    object_velocity: bool = False


@dataclass(frozen=True)
class Scenario:
    """A validated scenario file (see the module docstring)."""

    name: str
    kind: str
    robot: RobotSpec
    trials: int
    seed: int
    duration: float
    output: Path
    controller: ControllerSpec
    bottle: GraspObject  # the object's shape and mass (its pose is set per trial)
    tracker: TrackerParams
    sequence: SequenceParams
    setup: dict[str, Any]
    torque_source: str = "external"

    def __post_init__(self) -> None:
        for key, value, top in (("trials", self.trials, MAX_TRIALS), ("seed", self.seed, MAX_SEED)):
            if isinstance(value, bool) or not isinstance(value, int) or not (key == "seed" or value >= 1):
                raise ConfigError(f"{key}: must be a whole number >= {0 if key == 'seed' else 1}, got {value!r}")
            if not 0 <= value <= top:
                raise ConfigError(f"{key}: must be in [0, {top}], got {value!r}")
        if not 0.0 < self.duration <= MAX_DURATION_S:
            raise ConfigError(f"duration: must be in (0, {MAX_DURATION_S:g}] s, got {self.duration!r}")

    def with_trials(self, trials: int | None = None, seed: int | None = None, output: Path | None = None) -> Scenario:
        """A copy with another number of trials, seed or output folder."""
        return replace(
            self,
            trials=self.trials if trials is None else trials,
            seed=self.seed if seed is None else seed,
            output=self.output if output is None else output,
        )


def _whole(f: Fields, key: str, default: int, minimum: int, maximum: int | None = None) -> int:
    value = f.raw(key, default)
    if isinstance(value, float) and value == int(value):
        value = int(value)
    if isinstance(value, bool) or not isinstance(value, int):
        raise ConfigError(f"{f.where(key)}: must be a whole number, got {value!r}")
    if value < minimum or (maximum is not None and value > maximum):
        bound = f">= {minimum}" if maximum is None else f"in [{minimum}, {maximum}]"
        raise ConfigError(f"{f.where(key)}: must be {bound}, got {value!r}")
    return value


def _setup(kind: str, data: Any) -> dict[str, Any]:
    task = task_for(kind)
    f = Fields(data if data is not None else {}, "setup")
    out: dict[str, Any] = {}
    for key, default in {**COMMON_SETUP, **task.setup_defaults}.items():
        if isinstance(default, str):
            out[key] = f.text(key, task.choices[key], default)
        elif isinstance(default, list):
            out[key] = [float(v) for v in f.vector(key, len(default), default)]
            if key in ("start_distance", "push_interval", "initial_speed") and not 0 <= out[key][0] <= out[key][1]:
                raise ConfigError(f"setup.{key}: must be [low, high] with 0 <= low <= high, got {out[key]}")
        elif isinstance(default, int):
            out[key] = _whole(f, key, default, 1, 1000)
        else:
            out[key] = f.number(key, default, minimum=0.0, maximum=SETUP_MAXIMA.get(key))
    f.done()
    return out


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario file."""
    file = Path(path)
    return scenario_from_dict(load_mapping(file), file.parent, file.stem)


def scenario_from_dict(data: Any, base: Path, name: str = "scenario") -> Scenario:
    """A scenario from a mapping (a file's content); every error names the field."""
    f = Fields(data, "")
    kind = f.text("kind", kinds())
    robot = _robot(f.raw("robot", "neodavid"))
    bottle = _object(f.raw("object", {}), kind)
    controller = _controller(Fields(f.raw("controller", {}), "controller"), robot, bottle)
    tracker = TrackerParams.from_dict(f.raw("tracker", {}))
    sequence = SequenceParams.for_robot(robot, _mapping(f, "sequence"))
    output = Path(str(f.raw("output", f"results/{name}")))
    scenario = Scenario(
        name=name,
        kind=kind,
        robot=robot,
        trials=_whole(f, "trials", 20, 1, MAX_TRIALS),
        seed=_whole(f, "seed", 0, 0, MAX_SEED),
        duration=f.number("duration", 8.0, minimum=0.0, exclusive=True, maximum=MAX_DURATION_S),
        output=output,
        controller=controller,
        bottle=bottle,
        tracker=tracker,
        sequence=sequence,
        setup=_setup(kind, f.raw("setup", None)),
        torque_source=f.text("torque_source", ("external", "object"), "external"),
    )
    f.done()
    return scenario


def _object(raw: Any, kind: str) -> GraspObject:
    """The ``object`` mapping over the kind's defaults, over the paper's bottle."""
    o = Fields(raw, "object")
    defaults = {**OBJECT, **task_for(kind).object_defaults}
    values = {
        key: o.number(key, default, minimum=None if key == "com_offset" else 0.0, exclusive=key != "com_offset")
        for key, default in defaults.items()
        if key != "round_base"
    }
    round_base = o.flag("round_base", bool(defaults["round_base"]))
    hand_friction = (
        None if o.raw("hand_friction", None) is None else o.number("hand_friction", minimum=0.0, exclusive=True)
    )
    o.done()
    try:
        return GraspObject(
            radius=values["radius"],
            height=values["height"],
            mass=values["mass"],
            friction=values["friction"],
            com_offset=values["com_offset"],
            round_base=round_base,
            hand_friction=hand_friction,
        )
    except ValueError as error:
        raise ConfigError(f"object: {error}") from error


def _controller(c: Fields, robot: RobotSpec, bottle: GraspObject) -> ControllerSpec:
    """The ``controller`` mapping: its kind, rate (dividing the plant's), IK and Finger Flow
    (over the robot's own file, itself over the paper's values; ``r_o`` is the object's radius
    and ``L`` its axis' half-length as a capsule, Assumption 1: the tracker knows the object,
    unless the file says otherwise; ``q_{f,d}`` is the robot's power grasp for ``r_o``,
    :meth:`RobotSpec.power_grasp_for`, unless the file gives one)."""
    ik = IKParams.for_robot(robot, _mapping(c, "ik"), "controller.ik")  # over the robot's and controllers/ik.yaml
    given = _mapping(c, "finger_flow")
    radius = given.get("object_radius", bottle.radius)
    half_length = cylinder_half_length(bottle.height, radius) if isinstance(radius, (int, float)) else 0.0
    overrides = {"object_radius": bottle.radius, "object_half_length": half_length, **given}
    try:
        finger_flow = robot.finger_flow_with(overrides)
    except ConfigError as error:
        raise ConfigError(f"controller.finger_flow.{error}") from error
    if "power_grasp" not in given:  # the robot's power grasp for the object the controller knows
        finger_flow = finger_flow.with_changes(power_grasp=robot.power_grasp_for(finger_flow.object_radius))
    controller = ControllerSpec(
        kind=c.text("kind", CONTROLLERS, "ff"),
        rate_hz=c.number("rate_hz", CONTROL_RATE_HZ, minimum=1.0, maximum=10000.0),
        ik=ik,
        finger_flow=finger_flow,
        object_velocity=c.flag("object_velocity", False),
    )
    c.done()
    plant_rate = 1.0 / robot.plant.timestep
    ratio = plant_rate / controller.rate_hz
    if abs(ratio - round(ratio)) > 1e-9:
        raise ConfigError(
            f"controller.rate_hz: the plant steps at {plant_rate:g} Hz, so the rate must divide it, "
            f"got {controller.rate_hz:g}"
        )
    return controller


def _robot(raw: Any) -> RobotSpec:
    """``robot: NAME`` or ``robot: {name: NAME, unlock: [JOINT, ...], mount: arm | floating,
    arm_tracking: servo | exact}`` (locked arm joints made active, see
    :meth:`RobotSpec.with_unlocked`; what carries the hand, see ``PlantSettings``)."""
    f = Fields(raw if isinstance(raw, dict) else {"name": raw}, "robot")
    robot = load_spec(f.text("name", available()))  # every folder under robots/ with a robot.yaml
    unlock = f.raw("unlock", [])
    mount = f.text("mount", MOUNTS, robot.plant.mount)
    tracking = f.text("arm_tracking", ARM_TRACKING, robot.plant.arm_tracking)
    f.done()
    if not isinstance(unlock, list) or not all(isinstance(n, str) for n in unlock):
        raise ConfigError(f"robot.unlock: must be a list of joint names, got {unlock!r}")
    robot = robot.with_unlocked(unlock) if unlock else robot
    return robot.with_plant(mount=mount, arm_tracking=tracking)


def _mapping(f: Fields, key: str) -> dict[str, Any]:
    raw = f.raw(key, {})
    if not isinstance(raw, dict):
        raise ConfigError(f"{f.where(key)}: must be a mapping, got {raw!r}")
    return dict(raw)
