"""``run(config, out) -> Report``: seed 000 §4.2 on the hexapod, as the registry runs it.

Resolves the weights of the config's perception, runs the trials and the crawl
(:func:`bioavoid.systems.hexapod.runner.run_experiment`, which writes
``out/results.json``, CSVs and plots) and returns the headline figures beside the
paper's: the LSTM's and the direct mapping's trial successes (Wilson 95 %
intervals) and their crawls' collisions per 100 m (exact Poisson 95 % intervals).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

from bioavoid.errors import ConfigError
from bioavoid.evaluation.report import Figure, Report
from bioavoid.evaluation.stats import collision_rate_text, success_interval_text
from bioavoid.systems.hexapod.config import PERCEPTIONS, RunConfig

__all__ = ["controllers_of", "figures", "resolve_weights", "run"]

CITATION = "cizek2017"


def resolve_weights(config: RunConfig) -> Path:
    """The weights file the run uses: ``config.weights``, or the shipped file of its
    perception. :class:`~bioavoid.errors.ConfigError` (field ``weights``) if it is
    missing, unreadable or not a 2-input, 1-output LSTM (seed 000 §3.3)."""
    from bioavoid._lstm import Lstm
    from bioavoid.systems.hexapod.weights import shipped_weights

    perception = config.perception
    if config.weights is None:
        path = shipped_weights(perception)
        if not path.is_file():
            if not PERCEPTIONS[perception].shipped:
                raise ConfigError(
                    "weights",
                    f"no weights are shipped for perception {perception}; train "
                    f"them with `bioavoid train hexapod --perception {perception} --out DIR` "
                    f"and pass --weights DIR/{PERCEPTIONS[perception].weights}",
                )
            raise ConfigError(
                "weights",
                f"no trained LSTM weights at {path}; run `bioavoid train hexapod "
                f"--perception {perception}` first (or pass --weights PATH)",
            )
    else:
        path = Path(config.weights)
        if not path.is_file():
            raise ConfigError("weights", f"{config.weights}: no such file")
    try:
        model = Lstm.load(path)
    except (OSError, ValueError) as exc:
        raise ConfigError("weights", f"{path}: not a valid LSTM weights file ({exc})") from None
    if model.input_size != 2 or model.output_size != 1:
        raise ConfigError(
            "weights",
            f"{path}: expected a 2-input, 1-output LSTM (seed 000 §3.3), got "
            f"{model.input_size}-{model.hidden_size}-{model.output_size}",
        )
    return path


def controllers_of(config: RunConfig) -> tuple[list[str], list[str]]:
    """(trial controllers, crawl controllers) of ``config.controller``: lstm and direct
    by default, ``all`` adds the privileged expert."""
    if config.controller is None:
        return ["lstm", "direct"], ["lstm", "direct"]
    if config.controller == "all":
        return ["lstm", "direct", "expert"], ["lstm", "direct", "expert"]
    return [config.controller], [config.controller]


def figures(results: dict[str, Any]) -> list[Figure]:
    """The headline figures of a hexapod ``results.json`` beside seed 000 §4.2's."""
    from bioavoid.systems.hexapod.runner import PAPER

    out: list[Figure] = []
    paper_trials = PAPER["trials"]
    for c, t in results["trials"].items():
        paper = paper_trials.get(c)
        if isinstance(paper, dict):
            paper_text = f"{paper['successes']}/{paper['n']} " + success_interval_text(
                paper["successes"], paper["n"]
            )
            paper_value: dict[str, Any] | str | None = {
                "successes": paper["successes"],
                "n": paper["n"],
                "ci95": paper["success_rate_ci95"],
            }
        else:
            paper_value = paper
            paper_text = "unable to cope in clutter" if c == "direct" else "—"
        out.append(
            Figure(
                key=f"trials_{c}",
                label=f"trials, {c}",
                measured={"successes": t["successes"], "n": t["n"], "ci95": t["success_rate_ci95"]},
                measured_text=f"{t['successes']}/{t['n']} "
                + success_interval_text(t["successes"], t["n"]),
                paper=paper_value,
                paper_text=paper_text,
            )
        )
    for c, cr in results["crawl"].items():
        paper = PAPER["crawl"].get(c)
        if paper is not None:
            paper_value = {
                "collisions": paper["collisions"],
                "distance_m": paper["distance_m"],
                "collisions_per_100m": paper["collisions_per_100m"],
                "ci95": paper["collisions_per_100m_ci95"],
            }
            paper_text = collision_rate_text(paper["collisions"], paper["distance_m"]) + " / 100 m"
        else:
            paper_value, paper_text = None, "—"
        out.append(
            Figure(
                key=f"crawl_{c}",
                label=f"crawl, {c}",
                measured={
                    "collisions": cr["collisions"],
                    "distance_m": cr["distance_m"],
                    "collisions_per_100m": cr["collisions_per_100m"],
                    "ci95": cr["collisions_per_100m_ci95"],
                },
                measured_text=collision_rate_text(cr["collisions"], cr["distance_m"])
                + f" / 100 m ({cr['collisions']} in {cr['distance_m']:.1f} m)",
                paper=paper_value,
                paper_text=paper_text,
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
    """Run seed 000 §4.2 with ``config`` and write the report folder ``out``
    (:mod:`bioavoid.systems.hexapod.runner`)."""
    from bioavoid.systems.hexapod import runner

    weights = resolve_weights(config)
    controllers, crawl_controllers = controllers_of(config)
    results = runner.run_experiment(
        out,
        weights=str(weights),
        controllers=controllers,
        crawl_controllers=crawl_controllers,
        trials=config.trials,
        crawl_m=config.crawl_distance_m,
        seed=config.seed,
        workers=workers,
        video=config.video,
        path_m=config.path_m,
        timeout_s=config.timeout_s,
        progress=progress,
        plots=config.plots,
        camera_rate=config.camera_hz,
        perception=config.perception,
        lighting=config.lighting,
        sensor_errors=(config.gyro_error_deg, config.odometry_error),
        lstm_gain=config.lstm_gain,
    )
    wall = results["timing"]["wall_s"]
    return Report(
        system="hexapod",
        citation=CITATION,
        figures=figures(results),
        results=results,
        table=runner.format_table(results),
        out=Path(out),
        files=dict(results["files"]),
        wall_s=float(wall) if wall is not None and math.isfinite(wall) else 0.0,
    )
