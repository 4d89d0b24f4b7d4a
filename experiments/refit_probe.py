"""Probe: refit a ``bioavoid train hexapod`` run's fits from its saved walks and
say which, if any, equals a weights file bit for bit.

The walks (``OUT/trajectories.npz``) are what the command collected; the fits
use the command's default settings (hidden 16, 1000 iterations, lr 0.03, clip
0.05, validation 0.2, init seeds SEED … SEED + FITS − 1), as
:func:`bioavoid.train.fit_candidates` runs them. Used to find out why a shipped
file did not come out again (``hexapod/weights/README.md``): set
``OPENBLAS_CORETYPE`` (e.g. Haswell) to try another BLAS kernel::

    python experiments/refit_probe.py OUT/trajectories.npz WEIGHTS.npz FITS [SEED]
"""

import sys
import tempfile
from pathlib import Path

import numpy as np
from bioavoid.experiments.collect import load_trajectories
from bioavoid.train import fit_candidates


def main() -> None:
    walks, weights, fits = sys.argv[1], sys.argv[2], int(sys.argv[3])
    seed = int(sys.argv[4]) if len(sys.argv) > 4 else 0
    trajectories = load_trajectories(walks)
    inputs = [tr.inputs for tr in trajectories]
    targets = [tr.targets for tr in trajectories]
    results = fit_candidates(inputs, targets, fits=fits, seed=seed, validation=0.2, hidden=16,
                             iterations=1000, lr=0.03, head_activation="sigmoid", clip_norm=0.05,
                             progress=False)  # fmt: skip
    reference = np.load(weights)
    with tempfile.TemporaryDirectory() as tmp:
        for k, (model, history) in enumerate(results):
            path = Path(tmp) / f"fit{k}.npz"
            model.save(path)
            fitted = np.load(path)
            same = all(
                np.array_equal(fitted[key], reference[key])
                for key in reference.files
                if reference[key].dtype.kind == "f"
            )
            print(
                f"fit {k} (init seed {seed + k}): best iteration {history.best_iteration}, "
                f"validation {history.val_loss.min():.5f}, final loss {history.loss[-1]:.5f}, "
                f"{'equals' if same else 'differs from'} {weights}"
            )


if __name__ == "__main__":
    main()
