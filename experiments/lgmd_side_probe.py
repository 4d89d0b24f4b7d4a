"""Probe: does sign(e) = sign(u_left − u_right) point at the nearest obstacle ahead?

Walks straight (steering 0) for 8 s from the start of evaluation arenas 0–5 and,
on every frame with an obstacle within 1 m and ±39° of the heading, compares the
sign of e with the side of that obstacle. Exploratory (not a test):

    MUJOCO_GL=egl python experiments/lgmd_side_probe.py CPG_STEP_S CAMERA_HZ T_R
"""

import math
import sys

import numpy as np
from bioavoid import BinocularLgmd, LgmdParams
from bioavoid.envs.hexapod import HexapodArenaEnv

cpg_step, rate, thr = float(sys.argv[1]), float(sys.argv[2]), float(sys.argv[3])
env = HexapodArenaEnv(family="eval", camera_rate=rate, cpg_step=cpg_step)
stats = []
for arena in range(6):
    obs, info = env.reset(seed=0, options={"arena_seed": arena})
    lg = BinocularLgmd(144, 176, LgmdParams.cizek2017(threshold=thr), overlap=0.10)
    for _ in range(int(8 * rate)):
        ul, ur = lg.step(obs)
        x, y, yaw = info["pose"]
        best = None
        for o in env.arena.obstacles:
            dx, dy = o.x - x, o.y - y
            dist = math.hypot(dx, dy) - o.radius
            bearing = math.remainder(math.atan2(dy, dx) - yaw, 2 * math.pi)
            if abs(bearing) < math.radians(39) and dist < 1.0 and (best is None or dist < best[0]):
                best = (dist, bearing)
        stats.append((ul, ur, best[1] if best else np.nan))
        obs, r, term, trunc, info = env.step(np.array([0.0], np.float32))
        if info["collisions"]:
            break
S = np.array(stats)
e = S[:, 0] - S[:, 1]
near = ~np.isnan(S[:, 2])
agree = np.sign(e[near]) == np.sign(S[near, 2])
big = np.abs(e[near]) >= 0.2
big_agree = agree[big].mean() if big.any() else float("nan")
print(
    f"cpg_step {cpg_step} s ({0.03 / cpg_step:.2f} m/s), camera {rate} Hz, T_r {thr}: "
    f"mean u {S[:, :2].mean():.3f}, far |e| {np.abs(e[~near]).mean():.3f}, "
    f"near |e| {np.abs(e[near]).mean():.3f}, sign agrees {agree.mean():.2f} "
    f"(|e| >= 0.2: {big_agree:.2f}, n = {big.sum()}), frames {len(S)}"
)
