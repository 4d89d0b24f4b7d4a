"""Seed 001 §III's experiments on the MuJoCo Khepera, in a pool of spawned workers.

One job is one world (a world seed): the worker builds the env once and runs every
setting of that world in it (summation form, K_c, u0), since building a world and
its renderer costs as much as most of a trial. A trial is seed 001's: 64 camera
frames (8 s at 8 Hz, §II.D), one LGMD step and one pair of wheel commands a frame
(:class:`~bioavoid.systems.khepera_lgmd.controller.LgmdWheelController`), ending on
time, not on a collision.

A corridor trial succeeds when the robot touches nothing (no robot–obstacle contact
in the env's ``collisions``) and stays in the corridor: its centre is never further
from the bend's centre line than half the corridor's width while it is within the
curved wall's 90° of arc (leaving through an end is not a failure). The paper gives
no criterion (spec 001 §6 item 16); this is the issue's "stays in the corridor and
touches nothing".
"""

from __future__ import annotations

import csv
import json
import os
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from bioavoid.evaluation.stats import success_interval_fields, success_interval_text
from bioavoid.systems.khepera_lgmd.protocol import PAPER, SUMMATIONS, RunConfig

__all__ = [
    "FRAMES",
    "Job",
    "Setting",
    "corridor_success",
    "format_table",
    "jobs_of",
    "run_experiment",
    "run_job",
]

#: Frames of a trial: "Each experiment lasts for about 8 seconds" at 8 Hz (§II.D).
FRAMES = 64
#: Half the curved wall's arc (deg about the bend's centre): where "in the corridor"
#: is checked.
WALL_HALF_ARC_DEG = 45.0
#: The hand trial's frame kept for the panorama strip (the hand is then ahead).
STRIP_FRAME = 12
#: Frames of Fig. 5b's "critical time" (§III).
CRITICAL = (10, 30)


@dataclass(frozen=True)
class Setting:
    """One trial in a job's world: its tag (which experiment it belongs to), the
    summation form, K_c and u0, and the env's reset seed (start jitter)."""

    tag: str
    summation: str
    kc: float
    u0: float
    reset_seed: int


@dataclass(frozen=True)
class Job:
    """A world and the trials run in it."""

    world: str
    world_seed: int
    entrance: str
    settings: tuple[Setting, ...]
    variant: int = -1
    start_pose: tuple[float, float, float] | None = None
    keep_strip: bool = False


def corridor_success(xy: np.ndarray, collisions: int) -> tuple[bool, bool]:
    """(success, stayed in the corridor) of a corridor trial with centre positions
    ``xy`` ((frames, 2), m) and ``collisions`` (module docstring)."""
    from bioavoid.systems.khepera_lgmd.worlds import (
        CORRIDOR_CENTRE,
        CORRIDOR_RADIUS_M,
        CORRIDOR_WIDTH_M,
    )

    dx = xy[:, 0] - CORRIDOR_CENTRE[0]
    dy = xy[:, 1] - CORRIDOR_CENTRE[1]
    radius = np.hypot(dx, dy)
    theta = np.degrees(np.arctan2(dx, dy))
    along = np.abs(theta) <= WALL_HALF_ARC_DEG
    inside = np.abs(radius - CORRIDOR_RADIUS_M) <= CORRIDOR_WIDTH_M / 2
    stayed = bool(np.all(inside | ~along))
    return stayed and collisions == 0, stayed


def _params(summation: str) -> Any:
    from bioavoid._core import LgmdParams

    return LgmdParams.yue_rind_binocular(summation=summation)


def run_job(job: Job) -> dict[str, Any]:
    """Every trial of ``job`` in one env; per trial its frames and outcome."""
    from bioavoid.systems.khepera_lgmd.controller import LgmdWheelController
    from bioavoid.systems.khepera_lgmd.env import KheperaLgmdEnv

    t0 = time.perf_counter()
    env = KheperaLgmdEnv(world=job.world, world_seed=job.world_seed, entrance=job.entrance)
    trials = []
    strip = None
    sim_s = 0.0
    for s in job.settings:
        ctl = LgmdWheelController(_params(s.summation), gain=s.kc, u0=s.u0)
        options: dict[str, Any] = {}
        if job.start_pose is not None:
            options["start_pose"] = job.start_pose
        obs, info = env.reset(seed=s.reset_seed, options=options)
        start = info["pose"].tolist()
        rows = []
        for f in range(FRAMES):
            cmd = ctl.step(obs)
            if job.keep_strip and f == STRIP_FRAME and strip is None:
                strip = np.asarray(obs).tolist()
            u_l, u_r = ctl.u
            obs, _, terminated, _, info = env.step(np.array(cmd, dtype=np.float32))
            x, y, yaw = info["pose"].tolist()
            rows.append(
                (f, round(info["time"], 4), x, y, yaw, u_l, u_r, ctl.e, cmd[0], cmd[1],
                 int(info["collisions"]), float(info["nearest_obstacle"]))
            )  # fmt: skip
            if terminated:
                break
        sim_s += info["time"]
        xy = np.array([[r[2], r[3]] for r in rows])
        collisions = int(info["collisions"])
        if job.world == "corridor":
            success, stayed = corridor_success(xy, collisions)
        else:
            success, stayed = collisions == 0, True
        trials.append(
            {
                "world": job.world,
                "world_seed": job.world_seed,
                "entrance": job.entrance,
                "variant": job.variant,
                **asdict(s),
                "start": start,
                "frames": rows,
                "collisions": collisions,
                "stayed": stayed,
                "success": bool(success),
                "min_clearance_m": float(min(r[11] for r in rows)),
            }
        )
    env.close()
    return {
        "trials": trials,
        "strip": strip,
        "sim_s": sim_s,
        "wall_s": time.perf_counter() - t0,
        "world": job.world,
        "world_seed": job.world_seed,
        "obstacles": [(o.kind, o.x, o.y, o.radius) for o in env.world.obstacles],
    }


def variant_seed(seed: int, i: int) -> int:
    """World seed of corridor variant ``i`` under experiment ``seed`` (never 0, the
    paper's nominal layout)."""
    return seed * 1000 + i + 1


def jobs_of(config: RunConfig) -> list[Job]:
    """The run's jobs: the paper's trials, the hand pair, one job per variant."""
    from bioavoid.systems.khepera_lgmd.worlds import ENTRANCES

    default = config.summation
    others = [f for f in SUMMATIONS if f != default] if config.compare_summations else []
    forms = [default, *others]
    base_kc, base_u0 = 15.0, 6.0
    jobs: list[Job] = []
    # Fig. 3: 2 trials towards one end, 3 towards the other, in the nominal world; the
    # env's start jitter (±1 cm, ±10°) makes their starts differ.
    for entrance, count, offset in (("west", 2, 0), ("east", 3, 2)):
        settings = tuple(
            Setting(f"paper:{form}", form, base_kc, base_u0, config.seed * 100 + offset + k)
            for k in range(count)
            for form in forms
        )
        jobs.append(Job("corridor", 0, entrance, settings))
    # Figs. 4–5: one start pose, with and without the hand, every form.
    pose = ENTRANCES["hand"]["west"]
    for world in ("hand", "no-hand"):
        settings = tuple(Setting(f"{world}:{f}", f, base_kc, base_u0, 0) for f in forms)
        jobs.append(
            Job(world, config.seed, "west", settings, start_pose=pose, keep_strip=world == "hand")
        )
    for i in range(config.trials):
        ws = variant_seed(config.seed, i)
        variant = [Setting(f"variant:{f}", f, base_kc, base_u0, ws) for f in forms]
        if i < config.n_sweep:
            variant += [
                Setting(f"kc:{kc:g}", default, kc, base_u0, ws) for kc in config.kc if kc != base_kc
            ]
            variant += [
                Setting(f"u0:{u:g}", default, base_kc, u, ws) for u in config.u0 if u != base_u0
            ]
        entrance = "west" if i % 2 == 0 else "east"
        jobs.append(Job("corridor", ws, entrance, tuple(variant), variant=i))
    # Longest first, so that the pool does not end on one long job.
    return sorted(jobs, key=lambda j: -len(j.settings))


def _block(trials: list[dict[str, Any]]) -> dict[str, Any]:
    s = sum(t["success"] for t in trials)
    n = len(trials)
    return {
        "n": n,
        "successes": int(s),
        "success_rate_ci95": success_interval_fields(int(s), n),
        "collisions": int(sum(t["collisions"] > 0 for t in trials)),
        "left_corridor": int(sum(not t["stayed"] for t in trials)),
    }


def _flow(trials: list[dict[str, Any]]) -> dict[str, Any]:
    """Excitation and turning of a sweep point: mean |e| and mean |u_l − u_r| over
    every frame, and the mean of the maximum u of either side."""
    e = np.array([r[7] for t in trials for r in t["frames"]])
    diff = np.array([abs(r[8] - r[9]) for t in trials for r in t["frames"]])
    u_max = np.array([max(max(r[5], r[6]) for r in t["frames"]) for t in trials])
    return {
        "mean_abs_e": float(np.mean(np.abs(e))) if e.size else None,
        "mean_abs_command_difference": float(np.mean(diff)) if diff.size else None,
        "mean_peak_u": float(np.mean(u_max)) if u_max.size else None,
    }


def _monotone(values: list[float | None]) -> bool | None:
    if len(values) < 2 or any(v is None for v in values):
        return None
    return all(b > a for a, b in zip(values, values[1:], strict=False))  # type: ignore[operator]


def _num(v: float | None, fmt: str) -> str:
    return "—" if v is None else format(v, fmt)


def _hand_block(hand: dict[str, Any], no_hand: dict[str, Any]) -> dict[str, Any]:
    e = np.array([r[7] for r in hand["frames"]])
    half = len(e) // 2
    fin_h = np.array(hand["frames"][-1][2:4])
    fin_n = np.array(no_hand["frames"][-1][2:4])
    cmd = np.array([[r[8], r[9]] for r in hand["frames"]])
    return {
        "e_first_half_mean": float(e[:half].mean()),
        "e_second_half_mean": float(e[half:].mean()),
        "right_turn_frames_first_half": int(np.sum(cmd[:half, 0] > cmd[:half, 1])),
        "left_turn_frames_second_half": int(np.sum(cmd[half:, 1] > cmd[half:, 0])),
        "final_distance_m": float(np.linalg.norm(fin_h - fin_n)),
        "collisions": hand["collisions"],
        "min_clearance_m": hand["min_clearance_m"],
    }


def _no_hand_block(no_hand: dict[str, Any], u0: float) -> dict[str, Any]:
    dev = [r[0] for r in no_hand["frames"] if (r[8], r[9]) != (round(u0), round(u0))]
    inside = [f for f in dev if CRITICAL[0] <= f <= CRITICAL[1]]
    return {
        "deviating_frames": [dev[0], dev[-1]] if dev else [None, None],
        "n_deviating": len(dev),
        "n_in_10_30": len(inside),
        "share_in_10_30": len(inside) / len(dev) if dev else 0.0,
        "collisions": no_hand["collisions"],
    }


def _summaries(trials: list[dict[str, Any]], config: RunConfig) -> dict[str, Any]:
    by_tag: dict[str, list[dict[str, Any]]] = {}
    for t in trials:
        by_tag.setdefault(t["tag"], []).append(t)
    for group in by_tag.values():
        group.sort(key=lambda t: (t["variant"], t["entrance"], t["reset_seed"]))
    default = config.summation
    forms = [f for f in SUMMATIONS if f"variant:{f}" in by_tag or f"paper:{f}" in by_tag]
    by_summation = {}
    for f in forms:
        hand = by_tag[f"hand:{f}"][0]
        no_hand = by_tag[f"no-hand:{f}"][0]
        by_summation[f] = {
            "paper_trials": _block(by_tag.get(f"paper:{f}", [])),
            "variants": _block(by_tag.get(f"variant:{f}", [])),
            "hand": _hand_block(hand, no_hand),
            "no_hand": _no_hand_block(no_hand, 6.0),
        }
    sweep_n = config.n_sweep
    base = [t for t in by_tag.get(f"variant:{default}", []) if t["variant"] < sweep_n]
    kc_sweep = []
    for kc in config.kc:
        group = base if kc == 15.0 else by_tag.get(f"kc:{kc:g}", [])
        kc_sweep.append({"kc": kc, **_block(group), **_flow(group)})
    speed_sweep = []
    for u in config.u0:
        group = base if u == 6.0 else by_tag.get(f"u0:{u:g}", [])
        speed_sweep.append({"u0": u, **_block(group), **_flow(group)})
    ordered_u = sorted(speed_sweep, key=lambda r: r["u0"])
    ordered_k = sorted(kc_sweep, key=lambda r: r["kc"])
    trend = {
        "speed_raises_excitation": _monotone([r["mean_abs_e"] for r in ordered_u]),
        "speed_raises_turning": _monotone([r["mean_abs_command_difference"] for r in ordered_u]),
        "gain_raises_turning": _monotone([r["mean_abs_command_difference"] for r in ordered_k]),
    }
    d = by_summation[default]
    return {
        "summation": default,
        "corridor": {
            "paper_trials": d["paper_trials"],
            "variants": d["variants"],
            "by_summation": {
                f: {"paper_trials": b["paper_trials"], "variants": b["variants"]}
                for f, b in by_summation.items()
            },
        },
        "hand": d["hand"],
        "no_hand": d["no_hand"],
        "by_summation": by_summation,
        "kc_sweep": kc_sweep,
        "speed_sweep": speed_sweep,
        "sweep_variants": sweep_n,
        "optic_flow_trend": trend,
    }


CSV_COLUMNS = (
    "tag", "world", "world_seed", "variant", "entrance", "summation", "kc", "u0",
    "reset_seed", "frame", "time_s", "x_m", "y_m", "yaw_rad", "u_left", "u_right", "e",
    "command_left", "command_right", "collisions", "nearest_obstacle_m",
)  # fmt: skip


def _write_csv(path: Path, trials: list[dict[str, Any]]) -> None:
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(CSV_COLUMNS)
        for t in trials:
            head = [t["tag"], t["world"], t["world_seed"], t["variant"], t["entrance"],
                    t["summation"], t["kc"], t["u0"], t["reset_seed"]]  # fmt: skip
            for r in t["frames"]:
                w.writerow(head + [r[0], r[1], *(f"{v:.6g}" for v in r[2:8]), *r[8:11],
                                   f"{r[11]:.4f}"])  # fmt: skip


def run_experiment(
    config: RunConfig, out: Path, *, workers: int | None = None, progress: bool = True
) -> dict[str, Any]:
    """Run every job of ``config`` on ``workers`` processes (all cores by default)
    and write ``out``: results.json, frames.csv and (``config.plots``) the PNGs."""
    from tqdm import tqdm

    from bioavoid.evaluation.parallel import imap_unordered, runs_here

    t0 = time.perf_counter()
    out.mkdir(parents=True, exist_ok=True)
    jobs = jobs_of(config)
    n_workers = max(1, min(workers or os.cpu_count() or 1, len(jobs)))
    results: list[dict[str, Any]] = []
    bar = tqdm(total=len(jobs), desc="khepera-lgmd", unit="world", disable=not progress)
    try:
        if runs_here(n_workers):
            for job in jobs:
                results.append(run_job(job))
                bar.update()
        else:
            for r in imap_unordered(run_job, jobs, n_workers):
                results.append(r)
                bar.update()
    finally:
        bar.close()
    trials = [t for r in results for t in r["trials"]]
    summary = _summaries(trials, config)
    sim_s = sum(r["sim_s"] for r in results)
    job_wall = sum(r["wall_s"] for r in results)
    files = {"results": str(out / "results.json"), "frames": str(out / "frames.csv")}
    order = sorted(trials, key=lambda t: (t["tag"], t["variant"], t["entrance"], t["reset_seed"]))
    _write_csv(out / "frames.csv", order)
    if config.plots:
        from bioavoid.systems.khepera_lgmd import plots

        files.update(plots.write_all(out, results, trials, config.summation))
    wall = time.perf_counter() - t0
    res = {
        **summary,
        "real_time_factor": round(sim_s / job_wall, 2) if job_wall > 0 else None,
        "real_time_factor_note": "simulated s per worker-process s, rendering and world "
        "building included (per core)",
        "timing": {
            "wall_s": round(wall, 2),
            "workers": n_workers,
            "simulated_s": round(sim_s, 2),
            "job_s": round(job_wall, 2),
            "real_time_factor_per_core": round(sim_s / job_wall, 2) if job_wall > 0 else None,
            "real_time_factor_overall": round(sim_s / wall, 2) if wall > 0 else None,
            "trials": len(trials),
            "worlds": len(jobs),
        },
        "config": {
            "seed": config.seed,
            "trials": config.trials,
            "summation": config.summation,
            "compare_summations": config.compare_summations,
            "kc": list(config.kc),
            "u0": list(config.u0),
            "sweep_variants": config.n_sweep,
            "frames": FRAMES,
        },
        "paper": PAPER,
        "files": files,
    }
    (out / "results.json").write_text(json.dumps(res, indent=2, allow_nan=False) + "\n")
    return res


def _rate_text(b: dict[str, Any]) -> str:
    if not b["n"]:
        return "—"
    ci = success_interval_text(b["successes"], b["n"])
    return f"{b['successes']}/{b['n']} {ci} ({b['collisions']} touched, {b['left_corridor']} left)"


def format_table(results: dict[str, Any]) -> str:
    """This run's numbers beside seed 001 §III's."""
    rows = [("", "this run (simulation)", "seed 001 (real robot)")]
    for f, b in results["corridor"]["by_summation"].items():
        mark = " *" if f == results["summation"] else ""
        rows.append((f"corridor 5 trials, {f}{mark}", _rate_text(b["paper_trials"]),
                     "5 reasonable paths" if mark else "—"))  # fmt: skip
        rows.append((f"corridor variants, {f}{mark}", _rate_text(b["variants"]), "—"))
    for f, b in results["by_summation"].items():
        h, nh = b["hand"], b["no_hand"]
        mark = " *" if f == results["summation"] else ""
        rows.append(
            (f"hand: mean e 1st/2nd half, {f}{mark}",
             f"{h['e_first_half_mean']:+.4f} / {h['e_second_half_mean']:+.4f}, "
             f"{h['final_distance_m'] * 100:.1f} cm apart",
             "right, then back left" if mark else "—")
        )  # fmt: skip
        first, last = nh["deviating_frames"]
        span = "none" if first is None else f"{first}-{last}"
        rows.append(
            (f"no hand: frames off (6, 6), {f}{mark}",
             f"{span}, {nh['n_deviating']} frames ({nh['share_in_10_30']:.0%} in 10-30)",
             "mainly 10-30" if mark else "—")
        )  # fmt: skip
    for r in results["kc_sweep"]:
        rows.append((f"K_c {r['kc']:g}", f"{_rate_text(r)}, |ul-ur| "
                     f"{_num(r['mean_abs_command_difference'], '.2f')}", "15 used"))  # fmt: skip
    for r in results["speed_sweep"]:
        flow = (f"|e| {_num(r['mean_abs_e'], '.4f')}, "
                f"|ul-ur| {_num(r['mean_abs_command_difference'], '.2f')}")  # fmt: skip
        rows.append((f"u0 {r['u0']:g}", f"{_rate_text(r)}, {flow}", "6 used"))
    w0 = max(len(r[0]) for r in rows)
    w1 = max(len(r[1]) for r in rows)
    lines = [f"{a:<{w0}}  {b:<{w1}}  {c}" for a, b, c in rows]
    lines.insert(1, "-" * len(lines[0]))
    tr = results["optic_flow_trend"]
    tm = results["timing"]
    lines.append(
        f"(* the system's summation; sweeps on {results['sweep_variants']} variants; faster "
        f"u0 raises |e|: {tr['speed_raises_excitation']}, turning: {tr['speed_raises_turning']}; "
        f"higher K_c raises turning: {tr['gain_raises_turning']})"
    )
    lines.append(
        f"({tm['trials']} trials in {tm['worlds']} worlds, {tm['wall_s']:.1f} s on "
        f"{tm['workers']} workers, {tm['real_time_factor_per_core']}x real time per core)"
    )
    return "\n".join(lines)
