"""Probe: does u_left + u_right rise as the walker nears the obstacle it is aimed at?

For each of the 20 trial starts of ``bioavoid run`` (seed 0, evaluation arenas),
walk straight (no steering) until the first contact with
``BinocularLgmd(cizek2017, overlap 0.10)`` at CAMERA_HZ, and compare the mean of
u_left + u_right between 0.25 and 0.6 m from the target's footprint with its mean
beyond 0.9 m (after a 3-frame warm-up). Exploratory (not a test)::

    MUJOCO_GL=egl python experiments/lgmd_rise_probe.py CAMERA_HZ

Measured values are in ``sims/README.md`` ("The LGMD rate").
"""

import math
import multiprocessing as mp
import os
import sys

import numpy as np
from bioavoid import BinocularLgmd, LgmdParams
from bioavoid.experiments import trials as T

RATE = float(sys.argv[1])


def job(index: int) -> tuple[str, float]:
    env = T.make_env(camera_rate=RATE)
    st = T.find_trial_start(env, 0, index)
    obs, info = env.reset(
        seed=0, options={"arena_seed": st.arena_seed, "start_pose": (st.x, st.y, st.yaw)}
    )
    lgmd = BinocularLgmd(144, 176, LgmdParams.cizek2017(), overlap=0.10)
    rows = []
    for t in range(int(60 * RATE)):
        ul, ur = lgmd.step(obs)
        x, y, _ = info["pose"]
        if t >= T.WARMUP_FRAMES:
            rows.append((math.hypot(x - st.target_x, y - st.target_y) - st.target_radius, ul + ur))
        obs, _, _, _, info = env.step(np.zeros(1, np.float32))
        if info["collision"]:
            break
    r = np.array(rows)
    near, far = r[(r[:, 0] > 0.25) & (r[:, 0] < 0.6), 1], r[r[:, 0] > 0.9, 1]
    rise = near.mean() - far.mean() if len(near) and len(far) else math.nan
    return st.target_kind, float(rise)


if __name__ == "__main__":
    os.environ.setdefault("MUJOCO_GL", "egl")
    with mp.get_context("fork").Pool(os.cpu_count() or 1) as pool:
        runs = pool.map(job, range(20))
    rises = np.array([r[1] for r in runs])
    print(
        f"{RATE:g} Hz: mean rise of u_left + u_right {np.nanmean(rises):+.3f}, "
        f"> 0.1 in {int(np.sum(rises > 0.1))}/20 approaches"
    )
    print("  " + ", ".join(f"{k} {v:+.2f}" for k, v in runs))
