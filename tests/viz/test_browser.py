"""In a real browser: Debian's chromium, headless, driven by Playwright, opens the live viewer
and an exported replay page; the scene is there, drawn, and the replay seeks to the
recorded poses."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import replace
from pathlib import Path
from typing import Any
from urllib.parse import urlparse

import numpy as np
import pytest
from fingerflow.scenarios.spec import SHIPPED, load_scenario
from fingerflow.scenarios.trial import run_trial
from fingerflow.viz import replay
from fingerflow.viz.live import LiveView
from fingerflow.viz.window import live, stop

CHROMIUM = Path("/usr/bin/chromium")
ARGS = [
    "--headless",
    "--no-sandbox",
    "--enable-unsafe-swiftshader",
    "--use-angle=swiftshader",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]
NODES = """() => {
  const root = viewer.scene_tree.find(["meshcat", "fingerflow"]);
  const kids = (node) => Object.keys(node.children);
  return {top: kids(root), hand: kids(root.find(["hand"])),
          robot: root.find(["robot", "visuals"]) ? kids(root.find(["robot", "visuals"])).length : 0,
          hull: kids(root.find(["hand", "hull"])).length, flow: kids(root.find(["hand", "flow"])).length};
}"""

pytestmark = pytest.mark.skipif(
    not CHROMIUM.exists(), reason="needs Debian's chromium (python3 dev.py test installs it)"
)


@pytest.fixture(scope="module")
def browser() -> Iterator[Any]:
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        instance = p.chromium.launch(executable_path=str(CHROMIUM), args=ARGS)
        yield instance
        instance.close()


def _open(browser: Any, url: str) -> tuple[Any, list[str]]:
    page = browser.new_page(viewport={"width": 900, "height": 700})
    errors: list[str] = []
    page.on("pageerror", lambda error: errors.append(str(error)))
    page.goto(url)
    return page, errors


def _check_scene(page: Any) -> None:
    page.wait_for_function(
        "() => Object.keys(viewer.scene_tree.find(['meshcat','fingerflow','hand']).children).length >= 6", timeout=60000
    )
    nodes = page.evaluate(NODES)
    assert {"robot", "table", "object", "hand"} <= set(nodes["top"]), nodes
    assert {"hull", "attractor", "flow", "twist", "trail", "frame"} <= set(nodes["hand"]), nodes
    assert nodes["robot"] > 20 and nodes["hull"] >= 1 and nodes["flow"] >= 1, nodes


def _screenshot(page: Any, path: Path) -> np.ndarray:
    page.wait_for_timeout(1500)
    page.screenshot(path=str(path))
    import matplotlib.image as mpimg

    pixels: np.ndarray = (mpimg.imread(path)[..., :3] * 255).astype(int)
    return pixels


def _check_picture(page: Any, path: Path) -> None:
    image = _screenshot(page, path)
    colours = np.unique(image.reshape(-1, 3), axis=0)
    assert len(colours) > 500, len(colours)
    r, g, b = image[..., 0], image[..., 1], image[..., 2]
    hull = (b - r > 40) & (b - g > 15)  # the hull's translucent blue over the grey background
    assert hull.sum() > 300, hull.sum()
    # The object is drawn where it is, seen through the hull or not: hiding it changes the picture
    # there (its colour depends on what covers it, so the test does not ask for its red).
    page.evaluate("viewer.set_property(['meshcat', 'fingerflow', 'object'], 'visible', false); viewer.set_dirty()")
    hidden = _screenshot(page, path.with_name(path.stem + "_no_object.png"))
    page.evaluate("viewer.set_property(['meshcat', 'fingerflow', 'object'], 'visible', true); viewer.set_dirty()")
    changed = np.any(np.abs(image - hidden) > 30, axis=-1)
    assert changed.sum() > 200, ("hiding the object changes too few pixels", int(changed.sum()))


def test_an_exported_replay_opens_offline_and_seeks_to_the_recorded_pose(
    browser: Any, trial_file: Path, tmp_path: Path
) -> None:
    trajectory = replay.load(trial_file)
    page_file = replay.write_html(trajectory, tmp_path / "trial.html")
    page, errors = _open(browser, page_file.as_uri())
    page.wait_for_function("window.fingerflowReady === true", timeout=60000)
    _check_scene(page)
    _check_picture(page, tmp_path / "replay.png")
    centre = page.evaluate(  # issue 16: the camera looked at the world origin, the hand cut off at the top
        """() => { const o = viewer.scene_tree.find(["meshcat","fingerflow","object"]).object;
                   const p = new o.position.constructor(); o.getWorldPosition(p); p.project(viewer.camera);
                   return [p.x, p.y]; }"""
    )
    assert abs(centre[0]) < 0.3 and abs(centre[1]) < 0.3, centre  # the object near the middle at the start
    for t in (0.4, 1.2):
        page.evaluate(f"window.fingerflowSeek({t})")
        pose = page.evaluate(
            """() => { const o = viewer.scene_tree.find(["meshcat","fingerflow","object"]).object;
                       return [o.position.x, o.position.y, o.position.z]; }"""
        )
        i = int(np.searchsorted(trajectory.t, round(t * replay.FPS) / replay.FPS))
        assert np.allclose(pose, trajectory.object[i][:3, 3], atol=1e-4), (t, pose, trajectory.object[i][:3, 3])
    assert errors == []


def test_the_live_viewer_shows_a_streamed_trial_and_a_taken_port_moves_on(browser: Any, tmp_path: Path) -> None:
    first, second = live(), live()
    try:
        ports = {urlparse(v.url()).port for v in (first, second)}
        assert len(ports) == 2  # the second server found the first's port taken
        scenario = replace(load_scenario(SHIPPED["roly_poly"]), duration=2.5)
        view = LiveView(scenario.robot, vis=first)
        for trial in (0, 1):  # the second trial redraws its own table and object
            run_trial(scenario, trial, None, view)
        view.finish()
        assert view.frames >= 2  # the budget's own test is tests/viz/test_live.py (no timing of this machine)
        page, errors = _open(browser, first.url())
        _check_scene(page)
        _check_picture(page, tmp_path / "live.png")
        assert errors == []
    finally:
        stop(first)
        stop(second)
