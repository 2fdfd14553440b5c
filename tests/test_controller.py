from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from fingerflow import ConfigError, FingerFlow, FingerFlowParams, Region
from fingerflow.hull_params import DATA
from fingerflow.kinematic import random_rotation


def test_default_parameters_are_table_d9(ff: FingerFlow) -> None:
    p = ff.params
    assert np.allclose(ff.attractor, [0, 0, 0.02])
    assert (p.flow.a1, p.flow.a3, p.flow.sigma1, p.flow.gamma0) == (5.0, 3.0, 0.01, 150.0)
    assert np.allclose(p.desired_rotation, [[1, 0, 0], [0, 0, -1], [0, 1, 0]])
    assert p.object_radius == 0.025


def test_the_desired_rotation_is_spun_about_the_palm_normal(tmp_path: Path) -> None:
    """``desired_rotation: {spin_deg: θ}`` is ``R_z(θ) R(axis, angle)``: the object's axis
    turned in the palm's plane, the palm normal's column kept; 0 leaves the rotation exact."""
    from fingerflow.params import axis_angle, spun

    path = tmp_path / "ff.yaml"
    path.write_text("desired_rotation: {spin_deg: 25.0}\n")
    rotation = FingerFlow.from_yaml(path).params.desired_rotation
    paper = FingerFlowParams.default().desired_rotation
    c, s = np.cos(np.radians(25.0)), np.sin(np.radians(25.0))
    assert np.allclose(rotation, np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]) @ paper, atol=1e-15)
    assert np.allclose(rotation[:, 2], [s, -c, 0.0]) and np.allclose(rotation[2], paper[2])  # in the palm's plane
    assert np.array_equal(spun(paper, 0.0), paper)
    assert np.allclose(spun(spun(paper, 25.0), -25.0), paper)
    assert np.allclose(axis_angle(np.array([0, 0, 1.0]), 0.0), np.eye(3))
    path.write_text("desired_rotation: {spin_deg: forty}\n")
    with pytest.raises(ConfigError, match=r"desired_rotation.spin_deg: .*'forty'"):
        FingerFlow.from_yaml(path)


def test_step_returns_immutable_references(ff: FingerFlow) -> None:
    q = ff.params.hand_cage
    out = ff.step(np.array([0.25, 0.05, 0.15]), np.eye(3), q)
    assert out.hand_twist.shape == (6,) and out.finger_targets.shape == (20,)
    with pytest.raises(ValueError):
        out.hand_twist[0] = 1.0
    with pytest.raises(AttributeError):
        out.gamma = 2.0  # type: ignore[misc]
    assert out.region in (Region.PALMAR, Region.CONE)
    # Eq. (19): the hand moves against the object's flow (with ω = 0, no compensation term)
    still = ff.step(np.array([0.25, 0.05, 0.15]), ff.params.desired_rotation, q)
    assert np.allclose(still.hand_twist[3:], 0.0)
    assert np.allclose(still.hand_twist[:3], -ff.object_flow(np.array([0.25, 0.05, 0.15]), q))
    assert 0.0 < out.closing < 1.0
    from fingerflow.fingers import closing_ratio

    assert np.isclose(out.closing, closing_ratio(np.array([0.25, 0.05, 0.15]) - ff.attractor, ff.params.finger_gain))
    # feed-forward of the object's twist
    chi = np.array([0.1, 0.0, 0.0, 0.0, 0.0, 0.2])
    near = ff.params.desired_rotation @ np.array(
        [[1, 0, 0], [0, np.cos(0.1), -np.sin(0.1)], [0, np.sin(0.1), np.cos(0.1)]]
    )
    slow = ff.step(np.array([0.1, 0.05, 0.1]), near, q)
    fed = ff.step(np.array([0.1, 0.05, 0.1]), near, q, object_twist=chi)
    assert not slow.saturated and not fed.saturated
    assert np.allclose(fed.hand_twist, slow.hand_twist + chi)
    # beyond the bounds the whole twist shrinks by one factor
    far = ff.step(np.array([0.4, 0.3, 0.3]), np.eye(3), q)
    assert far.saturated
    assert np.isclose(np.linalg.norm(far.hand_twist[3:]), ff.params.max_angular_speed) or np.isclose(
        np.linalg.norm(far.hand_twist[:3]), ff.params.max_linear_speed
    )


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"object_position": np.zeros(2)}, "object_position must have shape"),
        ({"object_position": np.array([np.nan, 0, 0])}, "object_position must be finite"),
        ({"object_rotation": np.eye(2)}, "object_rotation must have shape"),
        ({"object_rotation": np.full((3, 3), np.inf)}, "object_rotation must be finite"),
        ({"q_fingers": np.zeros(16)}, "q_fingers must have shape"),
        ({"q_fingers": "open"}, "q_fingers must be real numbers"),
        ({"object_twist": np.zeros(3)}, "object_twist must have shape"),
    ],
)
def test_bad_input_names_the_argument(ff: FingerFlow, kwargs: dict, message: str) -> None:  # type: ignore[type-arg]
    args = {"object_position": np.array([0.2, 0, 0.1]), "object_rotation": np.eye(3), "q_fingers": np.zeros(20)}
    args.update(kwargs)
    with pytest.raises(ValueError, match=message):
        ff.step(**args)
    with pytest.raises(ValueError, match="x must have shape"):
        ff.object_flow(np.zeros(4), np.zeros(20))
    with pytest.raises(ValueError, match="points must have shape"):
        ff.object_flow_batch(np.zeros(3), np.zeros(20))


def test_malformed_parameter_file_names_the_field(tmp_path: Path) -> None:
    base = yaml.safe_load((DATA / "finger_flow.yaml").read_text())
    base["hull"] = str(DATA / "neodavid_hull.yaml")
    cases: list[tuple[dict[str, object], str]] = [
        ({"gain": [5, 4, 3]}, "gain: must be \\[a1, a1, a3\\]"),
        ({"gain": [3, 3, 5]}, "gain: must be"),
        ({"attractor": [0.1, 0, 0.02]}, "attractor: must lie on the hand axis"),
        ({"attractor": [0, 0, -0.01]}, "attractor: x3\\* = -0.01 m lies inside the extended palm"),
        ({"sigma1": 0}, "sigma1: must be > 0"),
        ({"eta_form": "smooth"}, "eta_form: must be one of"),
        ({"hand_cage": {"thumb": [0, 0, 0]}}, "hand_cage.thumb: must have 4 entries"),
        ({"power_grasp": [0.1] * 19}, "power_grasp: must give 20 finger joints, got 19"),
        ({"stiffness": [1, -1, 1]}, "stiffness: every entry must be > 0"),
        ({"desired_rotation": {"axis": [0, 0, 0], "angle_deg": 90}}, "desired_rotation.axis: must be non-zero"),
        ({"speed": 3}, "speed: unknown field"),
        ({"compensate_rotation": "yes"}, "compensate_rotation: must be true or false"),
    ]
    for change, message in cases:
        data = dict(base)
        data.update(change)
        path = tmp_path / "ff.yaml"
        path.write_text(yaml.safe_dump(data))
        with pytest.raises(ConfigError, match=message):
            FingerFlow.from_yaml(path)
    path.write_text(yaml.safe_dump(base))
    assert np.allclose(FingerFlow.from_yaml(path).params.power_grasp, FingerFlow.default().params.power_grasp)


def test_no_nan_or_unbounded_output_over_random_inputs(ff: FingerFlow, rng: np.random.Generator) -> None:
    """10⁵ flow evaluations and 10⁴ full steps: on the axis, on s_1, on x3 = 0, inside the hull,
    far outside Ω, with degenerate rotations; every output finite and within the bounds."""
    cage, power = ff.params.hand_cage, ff.params.power_grasp
    n = 100_000
    kind = rng.integers(0, 6, n)
    pts = ff.attractor + rng.uniform(-0.5, 0.5, (n, 3))
    pts[kind == 0, :2] = 0.0  # the axis
    pts[kind == 1, 2] = 0.0  # the dorsal plane
    pts[kind == 2] *= 1e3  # far outside Ω
    pts[kind == 3] = rng.uniform(-0.12, 0.12, ((kind == 3).sum(), 3))  # in and around the hull
    pts[kind == 4] = np.round(pts[kind == 4], 2)  # lattice points: exact joints, knots, zeros
    # on s_1: z* + s d1 on random planes
    sel = kind == 5
    q = cage + 0.5 * rng.random(20) * (power - cage)
    alpha = rng.uniform(0, 2 * np.pi, sel.sum())
    prof = ff.hull(q).profile(alpha, 0.02)
    d1x, d1y = prof.d1x, prof.d1y
    s = rng.uniform(0, 0.5, sel.sum())
    pts[sel] = np.stack([s * d1x * np.cos(alpha), s * d1x * np.sin(alpha), 0.02 + s * d1y], axis=1)
    for chunk in np.array_split(np.arange(n), 5):
        v = ff.object_flow_batch(pts[chunk], q)
        assert np.all(np.isfinite(v))
    rotations = [np.zeros((3, 3)), np.ones((3, 3)), -np.eye(3), np.diag([1, 1, 0.0])]
    for i in range(10_000):
        rot = rotations[i % 4] if i % 3 == 0 else random_rotation(rng)
        out = ff.step(pts[i], rot, q if i % 2 else rng.uniform(-1, 2, 20))
        assert np.all(np.isfinite(out.hand_twist)) and np.all(np.isfinite(out.finger_targets))
        assert np.linalg.norm(out.hand_twist[:3]) <= ff.params.max_linear_speed * (1 + 1e-12)
        assert np.linalg.norm(out.hand_twist[3:]) <= ff.params.max_angular_speed * (1 + 1e-12)


def test_a_parameter_file_overrides_the_papers_defaults(tmp_path: Path) -> None:
    path = tmp_path / "mine.yaml"
    path.write_text("gain: [4.0, 4.0, 2.0]\nobject_radius: 0.03\n")
    ff = FingerFlow.from_yaml(path)
    default = FingerFlow.default()
    assert (ff.params.flow.a1, ff.params.flow.a3, ff.params.object_radius) == (4.0, 2.0, 0.03)
    assert ff.params.flow.sigma1 == default.params.flow.sigma1
    assert np.array_equal(ff.params.hand_cage, default.params.hand_cage)
    assert ff.params.hull == default.params.hull


def test_flow_parameters_built_in_code_are_validated_too() -> None:
    from dataclasses import replace

    for kwargs, message in (
        ({"a1": 2.0, "a3": 3.0}, "gain: need a1 >= a3 > 0"),
        ({"sigma1": 0.0}, "sigma1: must be finite and > 0"),
        ({"barrier": -1.0}, "barrier: must be finite and >= 0"),
        ({"eta_form": "smooth"}, "eta_form: must be one of"),
        ({"s1_continuity": "spline"}, "s1_continuity: must be one of"),
    ):
        with pytest.raises(ValueError, match=message):
            replace(FingerFlowParams.default().flow, **kwargs)


@pytest.mark.parametrize(
    ("field", "value", "message"),
    [
        ("max_linear_speed", -3.0, r"^max_linear_speed: must be > 0.0, got -3.0$"),
        ("max_angular_speed", "fast", r"^max_angular_speed: must be a number, got 'fast'$"),
        ("object_radius", -0.01, r"^object_radius: must be >= 0.0, got -0.01$"),
        ("object_extent", "sphere", r"^object_extent: must be one of \['point', 'capsule'\], got 'sphere'$"),
        ("object_symmetry", "full", r"^object_symmetry: must be one of"),
        ("closing_hold_touch", "thumb", r"^closing_hold_touch: must be one of \['opposition', 'any'\], got 'thumb'$"),
        ("closing_open_rate", 0.0, r"^closing_open_rate: must be > 0.0, got 0.0$"),
        ("stiffness", [20.0, 0.0, 20.0], r"^stiffness: every entry must be > 0"),
        ("finger_gain", [80.0, 1.0], r"^finger_gain: must have 3 entries"),
        ("hand_cage", [0.0] * 19, r"^hand_cage: must give 20 finger joints, got 19$"),
        ("compensate_rotation", "yes", r"^compensate_rotation: must be true or false"),
    ],
)
def test_with_changes_and_the_loader_refuse_the_same_values_alike(
    tmp_path: Path, field: str, value: object, message: str
) -> None:
    """Issue 17: ``with_changes(max_linear_speed=-3.0)`` was accepted (and reversed the twist);
    the checks are now the type's, so every way of building the parameters says the same."""
    with pytest.raises(ConfigError, match=message):
        FingerFlowParams.default().with_changes(**{field: value})
    path = tmp_path / "ff.yaml"
    path.write_text(yaml.safe_dump({field: value}))
    with pytest.raises(ConfigError, match=message):
        FingerFlow.from_yaml(path)


def test_with_changes_keeps_good_values_as_floats() -> None:
    params = FingerFlowParams.default().with_changes(max_linear_speed=2, finger_gain=[320, 320, 260])
    assert params.max_linear_speed == 2.0 and isinstance(params.max_linear_speed, float)
    assert params.finger_gain.dtype == np.float64 and params.finger_gain.tolist() == [320.0, 320.0, 260.0]
    with pytest.raises(ConfigError, match="desired_rotation: must be a rotation matrix"):
        params.with_changes(desired_rotation=np.eye(3) * 2.0)


def test_a_far_object_gives_a_finite_bounded_twist_toward_it(ff: FingerFlow) -> None:
    """Issue 16, item 6: |x| >= 3e152 made Γ overflow and the twist NaN."""
    q = ff.params.hand_cage
    from fingerflow.kernel import FAR_DISTANCE

    near = ff.step(np.array([0.6, 0.8, 0.0]) * FAR_DISTANCE, np.eye(3), q)
    for distance in (3e152, 1e300, 1.7e308):
        out = ff.step(np.array([0.6, 0.8, 0.0]) * distance, np.eye(3), q)
        assert np.all(np.isfinite(out.hand_twist)) and out.saturated
        assert np.linalg.norm(out.hand_twist[:3]) <= ff.params.max_linear_speed * (1 + 1e-12)
        assert np.allclose(out.hand_twist, near.hand_twist, atol=1e-6)  # as at FAR_DISTANCE, in its direction
    huge = ff.step(np.array([0.1, 0.0, 0.1]), np.eye(3) * 1e300, q, object_twist=np.full(6, 1e308))
    assert np.all(np.isfinite(huge.hand_twist)) and huge.saturated


@pytest.mark.parametrize(
    ("value", "message"),
    [
        (np.array([0.1, 0.0, 0.1j]), "object_position must be real numbers"),
        ([0.1, 0.0, 1j], "object_position must be real numbers"),
        ([10**400, 0, 0], "object_position must be real numbers"),
        ([0.1, "0", 0.1], "object_position must be real numbers"),
        ({"x": 1}, "object_position must be real numbers"),
        ([[0.1], [0.0, 0.1]], "object_position must be real numbers"),
        ([0.1, 0.0, np.inf], r"object_position must be finite, got inf at index \[2\]"),
    ],
)
def test_complex_text_ragged_and_huge_integers_are_refused(ff: FingerFlow, value: object, message: str) -> None:
    """Issue 16, item 6: complex input lost its imaginary part silently; 10**400 raised
    OverflowError; the message cut the array, so the bad element could be missing from it."""
    with pytest.raises(ValueError, match=message):
        ff.step(value, np.eye(3), ff.params.hand_cage)  # type: ignore[arg-type]
    long = np.zeros((20,))
    long[19] = np.nan
    with pytest.raises(ValueError, match=r"q_fingers must be finite, got nan at index \[19\]"):
        ff.step(np.array([0.1, 0.0, 0.1]), np.eye(3), long)
