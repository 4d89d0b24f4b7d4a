"""Probe: score LSTM weights files on the closed-loop selection trials (training side).

The trials of ``bioavoid train hexapod --select closed-loop`` (aimed trials,
LSTM controller, 4 m without contact, 5 Hz) on training-family arenas of trial
seed 500 (``selection_seed(0)``), so weights from different training runs can be
compared on the same trials without touching the evaluation arenas::

    MUJOCO_GL=egl python experiments/selection_score_probe.py [--trials N] \
        [--perception P] [--lighting L] WEIGHTS...

Prints each file with its successes out of N (100). ≈ 4 min per 100 trials on
2 cores. Measured values are in ``sims/README.md`` ("Turning into what it passed").
"""

from __future__ import annotations

import argparse
import os

os.environ.setdefault("MUJOCO_GL", "egl")

from bioavoid.experiments.selection import closed_loop_successes, selection_seed  # noqa: E402

if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("weights", nargs="+", help="LSTM weights files (.npz)")
    ap.add_argument("--trials", type=int, default=100, help="selection trials per file (100)")
    ap.add_argument(
        "--perception", default="nearness", help="grey | grey-derotated | nearness (nearness)"
    )
    ap.add_argument("--lighting", default="headlight", help="headlight | room (headlight)")
    args = ap.parse_args()
    wins = closed_loop_successes(
        args.weights,
        perception=args.perception,
        lighting=args.lighting,
        trials=args.trials,
        seed=selection_seed(0),
        camera_rate=5.0,
        progress=False,
    )
    for path, won in zip(args.weights, wins, strict=True):
        print(f"{path}: {won}/{args.trials}")
