"""Probe: one DAgger round for the nearness perception's LSTM.

The seventh session found that the fit with the lowest one-step validation loss
steered worst in closed loop (8/20 against 15/20): in closed loop the network's
own errors take it to states the guide's walks never showed. DAgger (Ross et
al. 2011) answers that: the network steers, the guide labels. One round, fixed
before running it:

- the ten walks of ``bioavoid train hexapod --perception nearness``
  (``DIR/trajectories.npz``) and its kept weights (``WEIGHTS``);
- ten more walks of 2253 frames (5 Hz) on training arenas 100–109, the
  shipped network steering on each frame with probability 1 − β = 0.5, the
  ``ReactiveGuide`` otherwise, the guide's e recorded on every frame
  (``collect.run_expert(..., learner=WEIGHTS, beta=0.5)``);
- four fits on all twenty walks as the command fits (1000 Adam steps, lr 0.03,
  clip 0.05, 20 % of the walks held out by fit 0's seed, the same held-out walks
  for the others, initial weights from seeds 0–3), the kept one chosen by the
  command's closed-loop selection (20 aimed trials on training-family arenas of
  trial seed 500);
- the kept network and every fit saved to ``OUT/``; evaluate with
  ``bioavoid run --perception nearness --weights OUT/dagger.npz``.

Exploratory (≈ 8 min on 2 cores)::

    MUJOCO_GL=egl python experiments/dagger_nearness_probe.py DIR/trajectories.npz WEIGHTS OUT

Measured values are in ``sims/README.md`` ("The nearness perception in the package").
"""

import multiprocessing as mp
import os
import sys

import numpy as np
from bioavoid.experiments.collect import load_trajectories, run_expert, save_trajectories
from bioavoid.experiments.selection import closed_loop_successes, selection_seed
from bioavoid.train import HEXAPOD_RECIPE, fit_candidates

BETA = 0.5
ARENAS = range(100, 110)
OPTIONS = {**HEXAPOD_RECIPE, "progress": False}  # bioavoid train hexapod's defaults


def _walk(args: tuple[int, str]):
    arena, learner = args
    os.environ.setdefault("MUJOCO_GL", "egl")
    return run_expert(
        arena, 2253, camera_rate=5.0, perception="nearness", teacher="reactive",
        learner=learner, beta=BETA,
    )  # fmt: skip


if __name__ == "__main__":
    data, weights, out = sys.argv[1:4]
    os.makedirs(out, exist_ok=True)
    walks = load_trajectories(data)
    with mp.get_context("spawn").Pool(os.cpu_count() or 1) as pool:
        extra = pool.map(_walk, [(a, weights) for a in ARENAS])
    save_trajectories(os.path.join(out, "dagger_trajectories.npz"), extra)
    e = np.concatenate([t.arrays["e"] for t in extra])
    print(
        f"DAgger walks: {sum(len(t) for t in extra)} samples, "
        f"{sum(t.distance_m for t in extra):.1f} m, {sum(t.collisions for t in extra)} "
        f"collisions, guide turning {np.mean(e != 0):.0%}",
        flush=True,
    )
    walks += extra
    x, y = [t.inputs for t in walks], [t.targets for t in walks]
    fits = fit_candidates(x, y, fits=4, seed=0, validation=0.2, **OPTIONS)
    held = sorted(set(fits[0][1].val_indices))
    paths = []
    for k, (model, _) in enumerate(fits):
        paths.append(os.path.join(out, f"fit{k}.npz"))
        model.save(paths[-1])
    wins = closed_loop_successes(
        paths, perception="nearness", trials=20, seed=selection_seed(0), progress=False
    )
    val = [float(h.val_loss.min()) for _, h in fits]
    kept = max(range(len(fits)), key=lambda k: (wins[k], -val[k]))
    fits[kept][0].save(os.path.join(out, "dagger.npz"))
    print(f"held out walks {held}")
    for k in range(len(fits)):
        print(f"fit {k}: best validation {val[k]:.4f}, selection trials {wins[k]}/20")
    print(f"kept fit {kept}: {os.path.join(out, 'dagger.npz')}")
