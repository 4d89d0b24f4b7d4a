"""Probe: does the binocular LGMD rise, and does a controller turn away, when the
walker approaches a wall at an oblique angle?

Since the furniture ring (``bioavoid.envs.arena.RING_TO_WALL_M``) the arena's wall
is that ring: boxes and chairs whose inner faces stand where the room's walls'
inner faces stood, with the room's wall 1 m behind them.

For evaluation arenas 0–N, the east and west walls, approach angles ±α off the wall
normal and start distances D (trunk centre to the wall's inner face), with a clear
path (no obstacle bounding circle within 0.45 m of the straight line to the wall):
run ``straight`` (steering 0), ``direct`` (eq. 9 on u_left − u_right) and ``lstm``
(the shipped weights) for up to T seconds or the first collision, after a 3-frame
warm-up. Prints mean u over the first and last second, the yaw change towards
"away" (positive = turned away from the wall), mean e and the outcome.
Exploratory (not a test):

    MUJOCO_GL=egl python experiments/closed_loop_wall_probe.py ARENAS T_S ALPHAS DISTS CTLS

(comma-separated lists, e.g. ``2,3,7 10 35,-35 1.0 straight,direct,lstm``).
Results: ``python/bioavoid/sims/README.md``, "Closed loop against an oblique wall".
"""

import math
import sys

import numpy as np
from bioavoid import BinocularLgmd, LgmdParams
from bioavoid.control import DirectController, LstmController
from bioavoid.envs.arena import RING_INSET_M
from bioavoid.envs.hexapod import HexapodArenaEnv, turn_to_steering
from bioavoid.experiments.weights import weights_path

arenas = [int(v) for v in sys.argv[1].split(",")]
sim_s = float(sys.argv[2])
alphas = [float(v) for v in sys.argv[3].split(",")]
dists = [float(v) for v in sys.argv[4].split(",")]
controllers = sys.argv[5].split(",")
env = HexapodArenaEnv(family="eval", max_episode_steps=10**6)
lstm = LstmController.load(weights_path())


def run(arena, wall, alpha, dist, controller):
    obs, info = env.reset(seed=0, options={"arena_seed": arena})
    hx, hy = env.arena.half_size
    ix = hx - RING_INSET_M
    sgn = 1.0 if wall == "e" else -1.0
    x = sgn * (ix - dist)
    normal_yaw = 0.0 if wall == "e" else math.pi
    yaw = normal_yaw + alpha
    # Away from the wall: yaw moves further from the normal, in the sign of alpha.
    away = math.copysign(1.0, alpha)
    for y in np.linspace(-hy + 0.8, hy - 0.8, 9):
        hit = x + sgn * dist, y + dist * math.tan(alpha) * sgn
        ok = abs(hit[1]) < hy - 0.5
        for o in env.arena.obstacles:
            if o.boundary:  # the furniture ring is the arena's wall here
                continue
            ax, ay, bx, by = x, y, *hit
            dx, dy = bx - ax, by - ay
            s = max(0, min(1, ((o.x - ax) * dx + (o.y - ay) * dy) / (dx * dx + dy * dy)))
            if math.hypot(o.x - ax - s * dx, o.y - ay - s * dy) < o.radius + 0.45:
                ok = False
        if ok:
            break
    else:
        return None
    obs, info = env.reset(seed=0, options={"arena_seed": arena, "start_pose": (x, y, yaw)})
    lg = BinocularLgmd(144, 176, LgmdParams.cizek2017(), overlap=0.10)
    ctl = DirectController()
    lstm.reset()
    for _ in range(3):
        lg.step(obs)
        obs, _, _, _, info = env.step(np.zeros(1, np.float32))
    y0 = info["pose"][2]
    rows = []
    outcome = "timeout"
    for _ in range(int(sim_s / env.frame_dt)):
        ul, ur = lg.step(obs)
        if controller == "direct":
            a = turn_to_steering(ctl.step(ul, ur))
        elif controller == "lstm":
            a = turn_to_steering(lstm.step(ul, ur))
        else:
            a = 0.0
        obs, _, term, _, info = env.step(np.array([a], np.float32))
        dyaw = math.remainder(info["pose"][2] - y0, math.tau) * away
        rows.append((ul, ur, dyaw, info["nearest_obstacle"], a))
        if info["collision"]:
            outcome = "collision"
            break
    r = np.array(rows)
    n1 = int(round(1.0 / env.frame_dt))
    u = r[:, :2].mean(axis=1)
    e = r[:, 0] - r[:, 1]
    return (
        f"arena {arena} wall {wall} alpha {math.degrees(alpha):+.0f} D {dist:.1f} y {y:+.2f} "
        f"{controller:8s} u first {u[:n1].mean():.3f} last {u[-n1:].mean():.3f} "
        f"max away yaw {math.degrees(r[:, 2].max()):+.1f} final {math.degrees(r[-1, 2]):+.1f} "
        f"mean e {e.mean():+.3f} frac|e|>=.2 {(abs(e) >= 0.2).mean():.2f} "
        f"turn frames {(r[:, 4] != 0).sum()} min near {r[:, 3].min():.2f} "
        f"{outcome} after {len(r) * env.frame_dt:.1f}s"
    )


for arena in arenas:
    for wall in ("e", "w"):
        for alpha_deg in alphas:
            for dist in dists:
                for c in controllers:
                    out = run(arena, wall, math.radians(alpha_deg), dist, c)
                    print(out or f"arena {arena} wall {wall}: no clear path", flush=True)
