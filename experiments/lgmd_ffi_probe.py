"""Probe: does the LGMD's feed-forward inhibition (FFI) remove the turning shortcut?

Seed 000 §3.2 drops the FFI cell of the LGMD ([2], Yue & Rind 2006): it
suppresses the output when the whole field moves, which on the seed's legged
robot made the LGMD less sensitive. Here the grey LGMD's trouble is the
opposite: both halves saturate while the robot turns (``lgmd_blur_probe.py``: 63
% of halves), and the networks learn "saturated, so the expert turns". FFI
(``LgmdParams.cizek2017(ffi_threshold=T)``: the excitation is zeroed, u = 0.5,
when F = mean |P_{f−1}| over the half reaches T grey levels) is the LGMD's own
answer to that.

The expert walks training arenas 0–5 (``lgmd_blur_probe.walk``); first the
distribution of F per half (frames turning, straight with a hit within 0.6 m,
straight with none within 1.5 m), then, for each T in FFI_THRESHOLDS, the
information probe's read-outs (``lgmd_blur_probe.scores``). Exploratory (not a
test; ≈ 4 min on 2 cores)::

    MUJOCO_GL=egl python experiments/lgmd_ffi_probe.py [T ...]

Measured values are in ``sims/README.md`` ("Feed-forward inhibition").
"""

import multiprocessing as mp
import os
import sys
from pathlib import Path

import numpy as np

THRESHOLDS = [float(s) for s in sys.argv[1:]]
del sys.argv[1:]  # the information probe reads its camera rate from argv[1]
sys.path.insert(0, str(Path(__file__).resolve().parent))
import lgmd_blur_probe as blur  # noqa: E402
import lgmd_information_probe as info  # noqa: E402


def half_ffi(frames: np.ndarray) -> np.ndarray:
    """F per frame and half: mean |L_f − L_{f−1}| over each half (10 % overlap), as
    the binocular LGMD splits the frame; the first frame gets 0."""
    from bioavoid import BinocularLgmd, LgmdParams

    hw = BinocularLgmd(144, 176, LgmdParams.cizek2017(), overlap=0.10).half_width
    p = np.abs(np.diff(frames.astype(np.float32), axis=0))
    f = np.stack([p[:, :, :hw].mean((1, 2)), p[:, :, -hw:].mean((1, 2))], 1)
    return np.vstack([np.zeros((1, 2)), f])


def lgmd_outputs(frames: np.ndarray, threshold: float) -> np.ndarray:
    from bioavoid import BinocularLgmd, LgmdParams

    lgmd = BinocularLgmd(144, 176, LgmdParams.cizek2017(ffi_threshold=threshold), overlap=0.10)
    return np.array([lgmd.step(np.ascontiguousarray(f)) for f in frames])


if __name__ == "__main__":
    os.environ.setdefault("MUJOCO_GL", "egl")
    with mp.get_context("fork").Pool(os.cpu_count() or 1) as pool:
        runs = pool.map(blur.walk, info.ARENAS)
        groups: dict[str, list[np.ndarray]] = {"turning": [], "straight, near": [],
                                               "straight, far": []}  # fmt: skip
        for frames, e, scan, ang, *_ in runs:
            f = half_ffi(frames)
            t = info.targets(e, scan, ang)
            nearest = t["front39"] * info.CAP_M
            turning = np.abs(e) >= 0.2
            groups["turning"].append(f[turning].ravel())
            groups["straight, near"].append(f[~turning & (nearest < 0.6)].ravel())
            groups["straight, far"].append(f[~turning & (nearest > 1.5)].ravel())
        print("F = mean |P| per half (grey levels): quantiles 10/50/90 %")
        for name, v in groups.items():
            q = np.percentile(np.concatenate(v), [10, 50, 90])
            print(f"  {name:15s} n={sum(len(x) for x in v):6d}  "
                  + " ".join(f"{x:6.2f}" for x in q))  # fmt: skip
        print("T_FFI  front20 front39   side turning      e  side_sign  sat_turning sat_straight")
        for threshold in THRESHOLDS:
            us = pool.starmap(lgmd_outputs, [(r[0], threshold) for r in runs])
            s = blur.scores(runs, us)
            print(
                f"{threshold:5.1f}  {s['front20']:+.3f}  {s['front39']:+.3f} {s['side']:+.3f}  "
                f"{s['turning']:+.3f} {s['e']:+.3f}     {s['side_sign']:.3f}        "
                f"{s['sat_turning']:.3f}        {s['sat_straight']:.3f}",
                flush=True,
            )
