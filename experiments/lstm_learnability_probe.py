"""Probe: is the 2-16-1 LSTM (or its training) what limits the closed loop?

Relabel the expert-guided training data (the ``trajectories.npz`` that
``bioavoid train hexapod`` writes) with the hand-made looming-sum reference of
``experiments/lgmd_detector_ceiling.py`` (u_left + u_right more than 0.05 above
its 4 s average → e = 0.5 for 2 s), computed from the same (u_left, u_right);
train the seed's 2-16-1 LSTM on it exactly as ``bioavoid train hexapod`` does
(lr 0.03, clip 0.05, arenas 4 and 6 held out), and run the 20 trials of
``bioavoid run`` at 5 Hz with it. Not the seed's method (its labels come from the
guide, not from a rule) — a test of whether the network can learn and use what
the inputs carry::

    MUJOCO_GL=egl python experiments/lstm_learnability_probe.py DIR/trajectories.npz [ITERATIONS]

Measured values are in ``sims/README.md``.
"""

import multiprocessing as mp
import os
import sys
import tempfile

import numpy as np
from lgmd_detector_ceiling import LoomingSumDetector

DT, THETA, HOLD_S = 0.2, 0.05, 2.0


def reference_labels(u: np.ndarray) -> np.ndarray:
    rule = LoomingSumDetector(DT, THETA, HOLD_S, side="right")
    out = np.zeros(len(u))
    for t, (ul, ur) in enumerate(u):
        rule.step(float(ul), float(ur))
        out[t] = rule.last_error
    return out


def trial(args: tuple[int, str]) -> str:
    from bioavoid import Lstm
    from bioavoid.experiments import trials as T

    os.environ.setdefault("MUJOCO_GL", "egl")
    env = T.make_env(camera_rate=1.0 / DT)
    return T.run_trial(env, "lstm", Lstm.load(args[1]), seed=0, index=args[0])["outcome"]


if __name__ == "__main__":
    from bioavoid.train import fit_lstm

    data = np.load(sys.argv[1])
    iterations = int(sys.argv[2]) if len(sys.argv) > 2 else 1000
    n = sum(1 for k in data if k.startswith("u_left_"))
    inputs = [np.stack([data[f"u_left_{k}"], data[f"u_right_{k}"]], 1) for k in range(n)]
    labels = [reference_labels(u) for u in inputs]
    val = [4, 6]
    train = [k for k in range(n) if k not in val]
    model, _ = fit_lstm(
        [inputs[k] for k in train],
        [(labels[k] + 0.5)[:, None] for k in train],
        iterations=iterations,
        lr=0.03,
        clip_norm=0.05,
        validation_data=([inputs[k] for k in val], [(labels[k] + 0.5)[:, None] for k in val]),
        progress=False,
    )
    pred, target = [], []
    for k in val:
        model.reset()
        pred.append(model.forward(inputs[k])[:, 0] - 0.5)
        target.append(labels[k])
    p, y = np.concatenate(pred), np.concatenate(target)
    path = os.path.join(tempfile.mkdtemp(), "relabelled.npz")
    model.save(path)
    with mp.get_context("spawn").Pool(os.cpu_count() or 1) as pool:
        outcomes = pool.map(trial, [(i, path) for i in range(20)])
    print(
        f"{iterations} iterations: held-out MSE {np.mean((p - y) ** 2):.4f} (variance "
        f"{np.var(y):.4f}), turn/no-turn agreement {np.mean((p >= 0.2) == (y > 0)):.2f}; "
        f"trials {outcomes.count('success')}/20"
    )
