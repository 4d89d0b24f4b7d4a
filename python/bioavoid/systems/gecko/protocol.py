"""``run(config, out) -> Report``: seed 004's locomotion (part 1): the open-loop
crawl of its Fig. 18, the CPG signals of §4.4 (Figs. 16–17) measured on the servos,
and the turning and speed calibration that closing the loop needs (spec 004 §8 E).

:class:`RunConfig` holds the options; :func:`run` runs
:func:`bioavoid.systems.gecko.runner.run_experiment` (which writes
``out/results.json``, ``calibration.csv``, ``crawl.csv`` and the plots) and returns
the headline figures beside the paper's statements. The paper reports no speed,
drift or contact measurement: the numeric gates are this project's (spec 004 §8).

This module imports nothing heavy at import time.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from bioavoid.config import option
from bioavoid.errors import ConfigError
from bioavoid.evaluation.report import Figure, Report

__all__ = ["CITATION", "PAPER", "TARGETS", "RunConfig", "figures", "run"]

#: Registry key of seed 004 (Xiang, Honarvar Shakibaei Asli & Ji, Electronics 2026).
CITATION = "xiang2026"
#: Seed 004's statements (§4.4, Figs. 16–18).
PAPER: dict[str, str] = {
    "crawl": "straight-line crawl on a horizontal platform, smooth (Fig. 18); no speed given",
    "cpg": "1 Hz, LF–RH and RF–LH in phase, π between pairs, spine ±15/10/8° with π/2 lags",
    "duty": "support phase about 60 % of the cycle (Fig. 17)",
    "turning": "none reported (eqs. (8)–(10) proposed only)",
}
#: This project's gates (issue and spec 004 §8 D–E).
TARGETS = {
    "heading_drift_deg_per_m": 10.0,
    "lateral_drift_share": 0.10,
    "duty_factor": (0.5, 0.7),
    "frequency_tolerance": 0.005,
    "phase_tolerance_rad": 0.05,
    "spine_tolerance_deg": 0.3,
    "speed_vs_frequency": 0.15,
    "real_time_factor": 10.0,
}


def _check(name: str, ok: bool, message: str) -> None:
    if not ok:
        raise ConfigError(name, message)


@dataclass(frozen=True)
class RunConfig:
    """Seed 004's crawl of ``crawl_s`` seconds on flat ground, open loop, and the
    calibration crawls of ``calibration_s`` seconds each: every steering input alone
    (Δφ of eq. (10), knee asymmetry, spine bias) and the frequencies 0.5–1.0 Hz
    (eq. (9)), or every combination of the three inputs with ``full_grid``; then the
    closed loop on the obstacle course (``loop``): ``trials`` seeded trials of the
    open loop and of the loop with the ground-truth and with the learned detector
    (``detector_model``), ``variant_trials`` of each variant and ablation; and the
    learned detector measured on ``detector_images`` images of its held-out split."""

    crawl_s: float = option(60.0, "length of the open-loop crawl (s)", metavar="S")
    calibration_s: float = option(20.0, "length of each calibration crawl (s)", metavar="S")
    calibration: bool = option(True, "skip the turning and speed calibration")
    full_grid: bool = option(
        False,
        "calibrate every combination of Δφ × knee asymmetry × "
        "spine bias (105 crawls) instead of each input alone",
    )
    loop: bool = option(True, "skip the closed-loop trials on the obstacle course")
    trials: int = option(50, "trials of the open and the closed loop (single obstacle)",
                         metavar="N")  # fmt: skip
    variant_trials: int = option(
        10,
        "trials of each variant and ablation (two obstacles, "
        "a moving one; spine bend; frequency only)",
        metavar="N",
    )
    detector_model: str | None = option(
        None, "YOLO ONNX file of the learned-detector loop (default: the shipped one)",
        metavar="FILE",
    )  # fmt: skip
    detector_images: int = option(
        200, "held-out test images to measure the detector on (0: none)", metavar="N"
    )
    video: bool = option(
        False, "write gecko_loop_video.mp4: the head camera with the learned detector's boxes"
    )
    plots: bool = option(True, "skip the PNG plots")

    def __post_init__(self) -> None:
        _check("detector_images", isinstance(self.detector_images, int)
               and 0 <= self.detector_images <= 100_000,
               f"must be in 0..100000, got {self.detector_images!r}")  # fmt: skip
        for name in ("trials", "variant_trials"):
            value = getattr(self, name)
            _check(name, isinstance(value, int) and 1 <= value <= 1000,
                   f"must be in 1..1000, got {value!r}")  # fmt: skip
        for name in ("crawl_s", "calibration_s"):
            value = getattr(self, name)
            _check(name, isinstance(value, int | float) and 2.0 <= value <= 3600.0,
                   f"must be in [2, 3600] s, got {value!r}")  # fmt: skip


def figures(results: dict[str, Any]) -> list[Figure]:
    """The headline figures of a gecko ``results.json`` beside seed 004's statements."""
    c, cpg = results["crawl"], results["cpg"]
    out = [
        Figure(
            "crawl", f"open-loop crawl, {c['duration_s']:.0f} s",
            {k: c[k] for k in ("fell", "distance_m", "speed_m_s", "heading_drift_deg_per_m",
                               "lateral_drift_share")},
            f"{'fell' if c['fell'] else 'upright'}, {c['distance_m']:.2f} m, "
            f"{100 * c['speed_m_s']:.1f} cm/s, {c['heading_drift_deg_per_m']:.1f}°/m, "
            f"lateral {100 * c['lateral_drift_share']:.0f} %",
            PAPER["crawl"], "straight, no numbers",
        ),
        Figure(
            "duty", "duty factor from foot contacts",
            {"duty_factor": c["duty_factor"],
             "diagonal_support_violations": c["diagonal_support_violations"],
             "girdle_feet_off_floor": c["girdle_feet_off_floor"], "samples": c["samples"]},
            ", ".join(f"{k} {v:.2f}" for k, v in c["duty_factor"].items())
            + f"; unsupported swing {c['diagonal_support_violations']}/{c['samples']}",
            PAPER["duty"], "≈ 0.60",
        ),
        Figure(
            "cpg", "CPG from the servo targets",
            {"frequency_hz": cpg["frequency_hz"],
             "spine_amplitude_deg": cpg["spine_amplitude_deg"],
             "knee_phase_difference_rad": cpg["targets"]["knee_phase_difference_rad"]},
            f"{min(cpg['targets']['frequency_hz'].values()):.3f} Hz, spine "
            + "/".join(f"{a:.1f}" for a in cpg["spine_amplitude_deg"]) + "°",
            PAPER["cpg"], "1 Hz, ±15/10/8°",
        ),
    ]  # fmt: skip
    for key, t in results.get("turning", {}).items():
        out.append(Figure(
            f"turn_{key}", f"yaw rate from {key} alone",
            t, f"{t['yaw_rate_deg_s_at_min']:+.1f} / {t['yaw_rate_deg_s_at_max']:+.1f} °/s",
            PAPER["turning"], "—",
        ))  # fmt: skip
    for label, b in results.get("loop", {}).items():
        lo, hi = b["success_ci95"]
        target = {
            "paper/gt-single": "≥ 80 % success, ≤ 10 % collisions",
            "open/single": "≥ 80 % collide",
            "paper/learned-single": "within 10 points of paper/gt-single",
        }.get(label, "—")
        out.append(Figure(
            f"loop_{label}", f"loop {label}",
            {k: b[k] for k in ("n", "successes", "success_ci95", "collisions", "falls")},
            f"{b['successes']}/{b['n']} success [{100 * lo:.0f}–{100 * hi:.0f} %], "
            f"{b['collisions']} collided",
            "proposed only (the loop was never run)", target,
        ))  # fmt: skip
    if "detector" in results:
        d = results["detector"]
        out.append(Figure(
            "detector", f"learned detector on {d['images']} held-out images",
            {k: d[k] for k in ("map50", "map50_95", "best_f1", "best_f1_conf", "latency_ms")},
            f"mAP@0.5 {d['map50']:.3f}, mAP@0.5:0.95 {d['map50_95']:.3f}, "
            f"{d['latency_ms']:.1f} ms/frame",
            {"map50": 0.979, "best_f1": 0.97, "best_f1_conf": 0.573,
             "v5n": {"map50": 0.96, "map50_95": 0.78}},
            "v5l 0.979 (max F1 0.97 at 0.573); v5n 0.96 / 0.78; gate ≥ 0.95 / ≥ 0.75, ≤ 10 ms",
        ))  # fmt: skip
    if "speed_fit" in results:
        dev = results["speed_fit"]["max_deviation"]
        out.append(Figure(
            "speed_vs_frequency", "speed ∝ frequency, 0.5–1.0 Hz", results["speed_fit"],
            f"largest deviation {100 * dev:.0f} %", None, "—",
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
    """Run seed 004's locomotion experiments with ``config`` and write the report
    folder ``out`` (:mod:`bioavoid.systems.gecko.runner`)."""
    from bioavoid.systems.gecko import runner

    results = runner.run_experiment(config, Path(out), workers=workers, progress=progress)
    return Report.from_results(
        "gecko", CITATION, figures(results), results, runner.format_table(results), Path(out)
    )
