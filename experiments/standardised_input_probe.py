"""Probe: the default recipe's fits with standardised LSTM inputs.

The shipped default network (``bioavoid train hexapod --seed 0``) sees u_left,
u_right in [0.5, 1] (mean ≈ 0.83, s.d. ≈ 0.14 on the expert's walks). Here the
same walks, split, recipe (1000 Adam steps, lr 0.03, clip 0.05) and init seeds
0–3 are fitted on (u − μ) / σ, with μ, σ from the training trajectories, and
each fit is folded back into a plain 2-16-1 LSTM on raw inputs (weight_ih / σ,
bias_ih − weight_ih · μ / σ; checked to give the same held-out loss). So the
network class, data and iterations are seed 000's; only the optimisation's
conditioning changes. Writes ``std_fitK.npz`` (run them with ``bioavoid run
--weights``) and ``std_fits.json``::

    python experiments/standardised_input_probe.py TRAJECTORIES.npz OUT_DIR

``TRAJECTORIES.npz`` is the ``trajectories.npz`` that ``bioavoid train hexapod
--out DIR`` writes. Measured values are in ``sims/README.md`` ("Standardised
inputs for the default network").
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
from bioavoid import Lstm
from bioavoid.experiments.collect import load_trajectories
from bioavoid.train import HEXAPOD_RECIPE, fit_candidates

RECIPE = {**HEXAPOD_RECIPE, "progress": False}  # bioavoid train hexapod's defaults


def fold(raw_path: Path, out_path: Path, mu: np.ndarray, sd: np.ndarray) -> Lstm:
    """The fit on (u − mu) / sd as a network on raw u."""
    params = dict(np.load(raw_path))
    w = params["weight_ih_l0"]
    params["bias_ih_l0"] = params["bias_ih_l0"] - w @ (mu / sd)
    params["weight_ih_l0"] = w / sd
    np.savez(out_path, **params)
    return Lstm.load(out_path)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("trajectories", type=Path, help="trajectories.npz of bioavoid train hexapod")
    ap.add_argument("out", type=Path, help="folder for the fits")
    ap.add_argument("--fits", type=int, default=4, help="init seeds 0..N-1 (4)")
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    trajs = load_trajectories(args.trajectories)
    inputs = [t.inputs for t in trajs]
    targets = [t.targets for t in trajs]
    plain = fit_candidates(inputs, targets, fits=1, seed=0, validation=0.2, **RECIPE)[0]
    held = sorted(plain[1].val_indices)
    train = [k for k in range(len(inputs)) if k not in held]
    x = np.concatenate([inputs[k] for k in train])
    mu, sd = x.mean(axis=0), x.std(axis=0)
    print(f"held out {held}; mu {mu.round(4)}, sd {sd.round(4)}; plain fit: best validation "
          f"{plain[1].val_loss.min():.4f} at {plain[1].best_iteration}")  # fmt: skip
    scaled = [(a - mu) / sd for a in inputs]
    fits = fit_candidates(scaled, targets, fits=args.fits, seed=0, validation=0.2, **RECIPE)
    if sorted(fits[0][1].val_indices) != held:  # μ, σ must come from these fits' training walks
        raise RuntimeError(f"the held-out split moved: {fits[0][1].val_indices} against {held}")
    rows = []
    for k, (net, hist) in enumerate(fits):
        raw = args.out / f"std_fit{k}_scaled.npz"
        net.save(raw)
        folded = fold(raw, args.out / f"std_fit{k}.npz", mu, sd)
        held_raw = folded.loss([inputs[i] for i in held], [targets[i] for i in held])
        held_scaled = net.loss([scaled[i] for i in held], [targets[i] for i in held])
        if abs(held_raw - held_scaled) > 1e-9 * max(1.0, held_scaled):
            raise RuntimeError(f"folding changed the held-out loss: {held_raw} != {held_scaled}")
        rows.append({
            "fit": k,
            "best_validation_loss": float(hist.val_loss.min()),
            "best_iteration": int(hist.best_iteration),
            "training_loss_last": float(hist.loss[-1]),
        })  # fmt: skip
        print(rows[-1], flush=True)
    summary = {"mu": mu.tolist(), "sd": sd.tolist(), "held_out": held, "fits": rows}
    (args.out / "std_fits.json").write_text(json.dumps(summary, indent=1))


if __name__ == "__main__":
    main()
