"""The seed 000 experiment runner: trials and crawl segments spread over local cores.

Jobs (one trial, or one crawl segment) run in a ``spawn`` process pool, each worker
with its own MuJoCo model and EGL context (``MUJOCO_GL=egl`` is set for them).
Every job is deterministic in (``seed``, controller, index), so the results do
not depend on ``workers`` or on scheduling. The report folder gets:

- ``results.json`` — ``{"trials": {ctrl: {"n", "successes", ...}}, "crawl":
  {ctrl: {"distance_m", "collisions", "collisions_per_100m", ...}}, "paper": ...,
  "config": ..., "timing": ...}``;
- ``trials.csv`` — one row per trial; ``crawl.csv`` — one row per crawl segment;
- ``frames.npz`` — the per-frame records (``<ctrl>_trial<k>``,
  ``<ctrl>_crawl<k>``; columns :data:`bioavoid.systems.hexapod.trials.FRAME_KEYS`);
- ``trajectories_<ctrl>.png`` (like seed 000 Fig. 6), ``signals_<ctrl>.png``
  (like Fig. 7), ``crawl_<ctrl>.png``;
- ``trial_video.mp4`` with ``video=True`` (overview camera of the first trial).

The crawl is split into segments of CRAWL_SEGMENT_M; one that reaches its
simulated-time cap is made up by extra segments on further arenas
(:func:`crawl_topup`), so the crawl covers its distance.
"""

from __future__ import annotations

import csv
import json
import math
import os
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from bioavoid.control import check_gain
from bioavoid.evaluation.report import mp4_writer
from bioavoid.evaluation.stats import (
    collision_rate_fields,
    collision_rate_text,
    dispersed_interval_fields,
    dispersed_rate_text,
    segment_dispersion,
    success_interval_fields,
    success_interval_text,
)
from bioavoid.systems.hexapod.config import MUJOCO_MEASURED, camera_rate_or_default
from bioavoid.systems.hexapod.perception import DEFAULT_SENSING, Sensing, perception_label
from bioavoid.systems.hexapod.weights import weights_sha1

__all__ = [
    "PAPER",
    "Job",
    "crawl_topup",
    "format_table",
    "paper_crawl_text",
    "paper_trials_text",
    "plan_jobs",
    "run_experiment",
    "run_job",
]


#: Seed 000 §4.2's figures for the real robot, with 95 % intervals computed as for this run's
#: (Wilson for the trials, exact Poisson for the crawl; :mod:`bioavoid.evaluation.stats`).
PAPER: dict[str, dict[str, Any]] = {
    "trials": {
        "lstm": {"n": 20, "successes": 17, "success_rate_ci95": success_interval_fields(17, 20)},
        "direct": "unable to operate (no count)",
    },
    "crawl": {
        "lstm": {
            "distance_m": 140.0,
            "collisions": 8,
            "collisions_per_100m": 5.7,
            # "≈ 140 m" in the paper; the interval takes it as 140 m.
            "collisions_per_100m_ci95": collision_rate_fields(8, 140.0)["collisions_per_100m_ci95"],
        }
    },
}
#: Frames per second of ``--video`` (rendered between camera frames).
VIDEO_FPS = 20.0
#: Crawl distance per segment (m); a crawl of D m runs ceil(D / CRAWL_SEGMENT_M) segments.
CRAWL_SEGMENT_M = 10.0
#: A segment that reaches its simulated-time cap walks less than its distance; the
#: crawl is then topped up with extra segments on further arenas, at most this share
#: of the planned ones (rounded up) per controller, so a crawl covers its distance
#: unless the controller keeps failing to make progress.
CRAWL_TOPUP_SHARE = 0.5
#: Crawl segments per seed (``trials.crawl_arena_seed`` accepts 0 … 99).
MAX_CRAWL_SEGMENTS = 100


@dataclass(frozen=True)
class Job:
    kind: str  # "trial" | "crawl"
    controller: str
    index: int
    seed: int
    weights: str
    path_m: float = 4.0
    timeout_s: float = 75.0
    distance_m: float = 0.0
    video: str | None = None
    sensing: Sensing = DEFAULT_SENSING
    lstm_gain: float = 1.0


def crawl_segments(crawl_m: float) -> int:
    """Segments a crawl of ``crawl_m`` (> 0) m is planned in: ceil(crawl_m /
    CRAWL_SEGMENT_M), at least one."""
    return max(1, math.ceil(crawl_m / CRAWL_SEGMENT_M - 1e-9))


def segment_distances(crawl_m: float) -> list[float]:
    """The distance of each of a crawl's :func:`crawl_segments` segments:
    CRAWL_SEGMENT_M each, the last one what is left."""
    return [
        min(CRAWL_SEGMENT_M, crawl_m - k * CRAWL_SEGMENT_M) for k in range(crawl_segments(crawl_m))
    ]


def plan_jobs(
    controllers: Sequence[str],
    crawl_controllers: Sequence[str],
    *,
    trials: int,
    crawl_m: float,
    seed: int,
    weights: str,
    path_m: float,
    timeout_s: float,
    video: str | None = None,
    sensing: Sensing = DEFAULT_SENSING,
    lstm_gain: float = 1.0,
) -> list[Job]:
    """All jobs, longest first (crawl segments, then trials), for load balance."""
    if trials < 0:
        raise ValueError(f"trials: must be ≥ 0, got {trials}")
    if not crawl_m >= 0:
        raise ValueError(f"crawl_m: must be ≥ 0, got {crawl_m}")
    jobs: list[Job] = []
    if crawl_m > 0:
        for c in crawl_controllers:
            for k, dist in enumerate(segment_distances(crawl_m)):
                jobs.append(
                    Job("crawl", c, k, seed, weights, distance_m=dist, sensing=sensing,
                        lstm_gain=lstm_gain)
                )  # fmt: skip
    for i in range(trials):
        for c in controllers:
            v = video if (video and i == 0 and c == controllers[0]) else None
            jobs.append(
                Job("trial", c, i, seed, weights, path_m=path_m, timeout_s=timeout_s, video=v,
                    sensing=sensing, lstm_gain=lstm_gain)
            )  # fmt: skip
    return jobs


def crawl_topup(
    walked_m: dict[str, float],
    next_segment: dict[str, int],
    budget: dict[str, int],
    *,
    crawl_m: float,
    seed: int,
    weights: str,
    sensing: Sensing = DEFAULT_SENSING,
    lstm_gain: float = 1.0,
) -> list[Job]:
    """One extra crawl segment per controller whose crawl has walked less than
    ``crawl_m`` (``walked_m``), while its ``budget`` of extra segments lasts and the
    segment index stays below MAX_CRAWL_SEGMENTS; it covers the shortfall (at most
    CRAWL_SEGMENT_M). Updates ``next_segment`` and ``budget``."""
    jobs = []
    for c, walked in walked_m.items():
        short = crawl_m - walked
        if short <= 1e-9 or budget.get(c, 0) <= 0 or next_segment[c] >= MAX_CRAWL_SEGMENTS:
            continue
        dist = min(CRAWL_SEGMENT_M, short)
        index = next_segment[c]
        jobs.append(
            Job("crawl", c, index, seed, weights, distance_m=dist, sensing=sensing,
                lstm_gain=lstm_gain)
        )  # fmt: skip
        next_segment[c] += 1
        budget[c] -= 1
    return jobs


def _errors_label(cfg: dict[str, Any]) -> str:
    errors = cfg.get("sensor_errors") or {}
    gyro, odometry = errors.get("gyro_deg", 0.0), errors.get("odometry", 0.0)
    parts = [f"gyro error {gyro:g} deg"] if gyro else []
    parts += [f"odometry error {100 * odometry:g} %"] if odometry else []
    return f" ({', '.join(parts)} per frame)" if parts else ""


# -- worker side -----------------------------------------------------------------
_WORKER: dict[str, Any] = {}


def _init_worker() -> None:
    os.environ.setdefault("MUJOCO_GL", "egl")


def run_job(job: Job) -> dict[str, Any]:
    """Run one job in this process (reusing this process's env and weights)."""
    from bioavoid.systems.hexapod import trials as T
    from bioavoid.systems.hexapod.weights import load_lstm_cached

    t0 = time.perf_counter()
    sensing = job.sensing
    if _WORKER.get("env_key") != sensing.env_key:
        _WORKER["env"] = T.make_env(**sensing.env_kwargs)
        _WORKER["env_key"] = sensing.env_key
    lstm = load_lstm_cached(job.weights, _WORKER)
    if job.kind == "trial":
        if job.video:
            rec = _trial_with_video(job, lstm)
        else:
            rec = T.run_trial(
                _WORKER["env"],
                job.controller,
                lstm,
                seed=job.seed,
                index=job.index,
                path_m=job.path_m,
                timeout_s=job.timeout_s,
                perception=sensing.perception,
                sensor_errors=sensing.sensor_errors,
                lstm_gain=job.lstm_gain,
            )
    elif job.kind == "crawl":
        rec = T.run_crawl_segment(
            _WORKER["env"],
            job.controller,
            lstm,
            seed=job.seed,
            segment=job.index,
            distance_m=job.distance_m,
            perception=sensing.perception,
            sensor_errors=sensing.sensor_errors,
            lstm_gain=job.lstm_gain,
        )
    else:
        raise ValueError(f"job.kind: expected 'trial' or 'crawl', got {job.kind!r}")
    rec["kind"] = job.kind
    rec["wall_s"] = time.perf_counter() - t0
    return rec


def _trial_with_video(job: Job, lstm: Any) -> dict[str, Any]:
    import cv2

    from bioavoid.systems.hexapod import trials as T

    sensing = job.sensing
    env = T.make_env(render=True, **sensing.env_kwargs)
    writer: list[Any] = []
    # Render between camera frames (every `every` gait ticks) so the video runs at
    # ≈ VIDEO_FPS whatever the camera rate (5 Hz would be a slide show).
    tick = env.cpg_step / env.substeps
    every = max(1, round(1.0 / (VIDEO_FPS * tick)))
    count = [0]

    def frame() -> None:
        count[0] += 1
        if count[0] % every:
            return
        rgb = env.render()
        assert rgb is not None  # make_env(render=True): an rgb_array env
        if not writer:
            h, w = rgb.shape[:2]
            writer.append(mp4_writer(str(job.video), 1.0 / (every * tick), w, h))
        writer[0].write(cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR))

    env.tick_hook = frame
    try:
        return T.run_trial(
            env,
            job.controller,
            lstm,
            seed=job.seed,
            index=job.index,
            path_m=job.path_m,
            timeout_s=job.timeout_s,
            perception=sensing.perception,
            sensor_errors=sensing.sensor_errors,
            lstm_gain=job.lstm_gain,
        )
    finally:
        if writer:
            writer[0].release()
        env.close()


# -- parent side -----------------------------------------------------------------
def _execute(
    jobs: Sequence[Any],
    workers: int,
    progress: bool,
    job_fn: Callable[[Any], dict[str, Any]] = run_job,
) -> tuple[list[dict[str, Any]], float, int]:
    """Run ``job_fn`` on every job over ``workers`` processes: (records in
    completion order, wall seconds, pools replaced after a worker process died;
    :func:`bioavoid.evaluation.parallel.imap_unordered`)."""
    from tqdm import tqdm

    from bioavoid.evaluation.parallel import imap_unordered, runs_here

    t0 = time.perf_counter()
    results: list[dict[str, Any]] = []
    counter = {"restarts": 0}
    bar = tqdm(total=len(jobs), desc="bioavoid run", unit="job", disable=not progress)
    if runs_here(workers, len(jobs)):
        for job in jobs:
            results.append(job_fn(job))
            bar.update()
    else:
        os.environ.setdefault("MUJOCO_GL", "egl")
        # One llvmpipe render thread per worker: with as many workers as cores, Mesa's
        # default thread pool per process oversubscribes them (measured: 7 → 5 ms per
        # 176×144 frame on a loaded 2-core machine).
        os.environ.setdefault("LP_NUM_THREADS", "1")
        for rec in imap_unordered(
            job_fn, jobs, workers, initializer=_init_worker, counter=counter,
            warn=lambda m: bar.write(f"bioavoid run: {m}"),
        ):  # fmt: skip
            results.append(rec)
            bar.update()
    bar.close()
    return results, time.perf_counter() - t0, counter["restarts"]


def _frame_dt(recs: list[dict[str, Any]]) -> float | None:
    for r in recs:
        if len(r["frames"]) > 1:
            return round(float(r["frames"][1, 0] - r["frames"][0, 0]), 4)
    return None


def _summarise_trials(recs: list[dict[str, Any]]) -> dict[str, Any]:
    recs = sorted(recs, key=lambda r: r["index"])
    outcomes: dict[str, int] = {}
    by_target: dict[str, dict[str, int]] = {}
    for r in recs:
        outcomes[r["outcome"]] = outcomes.get(r["outcome"], 0) + 1
        kind = by_target.setdefault(r["start"]["target_kind"], {"n": 0, "successes": 0})
        kind["n"] += 1
        kind["successes"] += int(r["success"])
    successes = int(sum(r["success"] for r in recs))
    return {
        "n": len(recs),
        "successes": successes,
        "success_rate_ci95": success_interval_fields(successes, len(recs)),
        "outcomes": outcomes,
        "by_target": dict(sorted(by_target.items())),
        "mean_path_m": float(np.mean([r["path_m"] for r in recs])) if recs else 0.0,
        "per_trial": [
            {
                "index": r["index"],
                "arena_seed": r["start"]["arena_seed"],
                "target": r["start"]["target_kind"],
                "start_distance_m": round(r["start"]["distance_m"], 3),
                "outcome": r["outcome"],
                "path_m": round(r["path_m"], 3),
                "sim_time_s": round(r["sim_time_s"], 2),
            }
            for r in recs
        ],
    }


def _summarise_crawl(recs: list[dict[str, Any]]) -> dict[str, Any]:
    recs = sorted(recs, key=lambda r: r["segment"])
    dist = float(sum(r["distance_m"] for r in recs))
    coll = int(sum(r["collisions"] for r in recs))
    # Rounded as stored, so that the widened interval follows from results.json's numbers.
    dispersion = _rounded(
        segment_dispersion([r["collisions"] for r in recs], [r["distance_m"] for r in recs])
    )
    return {
        **collision_rate_fields(coll, dist),
        "stuck_recoveries": int(sum(r["stuck"] for r in recs)),
        "fallen": int(sum(r["fallen"] for r in recs)),
        "sim_time_s": round(float(sum(r["sim_time_s"] for r in recs)), 1),
        "segments": [
            {
                "segment": r["segment"],
                "arena_seed": r["arena_seed"],
                "distance_m": round(r["distance_m"], 2),
                "collisions": r["collisions"],
                "stuck": r["stuck"],
                "completed": r["completed"],
            }
            for r in recs
        ],
        "capped_segments": sum(not r["completed"] for r in recs),
        # ≈ 1 if collisions are independent; > 1: they cluster by arena, and the
        # exact Poisson interval above is too narrow (stats.segment_dispersion), so
        # the interval is also given widened by it (stats.dispersed_rate_interval).
        "segment_dispersion": dispersion,
        "collisions_per_100m_ci95_dispersed": dispersed_interval_fields(coll, dist, dispersion),
        "note": (
            f"split into {len(recs)} independent segments of ≤ {CRAWL_SEGMENT_M:g} m on "
            "different evaluation arenas (run in parallel); a segment that reaches its "
            "simulated-time cap is made up by an extra segment; kinematic back-off + "
            "turn after each collision"
        ),
    }


def _rounded(value: float | None) -> float | None:
    return None if value is None else round(value, 2)


def run_experiment(
    out: str | os.PathLike[str],
    *,
    weights: str | os.PathLike[str],
    controllers: Sequence[str] = ("lstm", "direct"),
    crawl_controllers: Sequence[str] = ("lstm", "direct"),
    trials: int = 20,
    crawl_m: float = 140.0,
    seed: int = 0,
    workers: int | None = None,
    video: bool = False,
    path_m: float = 4.0,
    timeout_s: float = 75.0,
    progress: bool = True,
    plots: bool = True,
    log: Callable[[str], None] | None = None,
    camera_rate: float | None = None,
    perception: str = "grey",
    lighting: str = "headlight",
    sensor_errors: tuple[float, float] = (0.0, 0.0),
    lstm_gain: float = 1.0,
) -> dict[str, Any]:
    """Run the seed 000 §4.2 experiment and write the report folder ``out``
    (module docstring). Returns the results dictionary written to results.json."""
    from bioavoid.systems.hexapod import trials as T

    for c in (*controllers, *crawl_controllers):
        if c not in T.CONTROLLERS:
            raise ValueError(f"controllers: unknown controller {c!r} (expected {T.CONTROLLERS})")
    if workers is None:
        workers = os.cpu_count() or 1
    if workers < 1:
        raise ValueError(f"workers: must be ≥ 1, got {workers}")
    T._check_seed(seed)
    check_gain(lstm_gain, "lstm_gain")  # in the parent, before any worker starts
    sensing = Sensing(
        perception=perception,
        camera_rate=camera_rate_or_default(camera_rate),
        lighting=lighting,
        sensor_errors=sensor_errors,
    )
    outdir = Path(out)
    outdir.mkdir(parents=True, exist_ok=True)
    video_path = str(outdir / "trial_video.mp4") if video else None
    jobs = plan_jobs(
        controllers,
        crawl_controllers,
        trials=trials,
        crawl_m=crawl_m,
        seed=seed,
        weights=str(weights),
        path_m=path_m,
        timeout_s=timeout_s,
        video=video_path,
        sensing=sensing,
        lstm_gain=lstm_gain,
    )
    recs, wall, restarts = _execute(jobs, workers, progress)
    planned = crawl_segments(crawl_m) if crawl_m > 0 else 0
    next_segment = {c: planned for c in crawl_controllers}
    budget = {c: math.ceil(planned * CRAWL_TOPUP_SHARE) for c in crawl_controllers}
    while crawl_m > 0 and crawl_controllers:
        # Summed in segment order, so the shortfall does not depend on which worker
        # finished first.
        segments = sorted((r for r in recs if r["kind"] == "crawl"), key=lambda r: r["segment"])
        walked = {
            c: math.fsum(r["distance_m"] for r in segments if r["controller"] == c)
            for c in crawl_controllers
        }
        extra = crawl_topup(
            walked,
            next_segment,
            budget,
            crawl_m=crawl_m,
            seed=seed,
            weights=str(weights),
            sensing=sensing,
            lstm_gain=lstm_gain,
        )
        if not extra:
            break
        more, more_wall, more_restarts = _execute(extra, workers, progress)
        recs += more
        wall += more_wall
        restarts += more_restarts
    trial_recs = [r for r in recs if r["kind"] == "trial"]
    crawl_recs = [r for r in recs if r["kind"] == "crawl"]
    sim = sum(r["sim_time_s"] for r in recs)
    busy = sum(r["wall_s"] for r in recs)
    results: dict[str, Any] = {
        "trials": {
            c: _summarise_trials([r for r in trial_recs if r["controller"] == c])
            for c in controllers
            if trials > 0
        },
        "crawl": {
            c: _summarise_crawl([r for r in crawl_recs if r["controller"] == c])
            for c in crawl_controllers
            if crawl_m > 0
        },
        "paper": PAPER,
        "config": {
            "seed": seed,
            "weights": str(weights),
            "weights_sha1": weights_sha1(weights),
            "lstm_gain": lstm_gain,
            "trials_per_controller": trials,
            "trial_path_m": path_m,
            "trial_timeout_s": timeout_s,
            "start_distance_m": list(T.START_DISTANCE_M),
            "crawl_m": crawl_m,
            "controllers": list(controllers),
            "crawl_controllers": list(crawl_controllers),
            "arena_family": "eval",
            "camera_hz": sensing.camera_rate,
            "perception": sensing.perception,
            "sensor_errors": {
                "gyro_deg": sensing.sensor_errors[0],
                "odometry": sensing.sensor_errors[1],
            },
            "lighting": sensing.lighting,
            "frame_dt_s": _frame_dt(recs),
            "workers": workers,
            "versions": _versions(),
        },
        "timing": {
            "wall_s": round(wall, 1),
            "simulated_s": round(sim, 1),
            "worker_busy_s": round(busy, 1),
            "real_time_factor_per_core": round(sim / busy, 2) if busy > 0 else None,
            # Pools replaced after a worker process died (their unfinished jobs rerun).
            "worker_restarts": restarts,
        },
        "files": {},
    }
    _write_outputs(outdir, results, trial_recs, crawl_recs, plots=plots)
    if video_path:
        results["files"]["video"] = video_path
    with open(outdir / "results.json", "w") as f:
        json.dump(results, f, indent=2)
    return results


def _versions() -> dict[str, str]:
    """The software the numbers depend on (the render, hence the LGMD, on MuJoCo's)."""
    import platform

    import cv2
    import mujoco

    import bioavoid

    return {
        "bioavoid": bioavoid.__version__,
        "mujoco": mujoco.__version__,
        "numpy": np.__version__,
        "opencv": cv2.__version__,
        "python": platform.python_version(),
    }


def _write_outputs(
    outdir: Path,
    results: dict[str, Any],
    trial_recs: list[dict[str, Any]],
    crawl_recs: list[dict[str, Any]],
    *,
    plots: bool,
) -> None:
    from bioavoid.systems.hexapod.trials import FRAME_KEYS

    files = results["files"]
    trial_recs = sorted(trial_recs, key=lambda r: (r["controller"], r["index"]))
    crawl_recs = sorted(crawl_recs, key=lambda r: (r["controller"], r["segment"]))
    if trial_recs:
        path = outdir / "trials.csv"
        with open(path, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(
                [
                    "controller", "trial", "arena_seed", "target_kind", "target_geom",
                    "start_x", "start_y", "start_yaw", "start_distance_m", "outcome",
                    "success", "path_m", "sim_time_s", "frames", "min_nearest_obstacle_m",
                    "mean_abs_e_rnn", "mean_abs_e_direct",
                ]
            )  # fmt: skip
            for r in trial_recs:
                s, fr = r["start"], r["frames"]
                w.writerow(
                    [
                        r["controller"], r["index"], s["arena_seed"], s["target_kind"],
                        s["target_geom"], f"{s['x']:.4f}", f"{s['y']:.4f}", f"{s['yaw']:.4f}",
                        f"{s['distance_m']:.3f}", r["outcome"], int(r["success"]),
                        f"{r['path_m']:.3f}", f"{r['sim_time_s']:.2f}", len(fr),
                        f"{r['min_nearest_obstacle_m']:.3f}",
                        f"{np.abs(fr[:, FRAME_KEYS.index('e_rnn')]).mean():.4f}",
                        f"{np.abs(fr[:, FRAME_KEYS.index('e_direct')]).mean():.4f}",
                    ]
                )  # fmt: skip
        files["trials_csv"] = str(path)
    if crawl_recs:
        path = outdir / "crawl.csv"
        with open(path, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(
                ["controller", "segment", "arena_seed", "distance_m", "collisions", "stuck",
                 "fallen", "sim_time_s", "completed"]
            )  # fmt: skip
            for r in crawl_recs:
                w.writerow(
                    [r["controller"], r["segment"], r["arena_seed"], f"{r['distance_m']:.3f}",
                     r["collisions"], r["stuck"], r["fallen"], f"{r['sim_time_s']:.1f}",
                     int(r["completed"])]
                )  # fmt: skip
        files["crawl_csv"] = str(path)
    arrays = {f"{r['controller']}_trial{r['index']:02d}": r["frames"] for r in trial_recs}
    arrays.update({f"{r['controller']}_crawl{r['segment']:02d}": r["frames"] for r in crawl_recs})
    if arrays:
        np.savez_compressed(outdir / "frames.npz", columns=np.array(FRAME_KEYS), **arrays)
        files["frames_npz"] = str(outdir / "frames.npz")
    if plots:
        from bioavoid.systems.hexapod import plots as P

        for c in sorted({r["controller"] for r in trial_recs}):
            rs = [r for r in trial_recs if r["controller"] == c]
            files[f"trajectories_{c}"] = P.plot_trajectories(rs, outdir / f"trajectories_{c}.png")
            files[f"signals_{c}"] = P.plot_signals(rs, outdir / f"signals_{c}.png")
        for c in sorted({r["controller"] for r in crawl_recs}):
            rs = [r for r in crawl_recs if r["controller"] == c]
            files[f"crawl_{c}"] = P.plot_crawl(rs, outdir / f"crawl_{c}.png")


def format_table(results: dict[str, Any]) -> str:
    """This run's numbers beside seed 000 §4.2's."""
    rows = [("", "this run (simulation)", "seed 000 (real robot)")]
    cfg = results["config"]
    for c, t in results["trials"].items():
        paper = {
            "lstm": f"17/20 {paper_trials_text()}",
            "direct": "unable to cope in clutter",
        }.get(c, "—")
        fails = ", ".join(f"{k} {v}" for k, v in sorted(t["outcomes"].items()) if k != "success")
        ci_s = success_interval_text(t["successes"], t["n"])
        rows.append(
            (f"trials {c}",
             f"{t['successes']}/{t['n']} succeed" + (f" {ci_s}" if ci_s else "")
             + (f" ({fails})" if fails else ""),
             paper)
        )  # fmt: skip
    for c, cr in results["crawl"].items():
        per_s = collision_rate_text(cr["collisions"], cr["distance_m"])
        paper = f"≈140 m, 8 collisions ({paper_crawl_text()} / 100 m)" if c == "lstm" else "—"
        extra = f", {cr['stuck_recoveries']} stuck" if cr["stuck_recoveries"] else ""
        rows.append(
            (f"crawl {c}",
             f"{cr['distance_m']:.1f} m, {cr['collisions']} collisions ({per_s} / 100 m){extra}",
             paper)
        )  # fmt: skip
    w0 = max(len(r[0]) for r in rows)
    w1 = max(len(r[1]) for r in rows)
    lines = [f"{a:<{w0}}  {b:<{w1}}  {c}" for a, b, c in rows]
    lines.insert(1, "-" * len(lines[0]))
    for c, t in results["trials"].items():
        per_kind = t.get("by_target", {}).items()
        kinds = ", ".join(f"{k} {v['successes']}/{v['n']}" for k, v in per_kind)
        if kinds:
            lines.append(f"  {c} by aimed obstacle: {kinds}")
    for c, cr in results["crawl"].items():
        if cr.get("segment_dispersion") is not None:
            lines.append(f"  crawl {c}: {dispersed_rate_text(cr)}")
    tm = results["timing"]
    lines.append(
        f"(trial path {cfg['trial_path_m']:g} m, timeout {cfg['trial_timeout_s']:g} s, start "
        f"{cfg['start_distance_m'][0]:g}-{cfg['start_distance_m'][1]:g} m from an obstacle; "
        f"evaluation arenas; seed {cfg['seed']}; camera {cfg.get('camera_hz', '?')} Hz, "
        f"{perception_label(cfg.get('perception', 'grey'))}{_errors_label(cfg)}, "
        f"{cfg.get('lighting', 'headlight')} lighting; "
        + (f"LSTM gain {cfg['lstm_gain']:g}; " if cfg.get("lstm_gain", 1.0) != 1.0 else "")
        + f"{tm['wall_s']:.0f} s wall on "
        f"{cfg['workers']} workers, {tm['real_time_factor_per_core']}x real time per core; "
        "[ ]: 95 % intervals, Wilson for trials, exact Poisson for collisions)"
    )
    mujoco_version = cfg.get("versions", {}).get("mujoco", MUJOCO_MEASURED)
    if mujoco_version != MUJOCO_MEASURED:
        lines.append(
            f"note: MuJoCo {mujoco_version}, not the {MUJOCO_MEASURED} the shipped weights and "
            "the docs' numbers come from; counts can differ from the docs'"
        )
    return "\n".join(lines)


def paper_trials_text() -> str:
    """The paper's trial interval as printed, "[64-95 %]"."""
    return success_interval_text(PAPER["trials"]["lstm"]["successes"], PAPER["trials"]["lstm"]["n"])


def paper_crawl_text() -> str:
    """The paper's crawl rate as printed, "5.7 [2.5-11.3]" (8 in 140 m)."""
    crawl = PAPER["crawl"]["lstm"]
    return collision_rate_text(crawl["collisions"], crawl["distance_m"])
