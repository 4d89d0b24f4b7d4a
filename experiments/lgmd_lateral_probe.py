"""Probe: walking straight past an obstacle, does e = u_left − u_right point at it?

For each of the 20 trial targets of ``bioavoid run`` (seed 0, evaluation arenas),
start as the trial does but shifted sideways so that the target's footprint
passes CLEAR_M (default 0.35 m) from the trunk centre, once on the left and once
on the right, and walk straight. Over the frames in which the target's near edge
is 0.2–0.9 m ahead, average e (sign: + = towards the obstacle's side) and count
the frames whose sign points at it. Starts that would lie outside the walls are
skipped. ``CROP_ROWS`` > 0 runs the LGMD on the image below that row only (a
"danger zone" below the horizon, after [9] of seed 000's related work). Exploratory
(not a test)::

    MUJOCO_GL=egl python experiments/lgmd_lateral_probe.py CAMERA_HZ [CLEAR_M [CROP_ROWS]]

Measured values are in ``sims/README.md`` ("Ceiling and furniture texture").
"""

import math
import multiprocessing as mp
import os
import sys

import numpy as np
from bioavoid import BinocularLgmd, LgmdParams
from bioavoid.experiments import trials as T

RATE = float(sys.argv[1])
CLEAR_M = float(sys.argv[2]) if len(sys.argv) > 2 else 0.35
CROP_ROWS = int(sys.argv[3]) if len(sys.argv) > 3 else 0


def job(args: tuple[int, int]) -> tuple[str, int, float, float]:
    index, side = args  # side +1: the obstacle passes on the left
    env = T.make_env(camera_rate=RATE)
    st = T.find_trial_start(env, 0, index)
    offset = st.target_radius + CLEAR_M
    left_x, left_y = -math.sin(st.yaw), math.cos(st.yaw)
    x, y = st.x - side * offset * left_x, st.y - side * offset * left_y
    hx, hy = env.arena.half_size
    if abs(x) > hx - 0.35 or abs(y) > hy - 0.35:
        return st.target_kind, side, math.nan, math.nan
    obs, info = env.reset(
        seed=0, options={"arena_seed": st.arena_seed, "start_pose": (x, y, st.yaw)}
    )
    lgmd = BinocularLgmd(144 - CROP_ROWS, 176, LgmdParams.cizek2017(), overlap=0.10)
    errors = []
    for t in range(int(40 * RATE)):
        ul, ur = lgmd.step(obs[CROP_ROWS:])
        px, py, _ = info["pose"]
        ahead = (
            (st.target_x - px) * math.cos(st.yaw)
            + (st.target_y - py) * math.sin(st.yaw)
            - st.target_radius
        )
        if t >= T.WARMUP_FRAMES and 0.2 < ahead < 0.9:
            errors.append(ul - ur)
        if ahead < 0:
            break
        obs, _, _, _, info = env.step(np.zeros(1, np.float32))
        if info["collision"]:
            break
    if not errors:
        return st.target_kind, side, math.nan, math.nan
    e = np.asarray(errors)
    return st.target_kind, side, float(e.mean()), float(np.mean(e * side > 0))


if __name__ == "__main__":
    os.environ.setdefault("MUJOCO_GL", "egl")
    with mp.get_context("fork").Pool(os.cpu_count() or 1) as pool:
        runs = pool.map(job, [(i, s) for i in range(20) for s in (1, -1)])
    ok = np.array([(r[2] * r[1], r[3]) for r in runs if not math.isnan(r[2])])
    print(
        f"{RATE:g} Hz, clear {CLEAR_M:g} m, crop {CROP_ROWS}: {len(ok)} passes; mean e towards "
        f"the obstacle {ok[:, 0].mean():+.3f}; mean e points at it in "
        f"{int((ok[:, 0] > 0).sum())}/{len(ok)}, mean e ≥ 0.2 towards it in "
        f"{int((ok[:, 0] >= 0.2).sum())}; share of frames pointing at it {ok[:, 1].mean():.2f}"
    )
