"""``fingerflow replay`` and ``fingerflow field`` (entry points of ``fingerflow.commands``)."""

from __future__ import annotations

import argparse
import time
from pathlib import Path
from typing import Any

from fingerflow import cli
from fingerflow.cli import add_command

DOCS_PAGE = """# Figures of the method

Drawn from the code by `fingerflow field docs` (rerun it after changing the method or a
hull, so the pictures stay true) for the {robot} model's Finger Flow parameters;
`fingerflow field all --format png,svg` draws the same figures as SVG too. The closing hand
is `ε = 0.6` of the way from the hand cage to the power grasp.

## The semi-tangent flow (Fig. 11)

The flow `f_t` on the meridian plane through the middle finger (α = 0°; left half: α = 180°)
for the open hand (the hand cage) and a closing one, with the extended hull's section (blue)
and the attractor `x*` (yellow). The flow goes around the hull into the cage.

![streamlines](figures/streamlines.png)

## The distance function Γ (Fig. B.36)

![gamma](figures/gamma.png)

## The closing law (Fig. 13)

![closing](figures/closing.png)

## The planar hull at the knot angles (Fig. A.33)

![sections](figures/sections.png)
"""


def _hidden(text: str | None) -> tuple[str, ...]:
    from fingerflow.viz.scene import layer_path

    names = tuple(n for n in (text or "").split(",") if n)
    for name in names:
        layer_path(name)  # a clear error for an unknown layer
    return names


def cmd_replay(args: argparse.Namespace) -> dict[str, Any]:
    from fingerflow.viz import replay

    trajectory = replay.load(args.trial)
    hidden = _hidden(args.hide)
    if args.html:
        out = replay.write_html(trajectory, args.html, hidden)
        return {"html": str(out), "bytes": out.stat().st_size, "duration_s": float(trajectory.t[-1])}
    from fingerflow.viz.window import live, stop

    vis = live()
    try:
        replay.build(vis, trajectory, hidden)
        print(f"replay of {trajectory.path.name} at {vis.url()} (Ctrl-C to stop)", flush=True)
        deadline = time.monotonic() + args.seconds if args.seconds else None
        while deadline is None or time.monotonic() < deadline:
            time.sleep(0.2)
    except KeyboardInterrupt:
        pass
    finally:
        stop(vis)
    return {"url": str(vis.url()), "duration_s": float(trajectory.t[-1])}


def cmd_field(args: argparse.Namespace) -> dict[str, Any]:
    from fingerflow.robots.load import load_spec
    from fingerflow.viz import fields

    from fingerflow.controller import FingerFlow

    spec = load_spec(args.robot)
    ff = FingerFlow.from_yaml(args.params) if args.params else FingerFlow(spec.finger_flow)
    formats = tuple(f for f in args.format.split(",") if f)
    for fmt in formats:
        if fmt not in fields.FORMATS:
            raise ValueError(f"--format: each must be one of {list(fields.FORMATS)}, got {fmt!r}")
    if args.figure == "docs":
        out = Path(args.out) if args.out else Path("docs")
        paths = fields.draw(ff, list(fields.FIGURES), out / "figures", ("png",))  # light enough to commit
        page = out / "figures.md"
        page.write_text(DOCS_PAGE.format(robot=spec.name))
        paths.append(page)
    else:
        names = list(fields.FIGURES) if args.figure == "all" else [args.figure]
        paths = fields.draw(ff, names, Path(args.out) if args.out else Path("figures"), formats)
    return {"files": len(paths), "written": [str(p) for p in paths]}


def register(sub: Any, bench: Any) -> None:
    p = add_command(
        sub,
        "replay",
        "play a saved trial in meshcat, or write it as a self-contained HTML page",
        cmd_replay,
        params=False,
    )
    p.add_argument("trial", help="a trajectories/trial_NNNNN.npz file of `fingerflow run`")
    p.add_argument("--html", default=None, help="write a self-contained page here instead of serving it")
    p.add_argument(
        "--hide", default=None, help="layers to hide, comma-separated (robot, hull, flow, twist, trail, ...)"
    )
    p.add_argument(
        "--seconds", type=cli.positive, default=None, help="stop serving after this long (default: until Ctrl-C)"
    )
    choices = ["streamlines", "gamma", "closing", "sections", "all", "docs"]
    p = add_command(sub, "field", "draw the flow, Γ, the closing law and the hull's sections (PNG and SVG)", cmd_field)
    p.add_argument(
        "figure", choices=choices, help="one figure, all of them, or docs (docs/figures.md and its pictures)"
    )
    p.add_argument("--robot", default="neodavid")
    p.add_argument("--out", default=None, help="output folder (default: figures/, or docs/ for docs)")
    p.add_argument("--format", default="png,svg")
