"""Seed 004, part 1, as ``bioavoid run gecko`` runs it: the 60 s open-loop crawl
(the paper's Fig. 18 claim), the CPG signals measured from the servo targets and
from the joints reached (§4.4, Figs. 16–17), the turning calibration and the speed
against frequency (spec 004 §8 E). Writes ``results.json``, ``calibration.csv``,
``crawl.csv`` and the plots into the report folder.

Every job is one crawl of :func:`bioavoid.systems.gecko.drive.crawl`, a pure function
of its inputs (the network starts from its fixed initial state, MuJoCo is
deterministic), run on the local process pool.
"""

from __future__ import annotations

import csv
import json
import math
import os
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from bioavoid.evaluation.report import json_default
from bioavoid.perception.detector import NoiseModel
from bioavoid.systems.gecko.avoidance import AvoidanceConfig
from bioavoid.systems.gecko.course import WALL_Y_M
from bioavoid.systems.gecko.loop import CAMERA_HZ, CAMERA_SIZE, TrialConfig

if TYPE_CHECKING:
    from bioavoid._core import HopfNetwork
    from bioavoid.systems.gecko.drive import CrawlResult
    from bioavoid.systems.gecko.protocol import RunConfig

__all__ = [
    "DELTA_PHI",
    "FREQUENCIES_HZ",
    "KNEE_ASYMMETRY",
    "SPINE_BIAS_DEG",
    "Job",
    "calibration_jobs",
    "cpg_signals",
    "format_table",
    "run_experiment",
    "run_job",
    "speed_vs_frequency",
]

#: The calibration's inputs (issue table; spec 004 §8 E): phase offsets Δφ of
#: eq. (10) (rad; positive: the left legs lead), knee asymmetry (the left knees'
#: commands × (1 + a), the right's × (1 − a)) and spine bias (deg; positive bends the
#: trunk behind each spine joint to the left), and the frequencies of eq. (9).
DELTA_PHI = (0.0, math.pi / 12, -math.pi / 12, math.pi / 6, -math.pi / 6, math.pi / 4,
             -math.pi / 4)  # fmt: skip
KNEE_ASYMMETRY = (0.0, 0.3, -0.3)
SPINE_BIAS_DEG = (0.0, 5.0, -5.0, 10.0, -10.0)
FREQUENCIES_HZ = (0.5, 0.6, 0.7, 0.8, 0.9, 1.0)
#: The spine's peak deflections of seed 004 §4.4 (deg), front to back.
SPINE_AMPLITUDES_DEG = (15.0, 10.0, 8.0)
#: The network's frequency (Hz).
CPG_HZ = 1.0


@dataclass(frozen=True)
class Job:
    """One crawl: ``kind`` ("crawl" keeps the traces, "calibration" and "frequency"
    only the summary), its length and the steering inputs; or a closed-loop trial
    (``kind`` "trial", its ``trial`` config and the condition's ``label``); or the
    detector's measurement on test images (``kind`` "detector", the model file as
    ``label``, the dataset's image numbers and seed)."""

    kind: str
    duration_s: float
    delta_phi: float = 0.0
    knee_asym: float = 0.0
    spine_bias_deg: float = 0.0
    frequency_hz: float = CPG_HZ
    trial: TrialConfig | None = None
    label: str = ""
    images: tuple[int, ...] = ()
    dataset_seed: int = 0


def _configure(job: Job) -> Any:
    def configure(network: HopfNetwork) -> None:
        if job.frequency_hz != CPG_HZ:
            network.set_frequency(job.frequency_hz)
        if job.delta_phi:
            # Eq. (10) alone: f(ρ) = 1 at ρ = 0 with no amplitude or frequency gain,
            # so the only change is the left legs' phase +Δφ/2 and the right's −Δφ/2.
            network.modulate("left", 0.0, k_amplitude=np.zeros(len(network)), k_omega=0.0,
                             delta_phi=job.delta_phi)  # fmt: skip

    return configure


def run_job(job: Job) -> dict[str, Any]:
    """Crawl as ``job`` says; its inputs, summary and (for "crawl") its traces; or
    run its trial."""
    from bioavoid.systems.gecko.drive import crawl
    from bioavoid.systems.gecko.loop import run_trial

    if job.kind == "trial":
        assert job.trial is not None
        return {"job": {"kind": "trial", "label": job.label}, "trial": run_trial(job.trial)}
    if job.kind == "detector":
        return _run_detector_job(job)

    result = crawl(job.duration_s, configure=_configure(job), knee_asymmetry=job.knee_asym,
                   spine_bias_deg=job.spine_bias_deg)  # fmt: skip
    out: dict[str, Any] = {"job": asdict(job), "summary": result.summary()}
    if job.kind == "crawl":
        out["result"] = result
    return out


def calibration_jobs(duration_s: float, full_grid: bool) -> list[Job]:
    """The calibration's crawls: each input alone (the others at 0), or with
    ``full_grid`` every combination of the three, then the frequencies."""
    jobs: list[Job] = []
    if full_grid:
        for dp in DELTA_PHI:
            for ka in KNEE_ASYMMETRY:
                for sb in SPINE_BIAS_DEG:
                    jobs.append(Job("calibration", duration_s, dp, ka, sb))
    else:
        jobs += [Job("calibration", duration_s, delta_phi=dp) for dp in DELTA_PHI]
        jobs += [Job("calibration", duration_s, knee_asym=ka) for ka in KNEE_ASYMMETRY[1:]]
        jobs += [Job("calibration", duration_s, spine_bias_deg=sb) for sb in SPINE_BIAS_DEG[1:]]
    jobs += [Job("frequency", duration_s, frequency_hz=f) for f in FREQUENCIES_HZ if f != CPG_HZ]
    return jobs


# -- the closed loop ------------------------------------------------------------------

#: The loop's trials use course seeds from here on; seeds below it were used to choose
#: the controller's parameters (box distance, knee gain, side rule).
EVAL_SEED0 = 1000
#: The conditions: (label, mode, layout); the first three run ``trials`` times, the
#: rest ``variant_trials`` times. "learned" runs the YOLO ONNX detector, the others
#: the ground truth.
LOOP_CONDITIONS = (
    ("open/single", "open", "single"),
    ("paper/gt-single", "paper", "single"),
    ("paper/learned-single", "paper", "single"),
    ("paper/gt-two", "paper", "two"),
    ("paper/gt-moving", "paper", "moving"),
    ("paper/noisy-gt-single", "paper", "single"),
    ("spine/gt-single", "spine", "single"),
    ("frequency/gt-single", "frequency", "single"),
)


def loop_jobs(
    trials: int,
    variant_trials: int,
    t_max_s: float,
    *,
    model: str | None = None,
    video: str | None = None,
) -> list[Job]:
    """The closed loop's trials: every condition of :data:`LOOP_CONDITIONS` on course
    seeds ``EVAL_SEED0``…; the open loop and the frequency-only ablation end at their
    first collision (they do not turn away). The "noisy" ground truth misses and adds
    boxes at the paper's operating point (:class:`NoiseModel`'s defaults: recall 0.96,
    precision 0.93, 2 % corner jitter); "learned" runs the ONNX ``model`` (default
    the shipped one). ``video``: the file the first learned trial writes its head
    camera's frames to."""
    jobs = []
    for i, (label, mode, layout) in enumerate(LOOP_CONDITIONS):
        n = trials if i < 3 else variant_trials
        learned = "learned" in label
        for k in range(n):
            cfg = TrialConfig(
                seed=EVAL_SEED0 + k,
                layout=layout,
                mode=mode,
                detector="onnx" if learned else "ground_truth",
                model=model if learned else None,
                t_max_s=t_max_s,
                noise=NoiseModel() if "noisy" in label else None,
                record=True,
                stop_at_collision=mode in ("open", "frequency"),
                video=video if learned and k == 0 else None,
            )
            jobs.append(Job("trial", t_max_s, trial=cfg, label=label))
    return jobs


#: Test-split images a detector-measuring job renders and runs.
DETECTOR_CHUNK = 25


def detector_jobs(model: str, images: int, dataset_seed: int, limit: int) -> list[Job]:
    """Jobs that measure ``model`` on the first ``limit`` images of the held-out test
    split of the ``images``-image dataset of ``dataset_seed``
    (:func:`bioavoid.systems.gecko.dataset.split_indices`), rendered anew."""
    from bioavoid.systems.gecko.dataset import split_indices

    test = split_indices(images, dataset_seed)["test"][:limit]
    chunks = [tuple(test[k : k + DETECTOR_CHUNK]) for k in range(0, len(test), DETECTOR_CHUNK)]
    return [Job("detector", 0.0, label=model, images=c, dataset_seed=dataset_seed) for c in chunks]


def _run_detector_job(job: Job) -> dict[str, Any]:
    """Render the job's test images, run the model on them
    (:class:`~bioavoid.systems.gecko.train.DetectorMeter`), and return the boxes as
    tuples."""
    from bioavoid.perception.detector import Frame
    from bioavoid.systems.gecko.dataset import label_boxes, render_sample, scene_seed
    from bioavoid.systems.gecko.train import DetectorMeter

    def rows(boxes: list[Any]) -> list[tuple[Any, ...]]:
        return [(b.cls, b.confidence, b.x0, b.y0, b.x1, b.y1) for b in boxes]

    meter = DetectorMeter(job.label)
    dets, truths = [], []
    for k in job.images:
        rgb, labels = render_sample(scene_seed(k, job.dataset_seed))
        dets.append(rows(meter(Frame(rgb))))
        truths.append(rows(label_boxes(labels)))
    backend = meter.operating.backend
    return {"job": {"kind": "detector"}, "images": list(job.images), "detections": dets,
            "truths": truths, "seconds": meter.seconds, "backend": backend}  # fmt: skip


def detector_block(runs: list[dict[str, Any]], model: str) -> dict[str, Any]:
    """The detector's metrics over its jobs' images, its median latency per frame
    (letterbox, inference and NMS at the loop's threshold, one thread), and what its
    manifest (beside the model) says was measured at training."""
    from bioavoid.perception.detection_metrics import evaluate_detections
    from bioavoid.perception.detector import Box
    from bioavoid.systems.gecko.props import CLASSES

    runs = sorted(runs, key=lambda r: r["images"][0])
    dets = [[Box(*b) for b in image] for r in runs for image in r["detections"]]
    truths = [[Box(*b) for b in image] for r in runs for image in r["truths"]]
    block = evaluate_detections(dets, truths, CLASSES).to_dict()
    block["latency_ms"] = round(1000 * float(np.median([s for r in runs for s in r["seconds"]])), 2)
    block["backend"] = runs[0]["backend"]
    block["model"] = Path(model).name
    block["bytes"] = Path(model).stat().st_size
    manifest = Path(model).with_suffix(".json")
    if manifest.is_file():
        with open(manifest) as fh:
            m = json.load(fh)
        block["at_training"] = {k: m["test"][k] for k in ("map50", "map50_95", "best_f1",
                                                          "best_f1_conf", "images")}  # fmt: skip
        block["recipe"] = m["recipe"]
    return block


def loop_block(trials: list[dict[str, Any]]) -> dict[str, Any]:
    """One condition's counts (Wilson 95 % intervals) and medians."""
    from bioavoid.evaluation.stats import wilson_interval

    n = len(trials)
    succ = sum(t["success"] for t in trials)
    coll = sum(t["collisions"] > 0 for t in trials)
    falls = sum(t["outcome"] == "fell" for t in trials)
    goal_times = [t["time_to_goal_s"] for t in trials if t["outcome"] == "goal"]
    clear = [t["min_clearance_m"] for t in trials]
    perc = [t["perception_ms"] for t in trials if math.isfinite(t["perception_ms"])]
    extra: dict[str, Any] = {}
    if trials and "detector" in trials[0]:
        tp = sum(t["detector"]["true_positive"] for t in trials)
        fp = sum(t["detector"]["false_positive"] for t in trials)
        fn = sum(t["detector"]["false_negative"] for t in trials)
        extra["detector"] = {
            "precision": tp / (tp + fp) if tp + fp else math.nan,
            "precision_ci95": list(wilson_interval(tp, tp + fp)) if tp + fp else None,
            "recall": tp / (tp + fn) if tp + fn else math.nan,
            "recall_ci95": list(wilson_interval(tp, tp + fn)) if tp + fn else None,
            "true_boxes": tp + fn,
        }
    return {
        **extra,
        "n": n,
        "successes": succ,
        "success_ci95": list(wilson_interval(succ, n)),
        "collisions": coll,
        "collision_ci95": list(wilson_interval(coll, n)),
        "falls": falls,
        "fall_ci95": list(wilson_interval(falls, n)),
        "wall_contact_trials": sum(t["wall_contact_steps"] > 0 for t in trials),
        "contacts_per_trial": float(np.mean([t["collisions"] for t in trials])),
        "min_clearance_m_median": float(np.median(clear)),
        "time_to_goal_s_median": float(np.median(goal_times)) if goal_times else math.nan,
        "perception_ms_median": float(np.median(perc)) if perc else math.nan,
    }


# -- the CPG signals ------------------------------------------------------------------


def _period(x: npt.NDArray[np.float64], dt: float) -> float:
    """Mean period (s) between upward crossings of the signal's mean, interpolated."""
    y = x - x.mean()
    up = np.flatnonzero((y[:-1] < 0) & (y[1:] >= 0))
    if len(up) < 2:
        return math.nan
    t = (up + (-y[up] / (y[up + 1] - y[up]))) * dt
    return float((t[-1] - t[0]) / (len(t) - 1))


def _phase(x: npt.NDArray[np.float64], hz: float, dt: float) -> float:
    """Phase (rad) of the signal's component at ``hz`` over its whole cycles."""
    n = int(round(math.floor(len(x) * dt * hz) / (hz * dt)))
    t = np.arange(n) * dt
    return float(np.angle(np.sum((x[:n] - x[:n].mean()) * np.exp(-2j * math.pi * hz * t))))


def _wrap(a: float) -> float:
    return float((a + math.pi) % (2 * math.pi) - math.pi)


def _half_range(x: npt.NDArray[np.float64], hz: float, dt: float) -> float:
    """Half the peak-to-peak range, averaged over whole cycles (degrees)."""
    per = int(round(1.0 / (hz * dt)))
    cycles = len(x) // per
    spans = [np.ptp(x[k * per : (k + 1) * per]) for k in range(cycles)]
    return float(math.degrees(np.mean(spans) / 2))


def _signal_block(series: npt.NDArray[np.float64], names: tuple[str, ...],
                  dt: float) -> dict[str, Any]:  # fmt: skip
    col = {n: series[:, i] for i, n in enumerate(names)}
    driven = [f"{leg}_{p}" for leg in ("LF", "RF", "LH", "RH") for p in ("shoulder", "knee")]
    driven += ["spine_yaw1", "spine_yaw2", "spine_yaw3"]
    freq = {n: 1.0 / _period(col[n], dt) for n in driven}
    hz = float(np.mean(list(freq.values())))
    ph = {n: _phase(col[n], hz, dt) for n in driven}
    pairs = {
        "LF_RH": _wrap(ph["LF_knee"] - ph["RH_knee"]),
        "RF_LH": _wrap(ph["RF_knee"] - ph["LH_knee"]),
        "LF_RF": _wrap(ph["LF_knee"] - ph["RF_knee"]),
        "LH_RH": _wrap(ph["LH_knee"] - ph["RH_knee"]),
    }
    spine = [f"spine_yaw{k}" for k in (1, 2, 3)]
    return {
        "frequency_hz": freq,
        "frequency_error_max": max(abs(f / CPG_HZ - 1.0) for f in freq.values()),
        "knee_phase_difference_rad": pairs,
        "spine_amplitude_deg": [_half_range(col[n], hz, dt) for n in spine],
        "spine_lag_rad": [_wrap(ph[spine[k]] - ph[spine[k + 1]]) for k in (0, 1)],
        "shoulder_range_deg": _range(col["LF_shoulder"]),
        "knee_range_deg": _range(col["LF_knee"]),
    }


def _range(x: npt.NDArray[np.float64]) -> list[float]:
    return [math.degrees(float(x.min())), math.degrees(float(x.max()))]


def cpg_signals(result: CrawlResult) -> dict[str, Any]:
    """Seed 004 §4.4's signals, from the servo targets, the commands and the joints
    reached: each driven joint's frequency, the knees' phase differences (diagonal
    pairs 0, the girdles' legs π), the spine's amplitudes and successive lags, the
    network's stance fraction per leg, and each joint's tracking error (RMS and
    largest |command − joint|, degrees)."""
    dt = result.sample_s
    err = np.degrees(result.commands - result.joints)
    return {
        "knee_map": knee_map(result),
        "frequency_hz": CPG_HZ,
        "stance_fraction": {
            leg: float(s)
            for leg, s in zip(("LF", "RF", "LH", "RH"), result.cpg_stance.mean(axis=0), strict=True)
        },  # fmt: skip
        "targets": _signal_block(result.targets, result.names, dt),
        "joints": _signal_block(result.joints, result.names, dt),
        "tracking_rms_deg": {
            n: float(np.sqrt(np.mean(err[:, i] ** 2))) for i, n in enumerate(result.names)
        },  # fmt: skip
        "tracking_max_deg": {
            n: float(np.abs(err[:, i]).max()) for i, n in enumerate(result.names)
        },  # fmt: skip
    }


def knee_map(result: CrawlResult) -> dict[str, Any]:
    """How far the knee commands keep the network's "swing 0–30°, support 40–60°"
    (seed 004 §4.4): in the network's reading θ_CPG = 30° − θ_knee, the 5th–95th
    percentile ranges of the targets, the commands and the joints reached in swing and
    in support (4 knees pooled; the extremes are the blend at the switches), the share
    of samples where the servo's rate limit holds a command more than 1° from its
    target, and the peak rates (deg/s) of targets and commands."""
    from bioavoid.systems.gecko.drive import KNEE_OFFSET_DEG

    cols = [result.names.index(f"{leg}_knee") for leg in ("LF", "RF", "LH", "RH")]
    stance = result.cpg_stance

    def reading(series: npt.NDArray[np.float64]) -> dict[str, list[float]]:
        cpg = KNEE_OFFSET_DEG - np.degrees(series[:, cols])
        return {
            "swing_deg": np.percentile(cpg[~stance], [5, 95]).tolist(),
            "support_deg": np.percentile(cpg[stance], [5, 95]).tolist(),
        }

    gap = np.degrees(np.abs(result.targets[:, cols] - result.commands[:, cols]))
    dt = result.sample_s
    return {
        "targets": reading(result.targets),
        "commands": reading(result.commands),
        "joints": reading(result.joints),
        "rate_limited_share": float(np.mean(gap > 1.0)),
        "peak_rate_deg_s": {
            "targets": float(
                np.degrees(np.abs(np.diff(result.targets[:, cols], axis=0))).max() / dt
            ),
            "commands": float(
                np.degrees(np.abs(np.diff(result.commands[:, cols], axis=0))).max() / dt
            ),
        },
    }


def speed_vs_frequency(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """The crawls at each frequency against speed ∝ f: the least-squares line
    through the origin, and each speed's deviation from it (a share)."""
    f = np.array([r["frequency_hz"] for r in rows])
    v = np.array([r["speed_m_s"] for r in rows])
    slope = float(f @ v / (f @ f))
    table = [{**r, "stride_m": r["speed_m_s"] / r["frequency_hz"],
              "deviation": float(r["speed_m_s"] / (slope * r["frequency_hz"]) - 1.0)}
             for r in rows]  # fmt: skip
    return {"rows": table, "stride_m": slope,
            "max_deviation": max(abs(r["deviation"]) for r in table)}  # fmt: skip


def _turn_signs(rows: list[dict[str, Any]], base_yaw: float) -> dict[str, Any]:
    """For each steering input, the yaw rate its largest positive and negative
    values give (relative to the straight crawl) and the sign of the input that turns
    the robot right, away from an obstacle on its left."""
    out: dict[str, Any] = {}
    for key in ("delta_phi", "knee_asym", "spine_bias_deg"):
        alone = [r for r in rows if all(r[k] == 0 for k in
                                        ("delta_phi", "knee_asym", "spine_bias_deg") if k != key)
                 and r[key] != 0]  # fmt: skip
        if not alone:
            continue
        yaws = [r["yaw_rate_deg_s"] for r in alone]
        pos = [r for r in alone if r[key] > 0]
        neg = [r for r in alone if r[key] < 0]
        slope = np.polyfit(
            [r[key] for r in alone] + [0.0], [r["yaw_rate_deg_s"] for r in alone] + [base_yaw], 1
        )[0]
        out[key] = {
            "yaw_rate_deg_s_at_max": max(pos, key=lambda r: r[key])["yaw_rate_deg_s"],
            "yaw_rate_deg_s_at_min": min(neg, key=lambda r: r[key])["yaw_rate_deg_s"],
            "yaw_per_unit_deg_s": float(slope),
            "turns_right_when": "positive" if slope < 0 else "negative",
            "both_directions": bool(min(yaws) < 0 < max(yaws)),
        }  # fmt: skip
    return out


def run_experiment(
    config: RunConfig, out: Path, *, workers: int | None = None, progress: bool = True
) -> dict[str, Any]:
    """Every crawl of ``config``; writes the report folder ``out`` and returns the
    results."""
    from tqdm import tqdm

    from bioavoid.evaluation.parallel import imap_unordered
    from bioavoid.systems.gecko.loop import shipped_model

    out = Path(out)
    model = config.detector_model or shipped_model()
    if (config.loop or config.detector_images) and not Path(model).is_file():
        raise FileNotFoundError(f"detector_model: no such file {model}")
    out.mkdir(parents=True, exist_ok=True)
    started = time.perf_counter()
    jobs = [Job("crawl", float(config.crawl_s))]
    if config.calibration:
        jobs += calibration_jobs(float(config.calibration_s), config.full_grid)
    nominal: dict[str, Any] | None = None
    if config.loop:
        from bioavoid.systems.gecko.loop import run_trial

        # T_max: twice the open loop's time to the goal on the course without obstacles.
        nominal = run_trial(TrialConfig(seed=EVAL_SEED0, layout="open", mode="open",
                                        t_max_s=300.0))  # fmt: skip
        t_max = 2.0 * float(nominal["time_to_goal_s"])
        video = str(out / "gecko_loop_video.mp4") if config.video else None
        jobs = loop_jobs(config.trials, config.variant_trials, t_max, model=model,
                         video=video) + jobs  # fmt: skip
    if config.detector_images:
        jobs = detector_jobs(model, *_dataset_of(model), config.detector_images) + jobs
    n_workers = max(1, min(workers or os.cpu_count() or 1, len(jobs)))
    done: list[dict[str, Any]] = []
    with tqdm(total=len(jobs), desc="gecko", unit="crawl", disable=not progress) as bar:
        for r in imap_unordered(run_job, jobs, n_workers):
            done.append(r)
            bar.update(1)
    files: dict[str, str] = {}
    trial_runs = [r for r in done if r["job"]["kind"] == "trial"]
    detector_runs = [r for r in done if r["job"]["kind"] == "detector"]
    done = [r for r in done if r["job"]["kind"] not in ("trial", "detector")]
    crawl_run = next(r for r in done if r["job"]["kind"] == "crawl")
    result: CrawlResult = crawl_run["result"]
    summary = crawl_run["summary"]
    crawl_block = {
        k: summary[k]
        for k in (
            "duration_s",
            "fell",
            "max_tilt_deg",
            "distance_m",
            "speed_m_s",
            "heading_drift_deg_per_m",
            "lateral_drift_share",
            "yaw_rate_deg_s",
            "duty_factor",
            "diagonal_support_violations",
            "girdle_feet_off_floor",
            "stance_off_floor_share",
            "samples",
            "trunk_contact_share",
            "min_height_m",
        )
    }
    signals = cpg_signals(result)
    rows = []
    for r in done:
        if r["job"]["kind"] == "crawl":
            continue
        j, s = r["job"], r["summary"]
        rows.append({"kind": j["kind"], "delta_phi": j["delta_phi"], "knee_asym": j["knee_asym"],
                     "spine_bias_deg": j["spine_bias_deg"], "frequency_hz": j["frequency_hz"],
                     "yaw_rate_deg_s": s["yaw_rate_deg_s"], "speed_m_s": s["speed_m_s"],
                     "fell": s["fell"]})  # fmt: skip
    key = ("delta_phi", "knee_asym", "spine_bias_deg", "frequency_hz")
    rows.sort(key=lambda r: (r["kind"] != "calibration", *(r[k] for k in key)))
    calibration = [{k: r[k] for k in ("delta_phi", "knee_asym", "spine_bias_deg",
                                      "yaw_rate_deg_s", "speed_m_s", "fell")}
                   for r in rows if r["kind"] == "calibration"]  # fmt: skip
    results: dict[str, Any] = {
        "config": {k: getattr(config, k) for k in config.__dataclass_fields__},
        "crawl": crawl_block,
        "cpg": {
            "frequency_hz": float(np.mean(list(signals["targets"]["frequency_hz"].values()))),
            "stance_fraction": float(np.mean(list(signals["stance_fraction"].values()))),
            "stance_fraction_per_leg": signals["stance_fraction"],
            "spine_amplitude_deg": signals["targets"]["spine_amplitude_deg"],
            "targets": signals["targets"],
            "joints": signals["joints"],
            "knee_map": signals["knee_map"],
            "tracking_rms_deg": signals["tracking_rms_deg"],
            "tracking_max_deg": signals["tracking_max_deg"],
        },
        "calibration": calibration,
        "real_time_factor": summary["real_time_factor"],
    }
    if detector_runs:
        results["detector"] = detector_block(detector_runs, model)
    if config.calibration:
        base = next((r for r in calibration if not any(r[k] for k in key[:3])), None)
        zero = base["yaw_rate_deg_s"] if base else summary["yaw_rate_deg_s"]
        results["turning"] = _turn_signs(calibration, zero)
        freq_rows = [{"frequency_hz": r["frequency_hz"], "speed_m_s": r["speed_m_s"]}
                     for r in rows if r["kind"] == "frequency"]  # fmt: skip
        if base is not None:
            freq_rows.append({"frequency_hz": CPG_HZ, "speed_m_s": base["speed_m_s"]})
        freq_rows.sort(key=lambda r: r["frequency_hz"])
        fit = speed_vs_frequency(freq_rows)
        results["speed_vs_frequency"] = fit["rows"]
        results["speed_fit"] = {"stride_m": fit["stride_m"], "max_deviation": fit["max_deviation"]}
    by_label: dict[str, list[dict[str, Any]]] = {c[0]: [] for c in LOOP_CONDITIONS}
    if nominal is not None:
        for r in trial_runs:
            by_label[r["job"]["label"]].append(r["trial"])
        for rows_ in by_label.values():
            rows_.sort(key=lambda t: t["seed"])
        results["loop"] = {k: loop_block(v) for k, v in by_label.items() if v}
        near = [t["modulation"] for t in by_label["paper/gt-single"]]
        fe = [m["frequency_max_error"] for m in near if m["frequency_frames"]]
        ae = [m["amplitude_max_error"] for m in near if m["amplitude_frames"]]
        results["modulation"] = {
            "frequency_frames": sum(m["frequency_frames"] for m in near),
            "frequency_max_error": max(fe) if fe else math.nan,
            "amplitude_frames": sum(m["amplitude_frames"] for m in near),
            "amplitude_max_error": max(ae) if ae else math.nan,
        }
        results["loop_setup"] = {
            "nominal_time_s": nominal["time_to_goal_s"],
            "t_max_s": 2.0 * nominal["time_to_goal_s"],
            "seeds": [EVAL_SEED0, EVAL_SEED0 + max(config.trials, config.variant_trials) - 1],
            "camera": {"size": list(CAMERA_SIZE), "hz": CAMERA_HZ},
            "avoidance": asdict(AvoidanceConfig()),
            "wall_y_m": WALL_Y_M,
            "detector_model": Path(model).name,
        }
        if config.video:
            files["gecko_loop_video.mp4"] = str(out / "gecko_loop_video.mp4")
    if nominal is not None:
        path = out / "trials.csv"
        with open(path, "w", newline="") as fh:
            writer = csv.writer(fh)
            writer.writerow(
                [
                    "condition",
                    "seed",
                    "classes",
                    "outcome",
                    "success",
                    "collisions",
                    "min_clearance_m",
                    "time_to_goal_s",
                    "path_m",
                    "perception_ms",
                ]
            )
            for label, rows_ in by_label.items():
                for t in rows_:
                    writer.writerow(
                        [
                            label,
                            t["seed"],
                            "+".join(t["classes"]),
                            t["outcome"],
                            int(t["success"]),
                            t["collisions"],
                            f"{t['min_clearance_m']:.4f}",
                            f"{t['time_to_goal_s']:.2f}",
                            f"{t['path_m']:.3f}",
                            f"{t['perception_ms']:.2f}",
                        ]
                    )
        files["trials.csv"] = str(path)
    path = out / "calibration.csv"
    with open(path, "w", newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow([*key, "yaw_rate_deg_s", "speed_m_s", "fell"])
        for r in rows:
            writer.writerow(
                [r[k] for k in key]
                + [f"{r['yaw_rate_deg_s']:.4f}", f"{r['speed_m_s']:.5f}", int(r["fell"])]
            )
    files["calibration.csv"] = str(path)
    path = out / "crawl.csv"
    with open(path, "w", newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow(
            [
                "t_s",
                "x_m",
                "y_m",
                "z_m",
                "yaw_rad",
                "tilt_deg",
                *[f"contact_{leg}" for leg in ("LF", "RF", "LH", "RH")],
                *[f"cmd_{n}" for n in result.names],
                *[f"q_{n}" for n in result.names],
            ]
        )
        for k in range(len(result.path)):
            writer.writerow(
                [
                    f"{k * result.sample_s:.3f}",
                    *np.round(result.path[k], 5),
                    round(float(result.yaw[k]), 5),
                    round(float(result.tilt_deg[k]), 3),
                    *result.contacts[k].astype(int),
                    *np.round(result.commands[k], 5),
                    *np.round(result.joints[k], 5),
                ]
            )
    files["crawl.csv"] = str(path)
    if config.plots:
        from bioavoid.systems.gecko import plots

        files.update(plots.write_all(result, results, out))
        if nominal is not None:
            files.update(plots.write_loop(by_label, out))
    results["timing"] = {"wall_s": round(time.perf_counter() - started, 2),
                         "workers": n_workers, "jobs": len(jobs)}  # fmt: skip
    results["files"] = files
    path = out / "results.json"
    files["results.json"] = str(path)
    with open(path, "w") as fh:
        json.dump(results, fh, indent=1, default=json_default)
    return results


def _dataset_of(model: str) -> tuple[int, int]:
    """(images, dataset seed) of the dataset ``model`` was trained on, from its
    manifest beside it (default: the recipe's 2000 images of seed 0)."""
    manifest = Path(model).with_suffix(".json")
    if manifest.is_file():
        with open(manifest) as fh:
            recipe = json.load(fh).get("recipe", {})
        return int(recipe.get("images", 2000)), int(recipe.get("dataset_seed", 0))
    return 2000, 0


def format_table(results: dict[str, Any]) -> str:
    """This run's numbers: the crawl, the CPG signals, the calibration."""
    c = results["crawl"]
    duty = ", ".join(f"{k} {v:.2f}" for k, v in c["duty_factor"].items())
    lines = [
        f"crawl {c['duration_s']:.0f} s: {'FELL' if c['fell'] else 'upright'}, "
        f"{c['distance_m']:.2f} m at {c['speed_m_s'] * 100:.1f} cm/s, heading drift "
        f"{c['heading_drift_deg_per_m']:.1f}°/m, lateral {100 * c['lateral_drift_share']:.1f} %",
        f"  duty (contacts) {duty}; a leg swings while its girdle's other foot is off the "
        f"floor in {c['diagonal_support_violations']}/{c['samples']} samples (both feet of a "
        f"girdle off the floor in {c['girdle_feet_off_floor']}); off the floor in stance "
        + ", ".join(f"{k} {100 * v:.0f} %" for k, v in c["stance_off_floor_share"].items())
        + f"; trunk on the floor {100 * c['trunk_contact_share']:.0f} %",
    ]
    for where in ("targets", "joints"):
        s = results["cpg"][where]
        f = s["frequency_hz"]
        p = s["knee_phase_difference_rad"]
        lines.append(
            f"cpg from {where}: {min(f.values()):.4f}–{max(f.values()):.4f} Hz, LF–RH "
            f"{p['LF_RH']:+.3f}, RF–LH {p['RF_LH']:+.3f}, LF–RF {abs(p['LF_RF']):.3f} rad; spine "
            + "/".join(f"{a:.1f}" for a in s["spine_amplitude_deg"]) + "°, lags "
            + "/".join(f"{lag:.3f}" for lag in s["spine_lag_rad"]) + " rad"
        )  # fmt: skip
    km = results["cpg"]["knee_map"]
    lines.append(
        "knee in the network's reading (swing / support, °): targets "
        + " / ".join(f"{a:.0f}–{b:.0f}" for a, b in km["targets"].values()) + ", joints "
        + " / ".join(f"{a:.0f}–{b:.0f}" for a, b in km["joints"].values())
        + f"; rate limit holds {100 * km['rate_limited_share']:.0f} % of samples; peak "
        f"{km['peak_rate_deg_s']['targets']:.0f}°/s targets, "
        f"{km['peak_rate_deg_s']['commands']:.0f}°/s commands"
    )  # fmt: skip
    rms = results["cpg"]["tracking_rms_deg"]
    lines.append(
        "tracking RMS (°): "
        + ", ".join(f"{k} {v:.1f}" for k, v in rms.items() if "ankle" not in k and "pitch" not in k)
    )
    if results["calibration"]:
        lines.append("calibration (20 s each): Δφ (rad), knee asym, spine bias (°) → yaw (°/s), "
                     "speed (cm/s)")  # fmt: skip
        for r in results["calibration"]:
            lines.append(f"  {r['delta_phi']:+.3f}  {r['knee_asym']:+.1f}  "
                         f"{r['spine_bias_deg']:+5.1f}  →  {r['yaw_rate_deg_s']:+6.2f}  "
                         f"{100 * r['speed_m_s']:5.2f}")  # fmt: skip
        for k, t in results.get("turning", {}).items():
            lines.append(f"  {k}: {t['yaw_rate_deg_s_at_min']:+.2f} / "
                         f"{t['yaw_rate_deg_s_at_max']:+.2f} °/s at its extremes; turns right "
                         f"when {t['turns_right_when']}")  # fmt: skip
    if "speed_vs_frequency" in results:
        lines.append("speed vs frequency: " + ", ".join(
            f"{r['frequency_hz']:.1f} Hz {100 * r['speed_m_s']:.2f} cm/s "
            f"({100 * r['deviation']:+.0f} %)" for r in results["speed_vs_frequency"]))  # fmt: skip
    for label, b in results.get("loop", {}).items():
        lo, hi = b["success_ci95"]
        lines.append(f"loop {label:<20} {b['successes']:>3}/{b['n']:<3} success "
                     f"[{100 * lo:.0f}–{100 * hi:.0f} %], {b['collisions']} collided, "
                     f"{b['falls']} fell, {b['wall_contact_trials']} touched a wall, clearance "
                     f"{100 * b['min_clearance_m_median']:.1f} cm, "
                     f"goal in {b['time_to_goal_s_median']:.0f} s")  # fmt: skip
        if "detector" in b:
            lines.append(f"  boxes on its frames: precision {b['detector']['precision']:.3f}, "
                         f"recall {b['detector']['recall']:.3f}")  # fmt: skip
    if "detector" in results:
        d = results["detector"]
        lines.append(f"detector {d['model']} on {d['images']} held-out images: mAP@0.5 "
                     f"{d['map50']:.3f}, mAP@0.5:0.95 {d['map50_95']:.3f}, best F1 "
                     f"{d['best_f1']:.3f} at {d['best_f1_conf']:.3f}; {d['latency_ms']:.1f} "
                     f"ms/frame ({d['backend']}, 1 thread)")  # fmt: skip
    if "modulation" in results:
        m = results["modulation"]
        lines.append(f"eq. (9) near obstacles: frequency within "
                     f"{100 * m['frequency_max_error']:.2f} % ({m['frequency_frames']} frames); "
                     f"eq. (8) spine amplitude within {100 * m['amplitude_max_error']:.2f} % "
                     f"({m['amplitude_frames']} frames)")  # fmt: skip
    tm = results["timing"]
    lines.append(
        f"real-time factor {results['real_time_factor']:.1f}× (one core); "
        f"{tm['jobs']} crawls in {tm['wall_s']:.0f} s ({tm['workers']} workers)"
    )
    return "\n".join(lines)
