"""The car report's plots: trajectories over the arena like the report's Figs. 4–7
(the obstacles, the goal's 2 m disc, a path coloured by its outcome), and the
learning curves (return and goal share per block of episodes, by seed)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from bioavoid.systems.car.scenario import Scenario

__all__ = ["OUTCOME_COLOURS", "plot_learning_curves", "plot_trajectories"]

#: The colour of a path by its outcome.
OUTCOME_COLOURS = {"goal": "#1b7837", "collision": "#b2182b", "timeout": "#e08214"}


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _rectangle(ax: Any, cx: float, cy: float, dx: float, dy: float, angle_deg: float,
               **style: Any) -> None:  # fmt: skip
    a = math.radians(angle_deg)
    c, s = math.cos(a), math.sin(a)
    corners = np.array([[-dx, -dy], [dx, -dy], [dx, dy], [-dx, dy], [-dx, -dy]]) / 2.0
    xy = corners @ np.array([[c, s], [-s, c]]) + (cx, cy)
    ax.plot(xy[:, 0], xy[:, 1], **style)


def _arena(ax: Any, scenario: Scenario, end: npt.NDArray[np.float64] | None) -> None:
    """The scenario's obstacles at the start (grey) and, for moving ones, where
    they were at the end (dashed); the goal's disc."""
    from matplotlib.patches import Circle

    for k, o in enumerate(scenario.obstacles):
        _rectangle(ax, o.centroid_x, o.centroid_y, o.dx, o.dy, o.orientation, color="#444444",
                   lw=2.0 if min(o.dx, o.dy) == 0 else 1.2)  # fmt: skip
        if o.moving and end is not None:
            _rectangle(ax, end[k, 0], end[k, 1], o.dx, o.dy, math.degrees(end[k, 4]),
                       color="#444444", lw=1.0, ls="--")  # fmt: skip
    gx, gy = scenario.goal
    ax.add_patch(Circle((gx, gy), 2.0, color="#2166ac", alpha=0.35, lw=0))
    ax.plot(gx, gy, "*", color="#2166ac", ms=9)
    a = scenario.area
    ax.set_xlim(a.x_min - 2, a.x_max + 2)
    ax.set_ylim(a.y_min - 2, a.y_max + 2)
    ax.set_aspect("equal")


def plot_trajectories(panels: Sequence[dict[str, Any]], path: Path, *, columns: int = 3) -> None:
    """One panel a dict: ``title`` and ``runs``, a list of (poses (T, 3), outcome,
    obstacles at the end or None, scenario); the first run's arena is drawn, each
    run's start a dot, its path coloured by outcome."""
    plt = _pyplot()
    rows = max(1, math.ceil(len(panels) / columns))
    cols = min(columns, max(1, len(panels)))
    fig, axes = plt.subplots(rows, cols, figsize=(4.6 * cols, 2.7 * rows), squeeze=False)
    for ax in axes.flat[len(panels) :]:
        ax.axis("off")
    for ax, panel in zip(axes.flat, panels, strict=False):
        _, _, end, scenario = panel["runs"][0]
        _arena(ax, scenario, end)
        for poses, outcome, _, _ in panel["runs"]:
            p = np.asarray(poses)
            colour = OUTCOME_COLOURS.get(outcome, "k")
            ax.plot(p[:, 0], p[:, 1], color=colour, lw=1.1)
            ax.plot(p[0, 0], p[0, 1], "o", color=colour, ms=3)
        ax.set_title(panel["title"], fontsize=8)
        ax.tick_params(labelsize=7)
    handles = [plt.Line2D([], [], color=c, label=o) for o, c in OUTCOME_COLOURS.items()]
    fig.legend(handles=handles, loc="lower center", ncol=3, fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, 0.04, 1, 1))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_learning_curves(records: Sequence[dict[str, Any]], path: Path, *, title: str) -> None:
    """Mean return and goal share per block of episodes (the records' ``curve``
    rows: first episode, return, goal share), one thin line a seed, their median
    bold and their range shaded."""
    plt = _pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(9.0, 3.2))
    for col, (ax, label) in enumerate(zip(axes, ("mean return", "goal share"), strict=True)):
        curves = [np.asarray(r["curve"], dtype=np.float64) for r in records if r["curve"]]
        for r, c in zip(records, curves, strict=False):
            ax.plot(c[:, 0], c[:, 1 + col], lw=0.8, alpha=0.6, label=f"seed {r['seed']}")
        n = min((len(c) for c in curves), default=0)
        if n and len(curves) > 1:
            stack = np.array([c[:n, 1 + col] for c in curves])
            x = curves[0][:n, 0]
            ax.fill_between(x, stack.min(0), stack.max(0), color="k", alpha=0.12, lw=0)
            ax.plot(x, np.median(stack, 0), color="k", lw=1.6, label="median")
        ax.set_xlabel("episode")
        ax.set_ylabel(label)
    axes[1].set_ylim(-0.02, 1.02)
    axes[1].legend(fontsize=7)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
