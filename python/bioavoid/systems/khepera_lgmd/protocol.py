"""``run(config, out) -> Report``: seed 001 §III (Figs. 3–5) on the Khepera, as the
registry runs it.

:class:`RunConfig` holds the experiment's options (defaults in one place); :func:`run`
runs :func:`bioavoid.systems.khepera_lgmd.runner.run_experiment` (which writes
``out/results.json``, ``frames.csv`` and the plots) and returns the headline figures
beside the paper's: the 5 corridor trials, the seeded variants (Wilson 95 %
intervals), the hand's turn right then left, and the frames where the commands leave
(u0, u0) without it.

This module imports nothing heavy at import time, so the CLI can build its options
from :class:`RunConfig` without loading MuJoCo.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from bioavoid.config import option
from bioavoid.errors import ConfigError
from bioavoid.evaluation.report import Figure, Report
from bioavoid.evaluation.stats import success_interval_text

__all__ = ["CITATION", "MAX_SEED", "PAPER", "SUMMATIONS", "RunConfig", "figures", "run"]

#: Registry key of seed 001 (Yue & Rind; the year is not printed, see docs).
CITATION = "yue2009"
#: The S-layer forms of seed 001 eq. (3) (:class:`bioavoid.LgmdParams` ``summation``).
SUMMATIONS = ("canonical", "rectified", "literal")
#: Experiment seeds: each names 1000 corridor variants (world seeds).
MAX_SEED = 1000
#: Seed 001's claims (§III, Figs. 3–5); it gives no numbers beyond the trial count.
PAPER: dict[str, Any] = {
    "paper_trials": {"n": 5, "claim": "5 trials, reasonable paths between the blocks"},
    "hand": "turns right in the first part of the journey, back left in the last half",
    "no_hand": "the wheel speeds differ from (6, 6) especially around frames 10 to 30",
    "optic_flow": "faster optical flow gives stronger excitation and bigger turning speed",
}


def _check(name: str, ok: bool, message: str) -> None:
    if not ok:
        raise ConfigError(name, message)


@dataclass(frozen=True)
class RunConfig:
    """Seed 001 §III on the MuJoCo Khepera: the paper's 5 corridor trials (2 from the
    west entrance, 3 from the east, 8 s each) and ``trials`` seeded corridor variants
    for every summation form of eq. (3); the hand / no-hand pair of Figs. 4–5; a K_c
    sweep and a u0 sweep (eqs. (8)–(10)) on the first ``sweep_variants`` variants
    (:attr:`n_sweep`)."""

    seed: int = option(0, "experiment seed: corridor variants and start jitter, 0-999")
    trials: int = option(50, "seeded corridor variants per summation form")
    summation: str = option(
        "canonical",
        "S layer of the hand trials and sweeps: canonical S = P - W_I*I (default), "
        "rectified |P| - W_I*|I|, literal (P - I)*W_I (eq. (3) as printed)",
        choices=SUMMATIONS,
    )
    compare_summations: bool = option(
        True, "skip the corridor runs of the two other summation forms"
    )
    kc: tuple[float, ...] = option(
        (5.0, 10.0, 15.0, 25.0, 40.0), "K_c values of the gain sweep (eq. (8))", metavar="K"
    )
    u0: tuple[float, ...] = option(
        (4.0, 6.0, 8.0), "u0 values of the speed sweep (eqs. (9)-(10))", metavar="U"
    )
    # 20, not all 50: the whole run then fits 90 s on 2 cores (each of the six sweep
    # points off the defaults costs as much as a summation form's 50 variants).
    sweep_variants: int = option(
        20,
        "corridor variants the sweeps run on: the first N of --trials (N >= --trials: all)",
        metavar="N",
    )
    plots: bool = option(True, "skip the PNG plots")

    def __post_init__(self) -> None:
        _check(
            "seed", 0 <= self.seed < MAX_SEED, f"expected 0 ≤ seed < {MAX_SEED}, got {self.seed}"
        )
        _check("trials", self.trials >= 0, f"must be ≥ 0, got {self.trials}")
        _check(
            "summation",
            self.summation in SUMMATIONS,
            f"expected one of {SUMMATIONS}, got {self.summation!r}",
        )
        for name, values, high in (("kc", self.kc, 100.0), ("u0", self.u0, 14.0)):
            _check(name, len(values) > 0, "must name at least one value")
            for v in values:
                _check(
                    name,
                    math.isfinite(v) and 0.0 < v <= high,
                    f"each value must be in (0, {high}], got {v}",
                )
        _check(
            "sweep_variants", self.sweep_variants >= 0, f"must be ≥ 0, got {self.sweep_variants}"
        )

    @property
    def n_sweep(self) -> int:
        """Variants the sweeps run on."""
        return min(self.trials, self.sweep_variants)


def _rate(block: dict[str, Any]) -> tuple[dict[str, Any], str]:
    s, n = block["successes"], block["n"]
    return (
        {"successes": s, "n": n, "ci95": block.get("success_rate_ci95")},
        f"{s}/{n} " + success_interval_text(s, n) if n else "—",
    )


def figures(results: dict[str, Any]) -> list[Figure]:
    """The headline figures of a khepera-lgmd ``results.json`` beside seed 001's."""
    out: list[Figure] = []
    default = results["summation"]
    corridor = results["corridor"]
    measured, text = _rate(corridor["paper_trials"])
    out.append(
        Figure(
            "corridor_paper_trials",
            f"corridor, the 5 trials ({default})",
            measured,
            text,
            {"n": 5, "successes": 5, "note": "implied, not stated"},
            "5 reasonable paths (5/5 implied)",
        )
    )
    for summation, block in corridor["by_summation"].items():
        v = block["variants"]
        if not v["n"]:
            continue
        measured, text = _rate(v)
        out.append(
            Figure(
                f"corridor_variants_{summation}",
                f"corridor, {v['n']} variants ({summation})",
                {**measured, "collisions": v["collisions"]},
                text + f", {v['collisions']} collisions",
                None,
                "— (not run)",
            )
        )
    hand = results["hand"]
    out.append(
        Figure(
            "hand",
            "hand: mean e, 1st / 2nd half",
            {
                "e_first_half_mean": hand["e_first_half_mean"],
                "e_second_half_mean": hand["e_second_half_mean"],
                "final_distance_m": hand["final_distance_m"],
            },
            f"{hand['e_first_half_mean']:+.4f} / {hand['e_second_half_mean']:+.4f}, "
            f"ends {hand['final_distance_m'] * 100:.1f} cm from no-hand",
            PAPER["hand"],
            "> 0 (right) / < 0 (back left)",
        )
    )
    nh = results["no_hand"]
    first, last = nh["deviating_frames"]
    span = "none" if first is None else f"{first}–{last}"
    out.append(
        Figure(
            "no_hand",
            "no hand: frames off (u0, u0)",
            {"deviating_frames": [first, last], "share_in_10_30": nh["share_in_10_30"]},
            f"{span} ({nh['n_deviating']} frames, {nh['share_in_10_30']:.0%} in 10–30)",
            PAPER["no_hand"],
            "mainly frames 10–30",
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
    """Run seed 001 §III with ``config`` and write the report folder ``out``
    (:mod:`bioavoid.systems.khepera_lgmd.runner`)."""
    from bioavoid.systems.khepera_lgmd import runner

    results = runner.run_experiment(config, Path(out), workers=workers, progress=progress)
    return Report.from_results(
        "khepera-lgmd", CITATION, figures(results), results, runner.format_table(results), Path(out)
    )
