from __future__ import annotations

import itertools
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import yaml
from fingerflow.robots.load import available, load_spec
from fingerflow.robots.spec import ROBOTS_DIR, RobotSpec

from fingerflow._yaml import ConfigError


def test_both_robots_are_available() -> None:
    assert {"neodavid", "allegro_xarm7"} <= set(available())


def test_neodavid_joint_groups_and_configurations(neodavid: RobotSpec) -> None:
    assert len(neodavid.arm_active) == 5 and set(neodavid.arm_locked) == {"wrist_1", "wrist_2"}
    assert len(neodavid.finger_joints) == 20 and list(neodavid.fingers) == [
        "thumb",
        "index",
        "middle",
        "ring",
        "little",
    ]
    assert len(neodavid.full_joints) == 27 and len(neodavid.reduced_joints) == 25
    # Table D.9's hand cage; the power grasp fitted to this model (robots/neodavid/README.md)
    assert np.allclose(neodavid.finger_configuration("hand_cage")[:4], [-0.524, 0.524, 0, 0])
    assert np.allclose(neodavid.finger_configuration("power_grasp")[8:12], [0, 1.0, 1.0, 0.8])
    assert np.allclose(neodavid.finger_configuration("power_grasp")[16:], [0, 1.2, 0.8, 0.6])
    home = neodavid.home()
    assert home.shape == (27,) and np.allclose(home[7:], neodavid.finger_configuration("hand_cage"))
    with pytest.raises(KeyError, match=r"'fist' is unknown"):
        neodavid.finger_configuration("fist")


def test_unknown_robot_names_the_known_ones() -> None:
    with pytest.raises(ConfigError, match=r"robot 'nao' is unknown; known: .*neodavid"):
        load_spec("nao")


def _robot_yaml(tmp_path: Path, **changes: object) -> Path:
    data = yaml.safe_load((ROBOTS_DIR / "neodavid" / "robot.yaml").read_text())
    data.update(changes)
    data["urdf"] = str(ROBOTS_DIR / "neodavid" / "neodavid.urdf") if "urdf" not in changes else changes["urdf"]
    data["finger_flow"] = str(ROBOTS_DIR / "neodavid" / "finger_flow.yaml")
    data["sequence"] = (
        str(ROBOTS_DIR / "neodavid" / "sequence.yaml") if "sequence" not in changes else changes["sequence"]
    )
    data["ik"] = str(ROBOTS_DIR / "neodavid" / "ik.yaml") if "ik" not in changes else changes["ik"]
    path = tmp_path / "robot.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def test_a_missing_urdf_is_named(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match=r"robot.urdf: URDF file '.*nowhere.urdf' does not exist"):
        load_spec(_robot_yaml(tmp_path, urdf=str(tmp_path / "nowhere.urdf")))


def test_bad_fields_are_named(tmp_path: Path) -> None:
    spec = yaml.safe_load((ROBOTS_DIR / "neodavid" / "robot.yaml").read_text())
    with pytest.raises(ConfigError, match=r"robot.home.arm: must have 5 entries"):
        load_spec(_robot_yaml(tmp_path, home={"arm": [0.0, 0.0], "fingers": "hand_cage"}))
    with pytest.raises(ConfigError, match=r"robot.home.fingers: must be one of hand_cage, power_grasp"):
        load_spec(_robot_yaml(tmp_path, home={"arm": [0.0] * 5, "fingers": "fist"}))
    joints = dict(spec["joints"])
    joints["fingers"] = {k: joints["fingers"][k] for k in ("index", "thumb", "middle", "ring", "little")}
    with pytest.raises(ConfigError, match=r"listed in that order"):
        load_spec(_robot_yaml(tmp_path, joints=joints))
    plant = dict(spec["plant"], timestep=0.1)
    with pytest.raises(ConfigError, match=r"robot.plant.timestep: must be <= 0.01, got 0.1"):
        load_spec(_robot_yaml(tmp_path, plant=plant))
    with pytest.raises(ConfigError, match=r"robot.sequence: must name the robot's grasp-sequence file, got 'no.yaml'"):
        load_spec(_robot_yaml(tmp_path, sequence="no.yaml"))
    with pytest.raises(ConfigError, match=r"robot.colour: unknown field"):
        load_spec(_robot_yaml(tmp_path, colour="red"))
    frames = dict(spec["frames"], body="base")
    with pytest.raises(ConfigError, match=r"robot.frames.body: must be a non-empty list of names, got 'base'"):
        load_spec(_robot_yaml(tmp_path, frames=frames))
    for table, message in (
        ({"radius": [0.03, 0.025], "depth": [0.1, 0.2]}, r"radius: must be radii > 0 in increasing order"),
        ({"radius": [0.03], "depth": [0.1, 0.2]}, r"robot.grasp_depth.depth: must have 1 entries"),
        ({"radius": [0.03], "depth": [1.5]}, r"depth: each must lie in \[-1, 1\] rad, got \[1.5\]"),
        ({"radius": [0.03], "depth": [0.1], "by": "size"}, r"robot.grasp_depth.by: unknown field"),
    ):
        with pytest.raises(ConfigError, match=message):
            load_spec(_robot_yaml(tmp_path, grasp_depth=table))


def test_the_power_grasp_closes_deeper_on_a_thinner_object(neodavid: RobotSpec) -> None:
    """``grasp_depth`` (robot.yaml): the rule's depth at each radius, linear in between, held
    beyond the ends; only the four fingers' metacarpal joints move. The shipped table never
    closes a thicker object deeper; the interpolation is checked on a table of its own."""
    base = neodavid.finger_flow.power_grasp
    radii = [0.01, 0.025, 0.0275, 0.03, 0.0325, 0.035, 0.05]
    shipped = [neodavid.grasp_depth_for(r) for r in radii]
    assert all(a >= b for a, b in itertools.pairwise(shipped)) and shipped[0] > shipped[-1]
    table = replace(neodavid, grasp_depth=((0.025, 0.2), (0.03, 0.1), (0.035, 0.0)))
    for radius, depth in ((0.025, 0.2), (0.0275, 0.15), (0.03, 0.1), (0.035, 0.0), (0.01, 0.2), (0.05, 0.0)):
        assert table.grasp_depth_for(radius) == pytest.approx(depth)
        change = (table.power_grasp_for(radius) - base).reshape(5, 4)
        assert np.all(change[0] == 0.0) and np.allclose(change[1:, 1], depth) and np.all(change[1:, [0, 2, 3]] == 0.0)
    with pytest.raises(ConfigError, match=r"robot.grasp_depth.radius: must be radii > 0 in increasing order"):
        replace(neodavid, grasp_depth=((0.03, 0.1), (0.02, 0.2)))  # the type checks, however it is built
    allegro = load_spec("allegro_xarm7")  # no table: one power grasp for every object
    assert allegro.grasp_depth == () and np.array_equal(allegro.power_grasp_for(0.02), allegro.finger_flow.power_grasp)


def test_the_body_the_arm_keeps_clear_of_is_read(tmp_path: Path) -> None:
    spec = yaml.safe_load((ROBOTS_DIR / "neodavid" / "robot.yaml").read_text())
    assert load_spec(_robot_yaml(tmp_path)).body_links == ()
    frames = dict(spec["frames"], body=["base", "head"])
    assert load_spec(_robot_yaml(tmp_path, frames=frames)).body_links == ("base", "head")


def test_a_fingers_joints_are_masked_in_the_finger_vector(neodavid: RobotSpec) -> None:
    thumb = neodavid.finger_mask("thumb")
    assert thumb.dtype == bool and thumb.shape == (len(neodavid.finger_joints),)
    assert [n for n, m in zip(neodavid.finger_joints, thumb, strict=True) if m] == list(neodavid.fingers["thumb"])
    assert not neodavid.finger_mask("sixth").any()
