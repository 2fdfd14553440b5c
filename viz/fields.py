"""The paper's pictures of the method, drawn from the code (matplotlib, PNG and SVG).

- :func:`streamlines` (Fig. 11): the flow ``f_t`` on the meridian plane through a knot, for
  the open hand (the hand cage) and a closing one, with the extended hull's section;
- :func:`gamma_isolines` (Fig. B.36): isolines of ``Γ`` around the hull on that plane;
- :func:`closing_law` (Fig. 13): the closing ratio ``ε = exp(-x̃ᵀ Q_f x̃)`` (Eq. (33)) over the
  distance from ``x*`` along each axis of ``{H}``;
- :func:`sections` (Fig. A.33): the planar hull at every knot angle, open and closing.

A plane at angle α holds the points ``(ρ cos α, ρ sin α, x3)``; negative ``ρ`` is the
opposite half plane, α + π. Lengths in metres.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from fingerflow._checks import FloatArray
from fingerflow.controller import FingerFlow
from fingerflow.fingers import closing_ratio, finger_targets

CLOSING = 0.6  # ε of the "closing hand" panels
FORMATS = ("png", "svg")


def _plane(alpha: float, n: int = 121) -> tuple[FloatArray, FloatArray, FloatArray]:
    rho, x3 = np.meshgrid(np.linspace(-0.3, 0.3, n), np.linspace(-0.25, 0.35, n))
    pts = np.stack([rho * np.cos(alpha), rho * np.sin(alpha), x3], axis=-1).reshape(-1, 3)
    return rho, x3, pts


def _hands(ff: FingerFlow) -> list[tuple[str, FloatArray]]:
    p = ff.params
    return [
        ("open hand (cage)", p.hand_cage),
        (f"closing (ε = {CLOSING})", finger_targets(CLOSING, p.hand_cage, p.power_grasp)),
    ]


def _outline(ax: Axes, ff: FingerFlow, q: FloatArray, alpha: float) -> None:
    hull = ff.hull(q)
    for a, sign in ((alpha, 1.0), (alpha + np.pi, -1.0)):
        line = hull.outline(a % (2 * np.pi))
        ax.fill(sign * line[:, 0], line[:, 1], color="#3a86ff", alpha=0.35, lw=1.0, ec="#1d4ed8")


def _label(ax: Axes, title: str) -> None:
    ax.set_title(title)
    ax.set_xlabel("ρ [m] (negative: α + 180°)")
    ax.set_aspect("equal")


def _titled(fig: Figure, axes: np.ndarray, title: str) -> Figure:
    axes[0].set_ylabel("x3 [m]")
    fig.suptitle(title)
    return fig


def streamlines(ff: FingerFlow, alpha_deg: float = 0.0) -> Figure:
    alpha = np.deg2rad(alpha_deg)
    fig, axes = plt.subplots(1, 2, figsize=(10, 5), sharey=True)
    for ax, (title, q) in zip(axes, _hands(ff), strict=True):
        rho, x3, pts = _plane(alpha)
        v = ff.object_flow_batch(pts, q)
        radial = (v[:, 0] * np.cos(alpha) + v[:, 1] * np.sin(alpha)).reshape(rho.shape)
        vertical = v[:, 2].reshape(rho.shape)
        speed = np.hypot(radial, vertical)
        ax.streamplot(rho, x3, radial, vertical, color=speed, cmap="viridis", density=1.4, linewidth=0.8)
        _outline(ax, ff, q, alpha)
        ax.plot(0.0, ff.attractor[2], "o", color="#ffbe0b", mec="k", ms=7)
        _label(ax, f"{title}, plane α = {alpha_deg:g}°")
    return _titled(fig, axes, "Semi-tangent flow f_t (Fig. 11)")


def gamma_isolines(ff: FingerFlow, alpha_deg: float = 0.0) -> Figure:
    alpha = np.deg2rad(alpha_deg)
    fig, axes = plt.subplots(1, 2, figsize=(10, 5), sharey=True)
    levels = [1.0, 1.5, 2.0, 4.0, 8.0, 16.0, 32.0, 64.0, 150.0]
    for ax, (title, q) in zip(axes, _hands(ff), strict=True):
        rho, x3, pts = _plane(alpha, 161)
        gamma = ff.hull(q).gamma(pts).reshape(rho.shape)
        lines = ax.contour(rho, x3, gamma, levels=levels, cmap="plasma")
        ax.clabel(lines, fontsize=7, fmt="%g")
        ax.contourf(rho, x3, gamma, levels=[0.0, 1.0], colors=["#3a86ff"], alpha=0.35)
        _label(ax, f"Γ, {title}, α = {alpha_deg:g}°")
    return _titled(fig, axes, "Distance function Γ around the extended hull (Fig. B.36)")


def closing_law(ff: FingerFlow) -> Figure:
    fig, ax = plt.subplots(figsize=(6, 4))
    d = np.linspace(0.0, 0.3, 301)
    gain = ff.params.finger_gain
    for axis, name in enumerate(("x1", "x2", "x3")):
        error = np.zeros((len(d), 3))
        error[:, axis] = d
        ax.plot(d, closing_ratio(error, gain), label=f"along {name} (Q_f = {gain[axis]:g} 1/m²)")
    ax.set_xlabel("distance from x* [m]")
    ax.set_ylabel("ε")
    ax.set_ylim(0, 1.05)
    ax.grid(alpha=0.3)
    ax.legend()
    ax.set_title("Closing law ε = exp(-x̃ᵀ Q_f x̃) (Eq. (33), Fig. 13)")
    return fig


def sections(ff: FingerFlow) -> Figure:
    knots = ff.params.hull.knots
    cols = 4
    rows = int(np.ceil(len(knots) / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(3.2 * cols, 3.2 * rows), sharex=True, sharey=True)
    hands = _hands(ff)
    for ax, knot in zip(np.ravel(axes), knots, strict=False):
        for (title, q), colour in zip(hands, ("#1d4ed8", "#e76f51"), strict=True):
            line = ff.hull(q).outline(knot.alpha)
            ax.plot(line[:, 0], line[:, 1], color=colour, lw=1.2, label=title)
        ax.plot(0.0, ff.attractor[2], "o", color="#ffbe0b", mec="k", ms=5)
        ax.set_title(f"{knot.name}, α = {np.rad2deg(knot.alpha):g}°", fontsize=9)
        ax.set_aspect("equal")
    for ax in np.ravel(axes)[len(knots) :]:
        ax.axis("off")
    np.ravel(axes)[0].legend(fontsize=7)
    fig.suptitle("Planar hull at the knot angles, ρ [m] against x3 [m] (Fig. A.33)")
    return fig


FIGURES = {
    "streamlines": streamlines,
    "gamma": gamma_isolines,
    "closing": closing_law,
    "sections": sections,
}


def save(fig: Figure, out: Path, name: str, formats: tuple[str, ...] = FORMATS) -> list[Path]:
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for fmt in formats:
        path = out / f"{name}.{fmt}"
        fig.savefig(path, dpi=110, bbox_inches="tight")
        paths.append(path)
    plt.close(fig)
    return paths


def draw(ff: FingerFlow, names: list[str], out: Path, formats: tuple[str, ...] = FORMATS) -> list[Path]:
    """Draw the named figures (``FIGURES``) into ``out``."""
    paths: list[Path] = []
    for name in names:
        if name not in FIGURES:
            raise ValueError(f"figure must be one of {list(FIGURES)}, got {name!r}")
        paths += save(FIGURES[name](ff), out, name, formats)
    return paths
