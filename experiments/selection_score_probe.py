"""Probe: score LSTM weights files on the closed-loop selection trials (training side).

The trials of ``bioavoid train hexapod --select closed-loop`` (aimed trials,
LSTM controller, 4 m without contact, 5 Hz) on training-family arenas of trial
seed 500 (``selection_seed(0)``), so weights from different training runs can be
compared on the same trials without touching the evaluation arenas::

    MUJOCO_GL=egl python experiments/selection_score_probe.py [--trials N] \
        [--perception P] [--lighting L] [--crawl-m M] WEIGHTS...

Prints each file with its successes out of N (100; ``--trials 0``: none) and,
with ``--crawl-m M``, its collisions in an M m continuous crawl on
training-family layouts of the same seed (``selection.crawl_collisions``).
≈ 4 min per 100 trials on 2 cores of a 2.0 GHz Xeon. Measured values are in
``sims/README.md`` ("Turning into what it passed").
"""

from __future__ import annotations

import argparse
import os

os.environ.setdefault("MUJOCO_GL", "egl")

from bioavoid.experiments.selection import (  # noqa: E402
    closed_loop_successes,
    crawl_collisions,
    selection_seed,
)

if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("weights", nargs="+", help="LSTM weights files (.npz)")
    ap.add_argument("--trials", type=int, default=100, help="selection trials per file (100)")
    ap.add_argument(
        "--perception", default="nearness", help="grey | grey-derotated | nearness (nearness)"
    )
    ap.add_argument("--lighting", default="headlight", help="headlight | room (headlight)")
    ap.add_argument("--crawl-m", type=float, default=0.0, help="crawl per file, m (0: none)")
    args = ap.parse_args()
    common = {
        "perception": args.perception,
        "lighting": args.lighting,
        "seed": selection_seed(0),
        "camera_rate": 5.0,
        "progress": False,
    }
    if args.crawl_m > 0:
        crawls = crawl_collisions(args.weights, crawl_m=args.crawl_m, **common)
        for path, (hits, walked) in zip(args.weights, crawls, strict=True):
            print(f"{path}: crawl {hits} collisions in {walked:.1f} m", flush=True)
    if args.trials == 0:
        raise SystemExit(0)
    wins = closed_loop_successes(args.weights, trials=args.trials, **common)
    for path, won in zip(args.weights, wins, strict=True):
        print(f"{path}: {won}/{args.trials}")
