"""The khepera-q report's plots: the greedy trajectories over the maze, one panel a
controller (seed 002 Figs. 8–11 draw one path a controller), and the learning
curves (collisions met while learning, by seed)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["plot_learning", "plot_trajectories"]


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_learning(records: Sequence[dict[str, Any]], check_every: int, path: Path) -> None:
    """Collisions per ``check_every`` learning steps against steps, one line a seed,
    one panel a controller; a dot where the network passed its check."""
    plt = _pyplot()
    controllers = list(dict.fromkeys(r["controller"] for r in records))
    fig, axes = plt.subplots(1, len(controllers), figsize=(max(4.5, 3.6 * len(controllers)), 3.2),
                             squeeze=False, sharey=True)  # fmt: skip
    for ax, c in zip(axes[0], controllers, strict=True):
        for r in records:
            if r["controller"] != c:
                continue
            steps = check_every * (1 + np.arange(len(r["collisions"])))
            (line,) = ax.plot(steps, r["collisions"], lw=1.2, label=f"seed {r['seed']}")
            if r["steps_to_learn"] is not None:
                ax.plot(steps[-1], r["collisions"][-1], "o", color=line.get_color())
        ax.set_title(f"controller {c}")
        ax.set_xlabel("learning step")
    axes[0][0].set_ylabel(f"collisions per {check_every} steps")
    axes[0][-1].legend(fontsize=7)
    fig.suptitle("Learning (dot: the greedy check passed, learning stopped)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _maze(ax: Any, layout: dict[str, Any]) -> None:
    from matplotlib.patches import Rectangle

    half = layout["half"]
    ax.add_patch(Rectangle((-half, -half), 2 * half, 2 * half, fill=False, lw=2, color="k"))
    for x0, y0, x1, y1 in layout["walls"]:
        ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, color="#555555", lw=0))
    for x0, y0, x1, y1 in layout["patches"]:
        ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, color="k", lw=2.5))
    ax.set_xlim(-half - 0.02, half + 0.02)
    ax.set_ylim(-half - 0.02, half + 0.02)
    ax.set_aspect("equal")


def plot_trajectories(
    runs: dict[str, dict[str, Any]], layouts: dict[str, dict[str, Any]], path: Path
) -> None:
    """One panel a controller: its greedy path from the start (seed 0's network),
    collisions as red crosses. ``runs[c]`` holds ``path`` ((n, 2) x, y),
    ``collision_xy`` and ``title``; ``layouts[c]`` the maze drawn under it
    (:func:`maze_drawing`)."""
    plt = _pyplot()
    names = list(runs)
    fig, axes = plt.subplots(
        1, len(names), figsize=(max(4.5, 3.6 * len(names)), 3.8), squeeze=False
    )
    for ax, c in zip(axes[0], names, strict=True):
        run = runs[c]
        _maze(ax, layouts[c])
        xy = np.asarray(run["path"], dtype=float)
        # A collision resets the robot to the start: break the line there.
        for seg in run["segments"]:
            ax.plot(xy[seg[0] : seg[1], 0], xy[seg[0] : seg[1], 1], lw=0.8, color="#2171b5")
        if run["collision_xy"]:
            cx, cy = np.asarray(run["collision_xy"]).T
            ax.plot(cx, cy, "x", color="#cb181d", ms=6, mew=1.5)
        ax.plot(xy[0, 0], xy[0, 1], "o", color="k", ms=4)
        ax.set_title(run["title"], fontsize=9)
        ax.set_xticks([])
        ax.set_yticks([])
    fig.suptitle("Greedy runs from the start (x: a collision, then back to the start)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
