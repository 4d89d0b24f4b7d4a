"""Probe: the grey LGMD on the image rows that can only see what is near.

Why: with a level camera h above a flat floor (0.134 m while walking, measured
here), a pixel β below the horizon sees the floor at h / tan β, or something
nearer standing on it. So the rows below the floor's 1 m line see only the floor
within 1 m and the obstacles within 1 m, without a depth sensor: a geometric
near mask, from the camera's height alone. The far clutter that seed 000 §1
blames never reaches those rows. (The oracle near mask of ``sims/README.md``,
"The grey LGMD counting only what is near", took its pixels from the depth
render; this one is camera-only, and keeps the near floor.)

Same walks (the expert on training arenas 0–5, 5 Hz), read-outs and scores as
``lgmd_blur_probe.py``; the seed's binocular LGMD (cizek2017, 10 % overlap) runs
on rows [FIRST_ROW, 144) of each frame, for the floor lines in BANDS_M (None:
the whole frame). Exploratory (not a test; ≈ 5 min on 2 cores)::

    MUJOCO_GL=egl python experiments/lgmd_band_probe.py

``BAND_DEROTATE=1``: the derotated binocular LGMD (as ``--perception
grey-derotated``) on the same rows, the rotation homography moved to the zone's
rows (a previous-frame point above the zone counts as unseen, as one outside the
frame does).

Measured values are in ``sims/README.md`` ("The grey LGMD on the rows that can
only see what is near").
"""

import multiprocessing as mp
import os
import sys
from pathlib import Path

import numpy as np

del sys.argv[1:]
sys.path.insert(0, str(Path(__file__).resolve().parent))
import lgmd_blur_probe as blur  # noqa: E402
from bioavoid.experiments.perception import zone_first_row  # noqa: E402

info = blur.info
#: Floor lines (m): the LGMD sees only the rows below the floor at this distance.
BANDS_M = (None, 3.0, 1.5, 1.0)
DEROTATE = os.environ.get("BAND_DEROTATE") == "1"


def outputs(frames: np.ndarray, rotations: np.ndarray, fovy_deg: float, row: int) -> np.ndarray:
    from bioavoid import BinocularLgmd, DerotatedBinocularLgmd, LgmdParams
    from bioavoid.lgmd import rotation_homography

    params = LgmdParams.cizek2017()
    if not DEROTATE:
        lgmd = BinocularLgmd(144 - row, 176, params, overlap=0.10)
        return np.array([lgmd.step(np.ascontiguousarray(f[row:])) for f in frames])
    lgmd = DerotatedBinocularLgmd(144 - row, 176, params, overlap=0.10)
    out = []
    for k, f in enumerate(frames):
        h = None
        if k > 0:
            h = rotation_homography(
                rotations[k], rotations[k - 1], fovy_deg=fovy_deg, height=144, width=176,
                first_row=row,
            )  # fmt: skip
        out.append(lgmd.step(np.ascontiguousarray(f[row:]), h))
    return np.array(out)


def camera_height() -> float:
    from bioavoid.envs.hexapod import HexapodArenaEnv

    env = HexapodArenaEnv(family="train", arena_seed=0, camera_rate=info.RATE)
    _, step_info = env.reset(seed=0)
    for _ in range(10):
        _, _, _, _, step_info = env.step(np.zeros(1, np.float32))
    height = float(step_info["camera_position"][2])
    env.close()
    return height


if __name__ == "__main__":
    os.environ.setdefault("MUJOCO_GL", "egl")
    with mp.get_context("fork").Pool(os.cpu_count() or 1) as pool:
        # In a worker: a renderer made in the parent would hang the forked workers' EGL.
        height = pool.apply(camera_height)
        runs = pool.map(blur.walk, info.ARENAS)
        fovy = runs[0][5]
        kind = "derotated" if DEROTATE else "plain"
        print(f"{kind} LGMD, {info.RATE:g} Hz, training arenas {list(info.ARENAS)}; "
              f"camera {height:.3f} m up, "
              f"fovy {fovy:.1f} deg; held-out ridge R^2 (mean over arenas)")  # fmt: skip
        print("floor line  rows     front20 front39   side turning      e  side_sign  "
              "sat_turning sat_straight")  # fmt: skip
        for band in BANDS_M:
            row = 0 if band is None else zone_first_row(fovy, height, band)
            us = pool.starmap(outputs, [(r[0], r[4], r[5], row) for r in runs])
            s = blur.scores(runs, us)
            label = "whole" if band is None else f"{band:.1f} m"
            print(
                f"{label:10s}  {row:3d}-143  {s['front20']:+.3f}  {s['front39']:+.3f} "
                f"{s['side']:+.3f}  {s['turning']:+.3f} {s['e']:+.3f}     "
                f"{s['side_sign']:.3f}        {s['sat_turning']:.3f}        "
                f"{s['sat_straight']:.3f}",
                flush=True,
            )
