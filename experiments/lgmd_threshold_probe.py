"""Probe: does the seed's one unstated LGMD constant, T_r (eq. (6)), decide what it sees?

Why: seed 000 gives eqs. (1)–(8), the kernel of eq. (3) and W_I = 0.4, but not the
threshold T_r of eq. (6). The package uses T_r = 10 grey levels
(``LgmdParams.cizek2017``, chosen against a webcam's noise, not measured on the
hexapod), and since the arenas got their ring and textures no run has varied it.
A frame difference of a smooth texture is about gradient × displacement, so a
higher T_r passes only cells whose texture moved far, i.e. near ones, and it
lowers U_f, so the halves saturate less while the robot turns.

Same walks (the expert on training arenas 0–5, 5 Hz, 13 518 frames), read-outs and
scores as ``lgmd_blur_probe.py`` and ``lgmd_model_probe.py``, for the binocular
LGMD (cizek2017, 10 % overlap) at each T_r in THRESHOLDS. The condition for a
closed-loop run, written down before the run, is the screens' own: side accuracy
≥ 0.70 and front20 R² ≥ 0.15. Exploratory (not a test; ≈ 5 min on 2 cores)::

    MUJOCO_GL=egl python experiments/lgmd_threshold_probe.py [T_R ...]

Measured values are in ``sims/README.md`` ("The LGMD's threshold T_r").
"""

import multiprocessing as mp
import os
import sys
from pathlib import Path

import numpy as np

THRESHOLDS = [float(t) for t in sys.argv[1:]] or [5.0, 10.0, 15.0, 20.0, 30.0, 40.0, 60.0, 80.0]
del sys.argv[1:]
sys.path.insert(0, str(Path(__file__).resolve().parent))
import lgmd_blur_probe as blur  # noqa: E402

info = blur.info


def outputs(frames: np.ndarray, threshold: float) -> np.ndarray:
    from bioavoid import BinocularLgmd, LgmdParams

    lgmd = BinocularLgmd(144, 176, LgmdParams.cizek2017(threshold=threshold), overlap=0.10)
    return np.array([lgmd.step(np.ascontiguousarray(f)) for f in frames])


if __name__ == "__main__":
    if any(not np.isfinite(t) or t < 0 for t in THRESHOLDS):
        sys.exit(f"T_R: thresholds must be finite and >= 0, got {THRESHOLDS}")
    os.environ.setdefault("MUJOCO_GL", "egl")
    with mp.get_context("fork").Pool(os.cpu_count() or 1) as pool:
        runs = pool.map(blur.walk, info.ARENAS)
        n_frames = sum(len(r[1]) for r in runs)
        print(f"{info.RATE:g} Hz, training arenas {list(info.ARENAS)}, "
              f"{n_frames} frames; held-out ridge R^2 (mean over arenas)")  # fmt: skip
        print("  T_r  front20 front39   side turning      e  side_sign  sat_turning "
              "sat_straight | u range (1-99 %)")  # fmt: skip
        for threshold in THRESHOLDS:
            us = pool.starmap(outputs, [(r[0], threshold) for r in runs])
            s = blur.scores(runs, us)
            lo, hi = np.percentile(np.concatenate(us), [1, 99])
            print(
                f"{threshold:5.0f}  {s['front20']:+.3f}  {s['front39']:+.3f} {s['side']:+.3f}  "
                f"{s['turning']:+.3f} {s['e']:+.3f}     {s['side_sign']:.3f}        "
                f"{s['sat_turning']:.3f}        {s['sat_straight']:.3f} | {lo:.3f}-{hi:.3f}",
                flush=True,
            )
