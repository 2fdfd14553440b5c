"""The figures are drawn and are pictures (checked by their pixels), in PNG and SVG."""

from __future__ import annotations

from pathlib import Path

import matplotlib.image as mpimg
import numpy as np
import pytest
from fingerflow.robots.load import load_spec
from fingerflow.viz import fields

from fingerflow.controller import FingerFlow


@pytest.fixture(scope="module")
def drawn(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("figures")
    fields.draw(FingerFlow(load_spec("neodavid").finger_flow), list(fields.FIGURES), out)
    return out


@pytest.mark.parametrize("name", list(fields.FIGURES))
def test_each_figure_is_a_picture(drawn: Path, name: str) -> None:
    image = mpimg.imread(drawn / f"{name}.png")[..., :3]
    height, width = image.shape[:2]
    assert height > 300 and width > 500
    colours = np.unique((image.reshape(-1, 3) * 255).astype(np.uint8), axis=0)
    assert len(colours) > 200, len(colours)  # lines, fills and text, not a blank canvas
    inked = np.mean(np.any(image < 0.9, axis=-1))
    assert 0.02 < inked < 0.9, inked
    svg = (drawn / f"{name}.svg").read_text()
    assert svg.lstrip().startswith("<?xml") and svg.count("<path") > 20


def test_the_streamlines_show_the_hull_in_its_colour(drawn: Path) -> None:
    image = mpimg.imread(drawn / "streamlines.png")[..., :3]
    r, g, b = image[..., 0], image[..., 1], image[..., 2]
    hull = (b - r > 0.25) & (b > 0.7) & (g > 0.6)  # the translucent blue of the hull's section
    assert hull.sum() > 2000, hull.sum()


def test_an_unknown_figure_is_named(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match=r"figure must be one of .* got 'vortex'"):
        fields.draw(FingerFlow(load_spec("neodavid").finger_flow), ["vortex"], tmp_path)


def test_the_docs_page_is_generated_with_every_picture_it_shows(tmp_path: Path) -> None:
    from fingerflow.cli import main

    assert main(["field", "docs", "--out", str(tmp_path)]) == 0
    page = (tmp_path / "figures.md").read_text()
    for name in fields.FIGURES:
        assert f"figures/{name}.png" in page and (tmp_path / "figures" / f"{name}.png").stat().st_size > 10_000
    assert main(["field", "gamma", "--out", str(tmp_path), "--format", "tiff"]) == 2
