from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from fingerflow import ConfigError, HullParams
from fingerflow.hull_params import DATA


def test_default_is_the_papers_neodavid_hull() -> None:
    p = HullParams.default()
    assert [k.name for k in p.knots] == ["middle", "ring", "little", "aux1", "bottom", "thumb", "aux2", "index"]
    assert np.allclose(np.rad2deg(p.knot_alphas), [0, 20, 40, 100, 180, 240, 310, 340])
    assert p.knots[0].lengths == (0.041, 0.041, 0.039)
    assert p.knots[7].lengths == (0.036, 0.036, 0.028)  # Table A.7's second "middle" row
    assert p.knots[5].joints == (1, 2, 3)  # thumb flexion joints
    assert p.knots[3].joints is None
    assert p.thickness == 0.02
    assert p.inflation == 0.5


def _write(tmp_path: Path, data: object) -> Path:
    path = tmp_path / "hull.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def _base() -> dict:  # type: ignore[type-arg]
    data: dict = yaml.safe_load((DATA / "neodavid_hull.yaml").read_text())  # type: ignore[type-arg]
    return data


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (lambda d: d.update(colour="red"), "hull.colour: unknown field"),
        (lambda d: d.pop("thickness"), "hull.thickness: missing"),
        (lambda d: d.update(thickness=-0.02), "hull.thickness: must be > 0"),
        (lambda d: d["knots"][2].update(lengths=[0.1, -1, 0.1]), r"hull.knots\[2\].lengths\[1\]: must be > 0"),
        (lambda d: d["knots"][0].update(joints=[9, 10, 99]), r"hull.knots\[0\].joints\[2\]: must be a joint index"),
        (lambda d: d["knots"][1].update(alpha_deg=-5), r"hull.knots\[1\].alpha_deg: must be >= 0"),
        (lambda d: d["knots"][4].update(alpha_deg=30), r"hull.knots\[4\].alpha_deg: must be greater"),
        (lambda d: d["knots"][0].update(lengths=[0.1, 0.1]), r"hull.knots\[0\].lengths: must have 3 entries"),
        (lambda d: d["palm"].update(radius="big"), "hull.palm.radius: must be a number, got 'big'"),
        (lambda d: d.update(joint_max=0.05), "hull.joint_max: must be >= joint_min"),
        (lambda d: d.update(knots=[]), "hull.knots: must be a list of at least 2 knots"),
        (lambda d: d["knots"][3].update(offsets=[0.1, 0, 0]), r"hull.knots\[3\].offsets: a knot without joints"),
        (lambda d: d["knots"][0].update(offsets=[0.1]), r"hull.knots\[0\].offsets: must have 3 entries"),
    ],
)
def test_malformed_hull_names_the_field(tmp_path: Path, edit, message: str) -> None:  # type: ignore[no-untyped-def]
    data = _base()
    edit(data)
    with pytest.raises(ConfigError, match=message):
        HullParams.from_yaml(_write(tmp_path, data))


def test_missing_and_broken_files(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="does not exist"):
        HullParams.from_yaml(tmp_path / "nope.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("knots: [1, 2\n")
    with pytest.raises(ConfigError, match="not valid YAML"):
        HullParams.from_yaml(bad)


def test_with_changes_validates_again() -> None:
    p = HullParams.default()
    assert p.with_changes(thickness=0.04).thickness == 0.04
    with pytest.raises(ConfigError, match=r"hull\.thickness"):
        p.with_changes(thickness=0.0)


def test_knot_offsets_shift_the_estimated_joints(tmp_path: Path) -> None:
    """q̂ = q[joints] + offsets, then bounded (for hands whose joint zero is not along the palm)."""
    from fingerflow.profile import knot_joints

    data = _base()
    data["knots"][5]["offsets"] = [0.3, -0.05, 0.0]  # the thumb
    shifted = HullParams.from_yaml(_write(tmp_path, data))
    plain = HullParams.default()
    q = np.full(20, 0.4)
    diff = knot_joints(shifted, q) - knot_joints(plain, q)
    assert np.allclose(diff[5], [0.3, -0.05, 0.0]) and np.all(diff[[0, 1, 2, 3, 4, 6, 7]] == 0.0)
    assert knot_joints(shifted, q)[5] == pytest.approx((0.7, 0.35, 0.4))
