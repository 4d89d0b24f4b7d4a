"""Seed 002's ablations (spec 002 §9 B6): what each unstated reading changes, measured
by learning from several random initialisations and a greedy run of 3000 steps from
the start, as ``bioavoid train khepera-q`` and ``bioavoid run khepera-q`` do.

Variants (each against its baseline, the shipped recipe):

- ``A_swapped`` / ``B_swapped``: the reward tables read the other way round
  (Pitfall 1): obstacle avoidance with +0.05 for forward, wall following with +0.30;
- ``D_inverted``: D's +0.5 bonus paid when fewer fused inputs exceed 200 next, not
  more (Pitfall 5);
- ``A_ds0-4`` / ``A_ds1-5``: five of the six forward sensors define a collision
  (Pitfall 3);
- ``A_fixed_gamma``: the discount fixed at its final value from the first step
  instead of rising from 0.1 (§V.E: "should always start from a lower value");
- ``D_both`` / ``D_both_inverted``: D learnt in the ``"patches_both"`` look (a patch
  on both faces of every interior wall, so that one faces the start's pocket), with
  the bonus as printed and inverted: whether D keeps farther from black patches than
  from plain walls;
- ``A_shipped_both``: the shipped A networks (no learning) run in that look, the
  reference for D's distances (the IR cannot see a patch).

Run ``python studies/khepera_q_ablations.py --help``. It writes ``ablations.csv``
(one row a variant and seed) and prints a table. Every variant learns like a shipped
network (up to the recipe's step budget), so the whole study takes hours on two
cores; ``--variants`` and ``--seeds`` run a part of it.
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import os
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path
from typing import Any

import numpy as np
from bioavoid import QNetwork
from bioavoid.systems.khepera_q.learning import evaluate, learn, passes
from bioavoid.systems.khepera_q.train import learn_config, network_name
from bioavoid.systems.khepera_q.weights import shipped_folder, shipped_recipe
from tqdm import tqdm

#: variant -> (controller, env overrides, learn-config overrides)
VARIANTS: dict[str, tuple[str, dict[str, Any], dict[str, Any]]] = {
    "A": ("A", {}, {}),
    "A_swapped": ("A", {"reward": "A_swapped"}, {}),
    "B": ("B", {}, {}),
    "B_swapped": ("B", {"reward": "B_swapped"}, {}),
    "D": ("D", {}, {}),
    "D_inverted": ("D", {"d_bonus": "inverted"}, {}),
    "A_ds0-4": ("A", {"collision_sensors": (0, 1, 2, 3, 4)}, {}),
    "A_ds1-5": ("A", {"collision_sensors": (1, 2, 3, 4, 5)}, {}),
    "A_fixed_gamma": ("A", {}, {"gamma0": "gamma_max"}),
    "D_both": ("D", {"look": "patches_both"}, {}),
    "D_both_inverted": ("D", {"look": "patches_both", "d_bonus": "inverted"}, {}),
    "A_shipped_both": ("A", {"look": "patches_both"}, {}),
}
#: variants that run the shipped networks instead of learning
SHIPPED = {"A_shipped_both"}


def run_one(job: tuple[str, int, int | None]) -> dict[str, Any]:
    variant, seed, steps = job
    controller, env_kwargs, overrides = VARIANTS[variant]
    cfg = learn_config(shipped_recipe(), controller, seed, **env_kwargs)
    changes = {k: getattr(cfg, v) if isinstance(v, str) else v for k, v in overrides.items()}
    if steps is not None:
        changes["steps"] = steps
    cfg = dataclasses.replace(cfg, **changes)
    if variant in SHIPPED:
        network = QNetwork.load(shipped_folder() / network_name(controller, seed))
        steps_to_learn = learning_collisions = None
    else:
        result = learn(cfg)
        network = result.network
        steps_to_learn = result.steps_to_learn
        learning_collisions = int(np.sum(result.collisions))
    ev = evaluate(network, controller, maze_seed=cfg.maze_seed, seed=1000 + seed,
                  env_kwargs=env_kwargs)  # fmt: skip
    band = cfg.min_band_fraction if controller == "B" else None
    return {
        "variant": variant,
        "seed": seed,
        "steps_to_learn": steps_to_learn,
        "learning_collisions": learning_collisions,
        "passing": passes(ev, cfg.min_forward_share, band, cfg.min_distance_m),
        "collisions": ev["collisions"],
        "forward_share": ev["action_share"]["forward"],
        "band_fraction": ev["band_fraction"],
        "side_collision_share": ev["side_collision_share"],
        "cells_visited": ev["cells_visited"],
        "near_patch_m": ev["near_patch_m"],
        "near_plain_m": ev["near_plain_m"],
    }


def _mean_m(rows: list[dict[str, Any]], key: str) -> str:
    """The mean of a distance (m) over the rows that have one, as cm; "-" if none."""
    values = [r[key] for r in rows if r[key] is not None]
    return f"{100 * np.mean(values):.1f} cm" if values else "-"


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--variants", nargs="+", default=list(VARIANTS), choices=list(VARIANTS))
    p.add_argument("--seeds", type=int, default=5, help="random initialisations a variant")
    p.add_argument("--steps", type=int, default=None, help="learning budget (the recipe's)")
    p.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    p.add_argument("--out", type=Path, default=Path("khepera_q_ablations"))
    args = p.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    jobs = [(v, s, args.steps) for v in args.variants for s in range(args.seeds)]
    rows = []
    with ProcessPoolExecutor(args.workers) as pool:
        futures = [pool.submit(run_one, j) for j in jobs]
        for f in tqdm(as_completed(futures), total=len(jobs), desc="ablations"):
            rows.append(f.result())
    rows.sort(key=lambda r: (args.variants.index(r["variant"]), r["seed"]))
    with open(args.out / "ablations.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print(f"{'variant':<17}{'learnt':>8}{'passing':>9}{'collision-free':>16}{'collisions':>12}"
          f"{'forward':>9}{'band':>7}{'near patch':>12}{'near plain':>12}")  # fmt: skip
    for v in args.variants:
        rs = [r for r in rows if r["variant"] == v]
        learnt = sum(r["steps_to_learn"] is not None for r in rs)
        learnt_s = "shipped" if v in SHIPPED else f"{learnt}/{len(rs)}"
        good = sum(r["passing"] for r in rs)
        free = sum(r["collisions"] == 0 for r in rs)
        print(f"{v:<17}{learnt_s:>8}{good:>6}/{len(rs):<2}{free:>13}/{len(rs):<2}"
              f"{np.mean([r['collisions'] for r in rs]):>12.1f}"
              f"{np.mean([r['forward_share'] for r in rs]):>9.2f}"
              f"{np.mean([r['band_fraction'] for r in rs]):>7.2f}"
              f"{_mean_m(rs, 'near_patch_m'):>12}{_mean_m(rs, 'near_plain_m'):>12}")  # fmt: skip
    print(f"wrote {args.out / 'ablations.csv'}")


if __name__ == "__main__":
    main()
