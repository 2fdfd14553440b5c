from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from fingerflow.robots.check import hull_coverage
from fingerflow.robots.coverage import Primitive, coverage, hand_links, surface_points
from fingerflow.robots.pinocchio_model import PinocchioRobot
from fingerflow.robots.spec import RobotSpec


def _pose(rng: np.random.Generator) -> np.ndarray:
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    pose = np.eye(4)
    pose[:3, :3] = q * np.sign(np.linalg.det(q))
    pose[:3, 3] = rng.normal(size=3)
    return pose


@pytest.mark.parametrize(
    ("kind", "size"), [("sphere", (0.02,)), ("cylinder", (0.01, 0.03)), ("box", (0.01, 0.02, 0.03))]
)
def test_samples_lie_on_the_surface_and_fill_it_by_area(
    kind: str, size: tuple[float, ...], rng: np.random.Generator
) -> None:
    prim = Primitive(kind, size, _pose(rng))
    pts = prim.sample(20000, rng)
    assert np.max(np.abs(prim.signed_distance(pts))) < 1e-12
    local = (pts - prim.pose[:3, 3]) @ prim.pose[:3, :3]
    if kind == "cylinder":  # share on the caps = cap area / total area
        r, h = size
        on_caps = np.mean(np.isclose(np.abs(local[:, 2]), h))
        assert on_caps == pytest.approx(r / (2 * h + r), abs=0.02)
    if kind == "box":  # share on the two faces normal to z
        a, b, c = size
        on_z = np.mean(np.isclose(np.abs(local[:, 2]), c))
        assert on_z == pytest.approx(a * b / (a * b + b * c + c * a), abs=0.02)


def test_signed_distance_inside_and_outside(rng: np.random.Generator) -> None:
    box = Primitive("box", (0.01, 0.02, 0.03), np.eye(4))
    assert box.signed_distance(np.array([[0.0, 0.0, 0.0], [0.02, 0.0, 0.0]])) == pytest.approx([-0.01, 0.01])
    cyl = Primitive("cylinder", (0.01, 0.03), np.eye(4))
    assert cyl.signed_distance(np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 0.05], [0.02, 0.0, 0.0]])) == pytest.approx(
        [-0.01, 0.02, 0.01]
    )


def test_outer_surface_only() -> None:
    """A sphere inside a box adds no surface points."""
    rng = np.random.default_rng(0)
    box = Primitive("box", (0.05, 0.05, 0.05), np.eye(4))
    ball = Primitive("sphere", (0.02,), np.eye(4))
    pts, owner = surface_points([box, ball], 3000, rng)
    assert len(pts) == 3000 and np.all(np.isclose(np.max(np.abs(pts), axis=1), 0.05))
    assert np.all(owner == 0)  # every point on the box


def test_neodavid_hull_covers_its_hand_in_the_cage(neodavid: RobotSpec, rng: np.random.Generator) -> None:
    figures = hull_coverage(neodavid, rng, between=2)
    assert figures["coverage_cage"] >= 0.95
    assert figures["surface_points"] >= 5000
    assert 0.0 < figures["void_cage"] < 1.0
    links = hand_links(PinocchioRobot(neodavid))
    for eps in ("0", "0.25", "0.5", "0.75", "1"):  # the least cleared link, no better than the whole
        for figure in ("clearance", "coverage"):
            assert figures[f"{figure}_eps_{eps}_worst_link"] in links
            assert 0.0 <= figures[f"{figure}_eps_{eps}_worst_link_share"] <= figures[f"{figure}_eps_{eps}"]
    # the cage and the power grasp are the closings 0 and 1 of Eq. (32): the same figures
    assert figures["coverage_eps_0"] == figures["coverage_cage"]
    assert figures["coverage_eps_1"] == figures["coverage_power"]
    stages = [figures[f"coverage_eps_{eps}"] for eps in ("0", "0.25", "0.5", "0.75", "1")]
    assert figures["coverage_passed"] == (min(stages) >= 0.95)


def test_joint_excess_is_the_flexion_beyond_the_hulls_bounds(neodavid: RobotSpec) -> None:
    """neoDavid's power grasp flexes the thumb's and the little finger's metacarpal joints to
    1.2 rad, past the hull's q_max of 1 rad; the hand cage holds two joints of each finger at 0,
    below q_min (0.01 rad)."""
    from fingerflow.robots.coverage import joint_excess

    hull = neodavid.finger_flow.hull
    power = joint_excess(hull, neodavid.finger_configuration("power_grasp"))
    assert power["thumb"] == pytest.approx(0.2) and power["little"] == pytest.approx(0.2)
    assert power["middle"] == power["index"] == power["ring"] == 0.0
    assert set(power) == {"thumb", "index", "middle", "ring", "little"}  # the knots fed by fingers
    wider = joint_excess(hull.with_changes(joint_max=1.2), neodavid.finger_configuration("power_grasp"))
    assert max(wider.values()) == pytest.approx(0.0, abs=1e-12)
    cage = joint_excess(hull, neodavid.finger_configuration("hand_cage"))
    assert all(v == pytest.approx(hull.joint_min) for v in cage.values())


def test_coverage_falls_with_a_thinner_hull(neodavid: RobotSpec, rng: np.random.Generator) -> None:
    robot = PinocchioRobot(neodavid)
    q = neodavid.home()
    full = coverage(robot, q, rng, surface_samples=3000, volume_samples=20000)
    thin_hull = neodavid.finger_flow.hull.with_changes(thickness=0.01)
    robot.spec = replace(neodavid, finger_flow=neodavid.finger_flow.with_changes(hull=thin_hull))
    thin = coverage(robot, q, rng, surface_samples=3000, volume_samples=20000)
    assert thin.coverage < full.coverage - 0.2
    assert thin.worst_outside_m > 0.004


def test_outward_normals_of_a_sphere_point_away_from_its_centre(rng: np.random.Generator) -> None:
    from fingerflow.robots.coverage import outward_normals

    ball = Primitive("sphere", (0.02,), _pose(rng))
    pts = ball.sample(500, rng)
    radial = (pts - ball.pose[:3, 3]) / 0.02
    assert np.abs(outward_normals([ball], pts) - radial).max() < 1e-6


def test_a_minkowski_hull_clears_the_hand_that_the_papers_inflation_overlaps(neodavid: RobotSpec) -> None:
    """The clearance rule (issue 13): an object of radius r_o held at Γ = 1 must not overlap the
    hand. The paper's r_o/2 padding (Eq. (A.13)) leaves most of the covered hand within reach
    of such an object; the full r_o padding clears what the hull covers."""
    from fingerflow.robots.coverage import clearance

    q = neodavid.home()  # fingers in the hand cage
    assert neodavid.finger_flow.hull.inflation == 1.0  # the shipped hull is the Minkowski sum
    hull = replace(neodavid.finger_flow.hull, inflation=0.5)
    paper_spec = replace(neodavid, finger_flow=replace(neodavid.finger_flow, hull=hull))
    paper = clearance(PinocchioRobot(paper_spec), q, np.random.default_rng(0), 0.03)
    minkowski = clearance(PinocchioRobot(neodavid), q, np.random.default_rng(0), 0.03)
    covered = coverage(PinocchioRobot(neodavid), q, np.random.default_rng(0), volume_samples=1000).coverage
    assert paper.clearance < 0.5 < 0.95 <= minkowski.clearance
    assert minkowski.clearance >= covered - 0.02  # it clears (about) every point it covers


def test_knot_drift_is_the_distal_links_meridian_angle_off_its_knot(
    neodavid: RobotSpec, rng: np.random.Generator
) -> None:
    """neoDavid's four fingers flex in their knots' planes (drift within 2°, cage to power
    grasp); turning a knot by 10° in the hull moves its drift by -10°; a closing thumb drifts."""
    from fingerflow.robots.coverage import knot_drift, knot_links

    robot = PinocchioRobot(neodavid)
    assert knot_links(robot) == {
        "middle": "middle_distal", "ring": "ring_distal", "little": "little_distal", "thumb": "thumb_distal",
        "index": "index_distal",
    }  # fmt: skip
    q, n_arm = neodavid.home(), len(neodavid.arm_joints)
    cage, power = neodavid.finger_configuration("hand_cage"), neodavid.finger_configuration("power_grasp")
    drifts = []
    for eps in (0.0, 0.5, 1.0):
        q[n_arm:] = cage + eps * (power - cage)
        drifts.append(knot_drift(robot, q, rng))
        assert all(abs(drifts[-1][name]) < 2.0 for name in ("middle", "ring", "little", "index"))
    assert abs(drifts[0]["thumb"]) < 2.0 and drifts[2]["thumb"] > 30.0
    hull = neodavid.finger_flow.hull
    turned = tuple(replace(k, alpha=k.alpha + np.deg2rad(10.0)) if k.name == "ring" else k for k in hull.knots)
    robot.spec = replace(neodavid, finger_flow=neodavid.finger_flow.with_changes(hull=hull.with_changes(knots=turned)))
    assert knot_drift(robot, q, rng)["ring"] == pytest.approx(drifts[2]["ring"] - 10.0, abs=1.0)
