"""Probe: how much e = u_left − u_right does the walker's own turning produce?

Turns at a fixed steering for 6 s from the start of evaluation arenas 0–3 and
reports the mean e (after a 1 s settle) per steering value and LGMD preset. With
no obstacle involved, any systematic e is ego-rotation: the signal seed 000's
controller would mistake for a looming object. Exploratory (not a test):

    MUJOCO_GL=egl python experiments/lgmd_rotation_probe.py
"""

from __future__ import annotations

import numpy as np
from bioavoid import BinocularLgmd, LgmdParams
from bioavoid.envs.hexapod import HexapodArenaEnv

CONFIGS = {
    "cizek2017": LgmdParams.cizek2017(),
    "cizek2017 T_r=20": LgmdParams.cizek2017(threshold=20.0),
    "yue_rind2006": LgmdParams.yue_rind2006(),
}
env = HexapodArenaEnv(family="eval")
settle = int(1.0 / env.frame_dt)
for steering in (-1.0, -0.3, 0.0, 0.3, 1.0):
    means = {name: [] for name in CONFIGS}
    for arena in range(4):
        obs, _ = env.reset(seed=0, options={"arena_seed": arena})
        detectors = {n: BinocularLgmd(144, 176, p, overlap=0.10) for n, p in CONFIGS.items()}
        e = {n: [] for n in CONFIGS}
        for k in range(int(6.0 / env.frame_dt)):
            for n, d in detectors.items():
                ul, ur = d.step(obs)
                if k >= settle:
                    e[n].append(ul - ur)
            obs, _, _, _, info = env.step(np.array([steering], np.float32))
        for n in CONFIGS:
            means[n].append(float(np.mean(e[n])))
    row = "  ".join(f"{n}: {np.mean(v):+.3f} ± {np.std(v):.3f}" for n, v in means.items())
    print(f"steering {steering:+.1f} (positive = right): mean e  {row}")
