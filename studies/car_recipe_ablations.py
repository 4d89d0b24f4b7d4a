"""Seed 003, bioavoid's recipe taken apart: what each of its choices changes, measured
as ``bioavoid train car`` and ``bioavoid run car`` do (REINFORCE from a seed, then
the greedy policy on 100 seeded random starts of each condition, kinematic engine).

Variants (each the shipped recipe ``recipes/bioavoid.toml`` with one change):

- ``bioavoid``: the recipe as shipped;
- ``mean_baseline``: returns less their batch mean instead of the linear value
  baseline;
- ``no_clearance``: without the clearance penalty;
- ``sigma_0.3``: Gaussian exploration of spread 0.3 instead of 0.5;
- ``no_entropy``: without the entropy bonus;
- ``no_validation``: the last policy instead of the best validation check's;
- ``warmup``: the first 4000 episodes in the open arena only (a curriculum);
- ``more_static``: the static condition drawn twice as often;
- ``class_exploration``: the authors' exploration (a class drawn from (P(L), P(R)),
  steering ±|P(L) − P(R)|) instead of the Gaussian.

Run ``python studies/car_recipe_ablations.py --help``. It writes ``ablations.csv``
(one row a variant and seed: goal, collision, timeout and circling counts per
condition, and the training's seconds) and prints a table. A variant trains for the
recipe's episodes (a few minutes a seed on one core); ``--variants``, ``--seeds``
and ``--episodes`` run a part of it.
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import os
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from importlib import resources
from pathlib import Path
from typing import Any

from bioavoid.config import load_config
from bioavoid.systems.car.evaluation import evaluate_policy
from bioavoid.systems.car.reinforce import train_batched
from bioavoid.systems.car.runner import RECIPE_ENV
from bioavoid.systems.car.scenario import CONDITIONS
from bioavoid.systems.car.train import TrainConfig, reinforce_config
from tqdm import tqdm

#: variant -> overrides of the shipped recipe
VARIANTS: dict[str, dict[str, Any]] = {
    "bioavoid": {},
    "mean_baseline": {"advantage": "normalized"},
    "no_clearance": {"clearance_m": None},
    "sigma_0.3": {"sigma": 0.3},
    "no_entropy": {"entropy": 0.0},
    "no_validation": {"validate_every": 0},
    "warmup": {"warmup": 4000},
    "more_static": {"conditions": ("open", "static", "static", "moving")},
    "class_exploration": {"exploration": "class"},
}


def shipped_recipe() -> TrainConfig:
    path = resources.files("bioavoid") / "systems" / "car" / "recipes" / "bioavoid.toml"
    return load_config(TrainConfig, str(path), "car")


def run_job(job: tuple[str, int, int | None, int]) -> dict[str, Any]:
    variant, seed, episodes, starts = job
    changes = dict(VARIANTS[variant])
    if episodes is not None:
        changes["episodes"] = episodes
    config = dataclasses.replace(shipped_recipe(), **changes)
    t = time.perf_counter()
    lstm, _ = train_batched(reinforce_config(config, seed))
    row: dict[str, Any] = {"variant": variant, "seed": seed, "episodes": config.episodes,
                           "train_s": round(time.perf_counter() - t, 1)}  # fmt: skip
    env = {**RECIPE_ENV["bioavoid"], "time_limit": 400}
    for c in CONDITIONS:
        counts, _ = evaluate_policy(lstm, c, n=starts, env_kwargs=env)
        for k in ("goal", "collision", "timeout", "circling"):
            row[f"{c}_{k}"] = counts[k]
    return row


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--variants", nargs="+", default=list(VARIANTS), choices=list(VARIANTS))
    ap.add_argument("--seeds", type=int, default=3, help="seeds 0..N-1 a variant")
    ap.add_argument("--episodes", type=int, default=None, help="episodes (default: recipe's)")
    ap.add_argument("--starts", type=int, default=100, help="random starts a condition")
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--out", type=Path, default=Path("report/car_ablations"))
    args = ap.parse_args()
    if args.seeds < 1 or args.starts < 1 or args.workers < 1:
        ap.error("--seeds, --starts and --workers must be >= 1")
    if args.episodes is not None and args.episodes < 1:
        ap.error("--episodes must be >= 1")
    args.out.mkdir(parents=True, exist_ok=True)
    jobs = [(v, s, args.episodes, args.starts) for v in args.variants for s in range(args.seeds)]
    rows = []
    with ProcessPoolExecutor(args.workers) as pool:
        futures = [pool.submit(run_job, j) for j in jobs]
        for f in tqdm(as_completed(futures), total=len(futures), desc="car ablations"):
            rows.append(f.result())
    rows.sort(key=lambda r: (args.variants.index(r["variant"]), r["seed"]))
    path = args.out / "ablations.csv"
    with open(path, "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    print(f"{'variant':18s} {'seed':>4s} " + " ".join(f"{c + ' goal':>12s}" for c in CONDITIONS))
    for r in rows:
        goals = " ".join(f"{r[f'{c}_goal']:>7d}/{args.starts:<4d}" for c in CONDITIONS)
        print(f"{r['variant']:18s} {r['seed']:>4d} {goals}")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
