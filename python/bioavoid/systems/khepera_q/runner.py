"""Seed 002 §V's evaluation on the MuJoCo Khepera II, in a pool of spawned workers.

One job is one network's greedy run of ``steps`` control steps from the fixed start
of its training maze (:func:`bioavoid.systems.khepera_q.learning.evaluate`); the
network travels to the worker as its weight arrays. Besides each controller's own
runs, controller A's networks also run in the patched maze (its IR cannot see the
patches): the reference for D's distance to the black patches.
"""

from __future__ import annotations

import csv
import json
import os
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from bioavoid.evaluation.report import json_default
from bioavoid.systems.khepera_q.config import CONTROL_PERIOD_S
from bioavoid.systems.khepera_q.protocol import PAPER, RunConfig
from bioavoid.systems.khepera_q.train import MANIFEST, TrainConfig, network_name
from bioavoid.systems.khepera_q.weights import shipped_folder, shipped_recipe

__all__ = ["LABELS", "Job", "format_table", "run_experiment", "run_job"]

#: What each controller is (seed 002 §IV).
LABELS = {
    "A": "IR obstacle avoidance",
    "B": "IR wall following",
    "C": "camera, 8 segment means",
    "C64": "camera, 64 raw pixels",
    "D": "IR + camera, fuzzy fusion",
}


@dataclass(frozen=True)
class Job:
    """One greedy run: the network (weights), its controller and seed, the maze and
    its look (None: the controller's), the run's length and noise seed, and whether
    to record the path."""

    controller: str
    seed: int
    weights: dict[str, Any]
    maze_seed: int
    steps: int
    noise_seed: int
    look: str | None = None
    record: bool = False


def run_job(job: Job) -> dict[str, Any]:
    """A worker's function: the greedy run of ``job`` and its wall time."""
    from bioavoid import QNetwork
    from bioavoid.systems.khepera_q.learning import evaluate

    t = time.perf_counter()
    net = QNetwork.from_weights(job.weights)
    ev = evaluate(net, job.controller, maze_seed=job.maze_seed, steps=job.steps,
                  seed=job.noise_seed, look=job.look, record=job.record)  # fmt: skip
    if job.record:
        from bioavoid.systems.khepera_q.learning import CONTROLLERS, _env

        env = _env(CONTROLLERS[job.controller], job.maze_seed,
                   {} if job.look is None else {"look": job.look})  # fmt: skip
        ev["maze"] = env.maze_drawing()
        env.close()
    return {"controller": job.controller, "seed": job.seed, "look": job.look,
            "wall_s": time.perf_counter() - t, **ev}  # fmt: skip


def _networks(config: RunConfig, out: Path, workers: int | None,
              progress: bool) -> tuple[Path, dict[str, Any]]:  # fmt: skip
    """The folder of the networks and their manifest: the shipped ones, or (with
    ``train``) learnt now with the shipped recipe into ``out/networks``."""
    if config.train:
        from bioavoid.systems.khepera_q.train import train

        recipe = shipped_recipe()
        fields = {**recipe.__dict__, "controllers": config.controllers, "seeds": config.seeds}
        folder = out / "networks"
        train(TrainConfig(**fields), out, workers=workers, progress=progress, weights=folder)
    else:
        folder = shipped_folder()
    path = folder / MANIFEST
    if not path.is_file():
        raise FileNotFoundError(
            f"{path}: no manifest of trained networks; regenerate them with "
            "`bioavoid train khepera-q --config recipes/shipped.toml --out DIR` or run with --train"
        )
    with open(path) as fh:
        manifest = json.load(fh)
    return folder, manifest


def _load_weights(folder: Path, controller: str, seed: int) -> dict[str, Any]:
    from bioavoid import QNetwork

    path = folder / network_name(controller, seed)
    if not path.is_file():
        raise FileNotFoundError(
            f"{path}: no network of controller {controller} seed {seed}; regenerate it "
            "with `bioavoid train khepera-q --config recipes/shipped.toml --out DIR` or "
            "run with --train"
        )
    return QNetwork.load(path).weights()


def _side_share(runs: list[dict[str, Any]]) -> float | None:
    hits = sum(r["collisions"] for r in runs)
    if not hits:
        return None
    side = sum(r["collisions"] * (r["side_collision_share"] or 0.0) for r in runs)
    return round(side / hits, 4)


def _mean_of(runs: list[dict[str, Any]], key: str) -> float | None:
    vals = [r[key] for r in runs if r[key] is not None]
    return round(float(np.mean(vals)), 4) if vals else None


def _block(name: str, runs: list[dict[str, Any]], manifest: dict[str, Any]) -> dict[str, Any]:
    from bioavoid.systems.khepera_q.learning import passes

    learnt = {n["seed"]: n for n in manifest["networks"] if n["controller"] == name}
    recipe = manifest["recipe"]
    band = recipe["min_band_fraction"] if name == "B" else None
    cols = [r["collisions"] for r in runs]
    steps = [learnt[r["seed"]]["steps_to_learn"] for r in runs]
    return {
        "label": LABELS[name],
        "n_seeds": len(runs),
        "collisions_by_seed": cols,
        "collisions_per_3000": round(float(np.mean(cols)) * 3000 / runs[0]["steps"], 3),
        "seeds_collision_free": sum(c == 0 for c in cols),
        # The learning check's criterion on the evaluation run: no collision and
        # moving (a circling or spinning network avoids everything).
        "seeds_passing": sum(
            passes(r, recipe["min_forward_share"], band, recipe["min_distance_m"]) for r in runs
        ),
        "seeds_learnt": sum(s is not None for s in steps),
        "steps_to_learn": steps,
        "forward_share": [r["action_share"]["forward"] for r in runs],
        "cells_visited": [r["cells_visited"] for r in runs],
        "distance_m": [r["distance_m"] for r in runs],
        "band_fraction": _mean_of(runs, "band_fraction"),
        "band_fraction_by_seed": [r["band_fraction"] for r in runs],
        "side_collision_share": _side_share(runs),
        "side_collisions_by_seed": [
            round(r["collisions"] * (r["side_collision_share"] or 0.0)) for r in runs
        ],
    }


def run_experiment(
    config: RunConfig, out: Path, *, workers: int | None = None, progress: bool = True
) -> dict[str, Any]:
    """Every greedy run of ``config``; writes ``results.json``, ``runs.csv`` and the
    plots into ``out`` and returns the results."""
    from tqdm import tqdm

    from bioavoid.evaluation.parallel import imap_unordered

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    started = time.perf_counter()
    folder, manifest = _networks(config, out, workers, progress)
    maze_seed = int(manifest["recipe"]["maze_seed"])
    jobs: list[Job] = []
    for c in config.controllers:
        for s in range(config.seeds):
            w = _load_weights(folder, c, s)
            noise = 1000 * config.seed + s
            jobs.append(Job(c, s, w, maze_seed, config.steps, noise, record=s == 0))
            if c == "A" and "D" in config.controllers:
                jobs.append(Job(c, s, w, maze_seed, config.steps, noise, look="patches"))
    n_workers = max(1, min(workers or os.cpu_count() or 1, len(jobs)))
    runs: list[dict[str, Any]] = []
    bar = tqdm(total=len(jobs), desc="khepera-q", unit="run", disable=not progress)
    for r in imap_unordered(run_job, jobs, n_workers):
        runs.append(r)
        bar.update(1)
    bar.close()
    runs.sort(key=lambda r: (r["controller"], r["look"] or "", r["seed"]))
    own = {c: [r for r in runs if r["controller"] == c and r["look"] is None]
           for c in config.controllers}  # fmt: skip
    blocks = {c: _block(c, own[c], manifest) for c in config.controllers}
    if "C" in blocks and "C64" in blocks:
        blocks["C"]["raw64_collisions_per_3000"] = blocks["C64"]["collisions_per_3000"]
        blocks["C"]["raw64_seeds_collision_free"] = blocks["C64"]["seeds_collision_free"]
    if "D" in blocks:
        d = blocks["D"]
        d["seeds_no_side_collision"] = sum(n == 0 for n in d["side_collisions_by_seed"])
        d["near_patch_m"] = _mean_of(own["D"], "near_patch_m")
        d["near_plain_m"] = _mean_of(own["D"], "near_plain_m")
        ref = [r for r in runs if r["controller"] == "A" and r["look"] == "patches"]
        if ref:
            d["reference_A_near_patch_m"] = _mean_of(ref, "near_patch_m")
            d["reference_A_near_plain_m"] = _mean_of(ref, "near_plain_m")
    if "B" in blocks and "A" in blocks:
        blocks["B"]["band_fraction_A"] = blocks["A"]["band_fraction"]
    sim_s = sum(r["steps"] for r in runs) * CONTROL_PERIOD_S
    job_wall = sum(r["wall_s"] for r in runs)
    files: dict[str, str] = {}
    csv_path = out / "runs.csv"
    keys = ["controller", "look", "seed", "steps", "collisions", "side_collision_share",
            "distance_m", "cells_visited", "band_fraction", "near_patch_m",
            "near_plain_m"]  # fmt: skip
    with open(csv_path, "w", newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow([*keys, "forward_share"])
        for r in runs:
            writer.writerow([r[k] for k in keys] + [r["action_share"]["forward"]])
    files["runs.csv"] = str(csv_path)
    if config.plots:
        from bioavoid.systems.khepera_q.plots import plot_learning, plot_trajectories

        recorded = {r["controller"]: r for r in runs if "path" in r}
        shown = {
            c: {**recorded[c], "title": f"{c}: {LABELS[c]}\n{recorded[c]['collisions']} "
                "collisions (seed 0)"}
            for c in config.controllers if c in recorded
        }  # fmt: skip
        png = out / "trajectories.png"
        plot_trajectories(shown, {c: v["maze"] for c, v in shown.items()}, png)
        files["trajectories.png"] = str(png)
        nets = [n for n in manifest["networks"] if n["controller"] in config.controllers
                and n["seed"] < config.seeds]  # fmt: skip
        png = out / "learning_curves.png"
        plot_learning(nets, int(manifest["recipe"]["check_every"]), png)
        files["learning_curves.png"] = str(png)
    wall = time.perf_counter() - started
    results: dict[str, Any] = {
        "paper": PAPER,
        "config": {k: getattr(config, k) for k in config.__dataclass_fields__},
        "recipe": manifest["recipe"],
        "networks": "trained in this run" if config.train else "shipped",
        "maze_seed": maze_seed,
        "controllers": blocks,
        "real_time_factor": round(sim_s / job_wall, 2) if job_wall > 0 else None,
        "real_time_factor_note": "simulated s per worker-process s (per core)",
        "timing": {"wall_s": round(wall, 2), "workers": n_workers, "runs": len(runs)},
        "files": files,
    }
    path = out / "results.json"
    files["results.json"] = str(path)
    slim = [{k: v for k, v in r.items() if k not in ("path", "segments", "maze")} for r in runs]
    with open(path, "w") as fh:
        json.dump({**results, "runs": slim}, fh, indent=1, default=json_default)
    return results


def format_table(results: dict[str, Any]) -> str:
    """This run's numbers, a controller a row."""
    rows = [("controller", "passing", "collision-free", "collisions/3000", "forward", "band",
             "side share", "steps to learn")]  # fmt: skip
    for name, b in results["controllers"].items():
        fwd = np.mean(b["forward_share"])
        side = b["side_collision_share"]
        steps = ", ".join("–" if s is None else f"{s // 1000}k" for s in b["steps_to_learn"])
        rows.append((
            f"{name} ({b['label']})",
            f"{b['seeds_passing']}/{b['n_seeds']}",
            f"{b['seeds_collision_free']}/{b['n_seeds']}",
            f"{b['collisions_per_3000']:.1f}",
            f"{100 * fwd:.0f} %",
            f"{100 * b['band_fraction']:.0f} %",
            "—" if side is None else f"{100 * side:.0f} %",
            steps,
        ))  # fmt: skip
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    lines = ["  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)) for r in rows]
    d = results["controllers"].get("D")
    if d and d.get("near_patch_m") is not None:
        lines.append(
            f"D near walls: {100 * d['near_patch_m']:.1f} cm from black patches, "
            f"{100 * (d['near_plain_m'] or 0):.1f} cm from plain walls"
        )
    tm = results["timing"]
    lines.append(
        f"{tm['runs']} greedy runs in {tm['wall_s']:.0f} s ({tm['workers']} workers, "
        f"{results['real_time_factor']}x real time per core); networks: {results['networks']}"
    )
    return "\n".join(lines)
