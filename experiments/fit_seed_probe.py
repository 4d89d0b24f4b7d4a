"""Probe: how much does the shipped LSTM's trial result depend on its fit seed?

``bioavoid train hexapod`` fits the 2-16-1 LSTM once, with ``--seed`` drawing the
arenas, the initial weights and the two held-out walks. This probe takes the data
such a run wrote (``trajectories.npz``, read with
``bioavoid.experiments.collect.load_trajectories``), refits the network on it exactly as the
command does (``experiments/range_input_probe.fit_as_shipped``: 1000 Adam steps,
lr 0.03, clip 0.05, 20 % of the walks held out, best-validation weights kept) with
each fit seed given, and runs the 20 LSTM trials of ``bioavoid run`` (seed 0,
evaluation arenas, 4 m, 5 Hz) with each network. Fit seed 0 is the shipped
network (the command's weights are bit-identical to the shipped ones).
Exploratory (about 30 s per seed on 2 cores)::

    MUJOCO_GL=egl bioavoid train hexapod --out DIR --seed 0
    MUJOCO_GL=egl python experiments/fit_seed_probe.py DIR/trajectories.npz 0 1 2 3 4 5

Measured values are in ``sims/README.md`` ("Rotation removed on the ring, the
paper's reading of its RNN", item 5).
"""

import multiprocessing as mp
import os
import sys
import tempfile

import numpy as np
from bioavoid.experiments.collect import load_trajectories
from range_input_probe import best_validation, fit_as_shipped, lstm_trial

if __name__ == "__main__":
    os.environ.setdefault("MUJOCO_GL", "egl")
    trajs = load_trajectories(sys.argv[1])
    for fit_seed in (int(v) for v in sys.argv[2:] or ["0"]):
        model, history, baseline = fit_as_shipped(trajs, seed=fit_seed)
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "lstm.npz")
            model.save(path)
            with mp.get_context("fork").Pool(os.cpu_count() or 1) as pool:
                runs = pool.map(lstm_trial, [(path, i) for i in range(20)])
        ok = sum(r[1] == "success" for r in runs)
        print(
            f"fit seed {fit_seed}: training loss {history.loss[0]:.4f} -> {history.loss[-1]:.4f}, "
            f"best validation {best_validation(history):.4f}, baseline {baseline:.4f}; "
            f"{ok}/20 trials, mean path {np.mean([r[2] for r in runs]):.2f} m",
            flush=True,
        )
