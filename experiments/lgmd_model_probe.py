"""Probe: does the fuller LGMD model of Yue & Rind (2006) see obstacles the seed's does not?

Why: seed 000 runs the plain LGMD (eqs. 1–8, no FFI). Its output is depth-blind
in these rooms (``sims/README.md``: far clutter shaken by the gait and swept by
turning excites it as much as a near obstacle). Yue & Rind (2006) add a
persistence of P and a grouping layer that passes clustered excitation (an
expanding edge) and suppresses isolated excitation (thin translating edges), plus
the FFI cell. The package has that model (``LgmdParams.yue_rind2006``); it had
never been run on the hexapod's walks. The FFI alone was probed in
``lgmd_ffi_probe.py`` (no gain).

Same walks (the expert on training arenas 0–5, 5 Hz, 13 518 frames), read-outs and
scores as ``lgmd_blur_probe.py``, for the binocular LGMD (10 % overlap) with each
of the VARIANTS below. Ridge read-outs are also given on features standardised
on the training arenas (``std`` columns), because the grouping layer changes u's
scale and the shared ridge penalty is not scale-free. Exploratory (not a test;
≈ 5 min on 2 cores)::

    MUJOCO_GL=egl python experiments/lgmd_model_probe.py

Measured values are in ``sims/README.md`` ("A camera pitched down, and the Yue & Rind (2006) LGMD").
"""

import multiprocessing as mp
import os
import sys
from pathlib import Path

import numpy as np

del sys.argv[1:]
sys.path.insert(0, str(Path(__file__).resolve().parent))
import lgmd_blur_probe as blur  # noqa: E402

info = blur.info


def variants() -> dict:
    from bioavoid import LgmdParams

    full = LgmdParams.yue_rind2006()
    grouping = {k: getattr(full, k) for k in ("delta_c", "c_w", "c_de", "t_de")}
    return {
        "cizek2017 (seed 000)": LgmdParams.cizek2017(),
        "yue_rind2006 (full)": full,
        "yue_rind2006, no FFI": full.replace(ffi_threshold=None),
        "cizek2017 + grouping": LgmdParams.cizek2017(grouping=True, threshold=0.0, **grouping),
        "cizek2017 + persistence": LgmdParams.cizek2017(persistence=list(full.persistence)),
    }


def outputs(frames: np.ndarray, name: str) -> np.ndarray:
    from bioavoid import BinocularLgmd

    lgmd = BinocularLgmd(144, 176, variants()[name], overlap=0.10)
    return np.array([lgmd.step(np.ascontiguousarray(f)) for f in frames])


def standardised_ridge(xs: list[np.ndarray], ys: list[np.ndarray]) -> list[float]:
    """``info.ridge_scores`` with the lagged features z-scored on the training arenas."""
    out = []
    for hold in range(len(xs)):
        xtr = np.vstack([x for i, x in enumerate(xs) if i != hold])[:, :-1]
        mu, sd = xtr.mean(0), xtr.std(0) + 1e-12
        z = [np.hstack([(x[:, :-1] - mu) / sd, x[:, -1:]]) for x in xs]
        out.append(info.ridge_scores(z, ys)[hold])
    return out


if __name__ == "__main__":
    os.environ.setdefault("MUJOCO_GL", "egl")
    with mp.get_context("fork").Pool(os.cpu_count() or 1) as pool:
        runs = pool.map(blur.walk, info.ARENAS)
        n_frames = sum(len(r[1]) for r in runs)
        print(f"{info.RATE:g} Hz, training arenas {list(info.ARENAS)}, "
              f"{n_frames} frames; held-out ridge R^2 (mean over arenas)")  # fmt: skip
        print(f"{'variant':26s} front20 front39   side turning  side_sign  sat_turning "
              "sat_straight  | std: front20 front39 turning | u range (1-99 %)")  # fmt: skip
        tgts = [info.targets(e, scan, ang) for _, e, scan, ang, *_ in runs]
        for name in variants():
            us = pool.starmap(outputs, [(r[0], name) for r in runs])
            s = blur.scores(runs, us)
            xs = [info.lagged(u) for u in us]
            std = {
                k: float(np.mean(standardised_ridge(xs, [t[k][info.HISTORY :] for t in tgts])))
                for k in ("front20", "front39", "turning")
            }
            lo, hi = np.percentile(np.concatenate(us), [1, 99])
            print(
                f"{name:26s} {s['front20']:+.3f}  {s['front39']:+.3f} {s['side']:+.3f}  "
                f"{s['turning']:+.3f}     {s['side_sign']:.3f}        {s['sat_turning']:.3f}"
                f"        {s['sat_straight']:.3f}  |      {std['front20']:+.3f}  "
                f"{std['front39']:+.3f}  {std['turning']:+.3f} | {lo:.3f}-{hi:.3f}",
                flush=True,
            )
