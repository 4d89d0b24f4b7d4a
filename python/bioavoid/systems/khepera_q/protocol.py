"""``run(config, out) -> Report``: seed 002 §V (Figs. 8–11) on the MuJoCo Khepera II,
as the registry runs it.

:class:`RunConfig` holds the experiment's options; :func:`run` runs
:func:`bioavoid.systems.khepera_q.runner.run_experiment` (which writes
``out/results.json``, ``runs.csv`` and the plots) and returns the headline figures
beside the paper's, which reports trajectories and no numbers (spec 002 §6): every
numeric gate here is this project's reading of the figures.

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
from bioavoid.systems.khepera_q.train import CONTROLLER_NAMES

__all__ = ["CITATION", "PAPER", "RunConfig", "figures", "run"]

#: Registry key of seed 002 (Ganapathy & Lui, FAME 2008).
CITATION = "ganapathy2008"
#: Seed 002's claims (§V, Figs. 8–11).
PAPER: dict[str, str] = {
    "A": "successfully demonstrated an obstacle avoidance behavior",
    "B": "the robot travels following the position of the walls",
    "C": "learns to avoid walls through the visual input; side collisions remain; "
    "the 64 raw pixels do not generalize",
    "D": "keeps safe from side collisions and stays away from black objects; "
    "superior to the vision-based controller",
    "learning_time": "the learning time of each randomly initialised network differs significantly",
}


def _check(name: str, ok: bool, message: str) -> None:
    if not ok:
        raise ConfigError(name, message)


@dataclass(frozen=True)
class RunConfig:
    """Seed 002 §V: for each controller, greedy runs of ``steps`` control steps from the
    fixed start of the training maze (a collision resets the robot there), one run a
    network of the ``seeds`` learnt ones; the learning statistics of those networks;
    the shipped networks unless ``train``."""

    seed: int = option(0, "evaluation seed (the IR noise of the greedy runs), 0-999")
    controllers: tuple[str, ...] = option(
        CONTROLLER_NAMES, "controllers to evaluate", choices=CONTROLLER_NAMES, metavar="C"
    )
    seeds: int = option(5, "networks per controller (learning seeds 0..N-1)", metavar="N")
    steps: int = option(3000, "greedy control steps a run", metavar="N")
    train: bool = option(
        False, "learn the networks now (the shipped recipe) instead of loading the shipped ones"
    )
    plots: bool = option(True, "skip the PNG plots")

    def __post_init__(self) -> None:
        _check("seed", 0 <= self.seed < 1000, f"expected 0 ≤ seed < 1000, got {self.seed}")
        _check("controllers", len(self.controllers) > 0, "must name at least one controller")
        for c in self.controllers:
            _check(
                "controllers",
                c in CONTROLLER_NAMES,
                f"expected each of {CONTROLLER_NAMES}, got {c!r}",
            )
        _check("controllers", len(set(self.controllers)) == len(self.controllers), "repeated")
        _check("seeds", 1 <= self.seeds <= 20, f"must be in 1..20, got {self.seeds}")
        _check("steps", self.steps >= 1, f"must be ≥ 1, got {self.steps}")


def figures(results: dict[str, Any]) -> list[Figure]:
    """The headline figures of a khepera-q ``results.json`` beside seed 002's claims."""
    out: list[Figure] = []
    ctrl = results["controllers"]
    for name, block in ctrl.items():
        n = block["n_seeds"]
        free = block["seeds_collision_free"]
        passing = block["seeds_passing"]
        measured = {
            "seeds_passing": passing,
            "seeds_collision_free": free,
            "n_seeds": n,
            "collisions_per_3000": block["collisions_per_3000"],
        }
        text = (
            f"{passing}/{n} nets avoid and move, {free}/{n} collision-free; "
            f"{block['collisions_per_3000']:.1f} collisions"
        )
        if name == "B":
            measured["band_fraction"] = block["band_fraction"]
            text += f"; band {100 * block['band_fraction']:.0f} %"
        if name == "C" and block.get("side_collision_share") is not None:
            measured["side_collision_share"] = block["side_collision_share"]
            text += f"; {100 * block['side_collision_share']:.0f} % on the side"
        out.append(
            Figure(
                f"controller_{name}",
                f"controller {name} ({block['label']})",
                measured,
                text,
                PAPER.get(name.rstrip("64"), None),
                "behaviour shown, no numbers",
            )
        )
    return out


def run(
    config: RunConfig,
    out: Path,
    *,
    workers: int | None = None,
    progress: bool = True,
    log: Callable[[str], None] | None = None,
) -> Report:
    """Run seed 002 §V with ``config`` and write the report folder ``out``
    (:mod:`bioavoid.systems.khepera_q.runner`)."""
    from bioavoid.systems.khepera_q import runner

    results = runner.run_experiment(config, Path(out), workers=workers, progress=progress)
    return Report.from_results(
        "khepera-q", CITATION, figures(results), results, runner.format_table(results), Path(out)
    )
