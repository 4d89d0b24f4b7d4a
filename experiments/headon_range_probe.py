"""Probe: at what distance does a perception's u_left + u_right rise on a head-on approach?

For 20 aimed trial starts of training-family arenas (trial seed 700: neither a
training walk's arenas nor the selection trials' seed 500), walk straight (no
steering) at the aimed obstacle until the first contact, and record
u_left + u_right − 1 of each perception in PERCEPTIONS (``BinocularEye``, as
``bioavoid run``) against the distance to the target's footprint. Prints the
mean per distance bin. Used to ask whether a guide's trigger distance (0.9 m for
the shipped nearness and parallax weights) lies within what a perception can
see. Exploratory (≈ 2 min on 2 cores)::

    MUJOCO_GL=egl python experiments/headon_range_probe.py [PERCEPTION ...]

``HEADON_HZ=2.5`` runs the camera (and so the LGMD) at that rate instead of
``bioavoid.experiments.CAMERA_HZ`` = 5 Hz.

Measured values are in ``sims/README.md`` ("The derotated zone", eighteenth session).
"""

import math
import multiprocessing as mp
import os
import sys

import numpy as np

PERCEPTIONS = tuple(sys.argv[1:]) or ("grey-zone-derotated", "parallax", "grey")
TRIAL_SEED = 700
RATE_HZ = float(os.environ["HEADON_HZ"]) if "HEADON_HZ" in os.environ else None
BINS_M = (0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.2, 1.5)


def job(index: int) -> np.ndarray:
    from bioavoid.experiments import trials as T
    from bioavoid.experiments.perception import BinocularEye

    env = T.make_env(camera_rate=RATE_HZ)
    st = T.find_trial_start(env, TRIAL_SEED, index)
    obs, info = env.reset(
        seed=TRIAL_SEED,
        options={"arena_seed": st.arena_seed, "start_pose": (st.x, st.y, st.yaw)},
    )
    eyes = [BinocularEye(p, fovy_deg=env.camera_fovy_deg) for p in PERCEPTIONS]
    rows = []
    for t in range(int(60 * env.camera_rate)):
        sums = [sum(eye.step(obs, info)) - 1.0 for eye in eyes]
        x, y, _ = info["pose"]
        if t >= T.WARMUP_FRAMES:
            rows.append([math.hypot(x - st.target_x, y - st.target_y) - st.target_radius, *sums])
        obs, _, _, _, info = env.step(np.zeros(1, np.float32))
        if info["collision"]:
            break
    env.close()
    return np.array(rows)


if __name__ == "__main__":
    os.environ.setdefault("MUJOCO_GL", "egl")
    with mp.get_context("spawn").Pool(os.cpu_count() or 1) as pool:
        r = np.concatenate(pool.map(job, range(20)))
    print("distance (m)  frames  " + "  ".join(f"{p:>20}" for p in PERCEPTIONS))
    for lo, hi in zip(BINS_M[:-1], BINS_M[1:], strict=True):
        m = (r[:, 0] >= lo) & (r[:, 0] < hi)
        cells = "  ".join(f"{r[m, k + 1].mean():+20.3f}" for k in range(len(PERCEPTIONS)))
        print(f"{lo:.1f}-{hi:.1f}      {int(m.sum()):6d}  {cells}")
