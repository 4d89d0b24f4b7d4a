"""``run(config, out) -> Report``: seed 003's experiments (its Figs. 4–7 and the
spec's checks B–E), as the registry runs it.

:class:`RunConfig` holds the options; :func:`run` runs
:func:`bioavoid.systems.car.runner.run_experiment` (which writes ``out/results.json``,
``outcomes.csv`` and the plots) and returns the headline figures beside the
report's claims, which are qualitative (spec 003 §6): the numeric gates are this
project's.

This module imports nothing heavy at import time, so the CLI can build its options
from :class:`RunConfig` without loading MuJoCo.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from bioavoid.config import option
from bioavoid.errors import ConfigError
from bioavoid.evaluation.report import Figure, Report

__all__ = ["CITATION", "PAPER", "REPLAYS", "TARGETS", "RunConfig", "figures", "run"]

#: Registry key of seed 003 (the report names no authors: its code repository
#: sriharis123/DynamicObstacleAvoidance-RL, 2022).
CITATION = "sriharis2022"
#: Seed 003's claims (§V).
PAPER: dict[str, str] = {
    "open": "the agent consistently reaches the goal without obstacles",
    "static": "avoids the static obstacle in some configurations; local minima (circling) "
    "after passing it",
    "moving": "avoids the moving obstacle in specific configurations; fails when it changes",
}
#: The authors' five figure scenarios with the weights that replay them and the
#: outcome (steps, tolerance) spec 003 §6 lists; None: any outcome but the goal.
REPLAYS: dict[str, tuple[str, str, int | None, int]] = {
    "ex_static_no_obs_success": ("static_starting", "goal", 43, 2),
    "ex_static_obs_success": ("static_starting", "goal", 72, 3),
    "ex_static_obs_fail": ("static_starting", "not goal", None, 0),
    "ex_dynamic_obstacle_success": ("dynamic_obs", "goal", 43, 2),
    "ex_dynamic_obstacle_fail": ("dynamic_obs", "not goal", None, 0),
}
#: The policies of the summary table: bioavoid's, the authors' recipe trained here,
#: and the authors' own weights for the no-obstacle and static figures.
HEADLINE = ("bioavoid", "authors", "authors_static_starting")
#: bioavoid's own targets: the goal share on random starts, per condition.
TARGETS = {"open": 0.9, "static": 0.8, "moving": 0.7}


def _check(name: str, ok: bool, message: str) -> None:
    if not ok:
        raise ConfigError(name, message)


@dataclass(frozen=True)
class RunConfig:
    """Seed 003 §V: the authors' weights replayed on their five figure scenarios;
    bioavoid's policy, the policies trained from scratch with the authors' recipe and
    the authors' own weights, greedy, on ``starts`` seeded random scenarios of each
    condition (no obstacle, static, moving) on the kinematic engine, and bioavoid's
    policy on the MuJoCo engine too; the shipped policies unless ``policies``."""

    seed: int = option(0, "evaluation seed (the random scenarios drawn), 0-999")
    starts: int = option(100, "random starts per condition", metavar="N")
    time_limit: int = option(400, "steps before a random start times out", metavar="N")
    mujoco: bool = option(True, "skip the MuJoCo engine's evaluation")
    policies: str | None = option(
        None, "folder of car_<recipe>_s<seed>.npz policies and manifests (default: shipped)",
        metavar="DIR",
    )  # fmt: skip
    plots: bool = option(True, "skip the PNG plots")
    video: bool = option(
        False, "write car_static.mp4: bioavoid's policy on the first static start, MuJoCo"
    )

    def __post_init__(self) -> None:
        _check("seed", 0 <= self.seed < 1000, f"expected 0 ≤ seed < 1000, got {self.seed}")
        _check("starts", 1 <= self.starts <= 10_000, f"must be in 1..10000, got {self.starts}")
        _check("time_limit", self.time_limit >= 1, f"must be ≥ 1, got {self.time_limit}")


def _share(block: dict[str, Any]) -> str:
    lo, hi = block["goal_ci95"]
    return f"{block['goal']}/{block['n']} goal [{100 * lo:.0f}–{100 * hi:.0f} %]"


def figures(results: dict[str, Any]) -> list[Figure]:
    """The headline figures of a car ``results.json`` beside seed 003's claims."""
    out: list[Figure] = []
    replay = results["replay"]
    passed = sum(r["as_listed"] for r in replay.values())
    out.append(Figure(
        "replay", "authors' weights on their 5 figure scenarios",
        {"as_listed": passed, "n": len(replay)},
        f"{passed}/{len(replay)} as spec 003 lists ("
        + ", ".join(f"{r['outcome']} {r['steps']}" for r in replay.values()) + ")",
        "goal in 43, 72, 43 steps; two fails", "Figs. 4–7",
    ))  # fmt: skip
    training = results.get("training", {}).get("authors")
    if training:
        out.append(Figure(
            "authors_training", "authors' recipe from scratch: greedy goal on Fig. 4",
            {"seeds": training["seeds_goal"], "n": training["n_seeds"]},
            f"{training['seeds_goal']}/{training['n_seeds']} seeds",
            PAPER["open"], "consistently",
        ))  # fmt: skip
    for preset, blocks in results["policies"].items():
        if preset not in HEADLINE:
            continue  # in results.json and the system's table
        for condition, block in blocks.items():
            target = TARGETS[condition] if preset == "bioavoid" else None
            out.append(Figure(
                f"{preset}_{condition}", f"{preset} policy, random starts, {condition}",
                {k: block[k] for k in ("n", "goal", "collision", "timeout", "circling",
                                       "goal_ci95")},
                _share(block) + f", {block['collision']} coll., {block['circling']} circling",
                PAPER[condition] if target is None else f"target ≥ {100 * target:.0f} % goal",
                PAPER[condition] if target is None else f"≥ {100 * target:.0f} % (bioavoid)",
            ))  # fmt: skip
    for engine, presets in results.get("engine_transfer", {}).items():
        for preset, blocks in presets.items():
            for condition, block in blocks.items():
                out.append(Figure(
                    f"{engine}_{preset}_{condition}",
                    f"{preset} policy on {engine}, {condition}",
                    {k: block[k] for k in ("n", "goal", "collision", "timeout", "circling")},
                    _share(block) + f", {block['collision']} coll.",
                    None, "—",
                ))  # fmt: skip
    return out


def run(
    config: RunConfig,
    out: Path,
    *,
    workers: int | None = None,
    progress: bool = True,
    log: Callable[[str], None] | None = None,
) -> Report:
    """Run seed 003's experiments with ``config`` and write the report folder ``out``
    (:mod:`bioavoid.systems.car.runner`)."""
    from bioavoid.systems.car import runner

    results = runner.run_experiment(config, Path(out), workers=workers, progress=progress)
    return Report.from_results(
        "car", CITATION, figures(results), results, runner.format_table(results), Path(out)
    )
