"""Probe: where and when the continuous crawl's collisions happen.

Replays crawl segments of ``bioavoid run`` (LSTM controller, 5 Hz) frame by frame,
as ``trials.run_crawl_segment`` runs them (a copy of its loop that also reads the
simulation's contacts), and prints one row per collision: the segment, the
obstacle geom touched (its kind is the name's prefix), the contact's bearing
(+ = left, the camera's field is ±39°), the seconds since the segment's start or
the last recovery (back-off and turn), the share of the last 2 s spent turning
(|steering| ≥ 0.4) and the side of that turning. A summary follows: collisions
by obstacle kind, by time since the last recovery (< 2 s, 2–6 s, ≥ 6 s), and
within the camera's field or beside it::

    MUJOCO_GL=egl python experiments/crawl_anatomy_probe.py [--seed S] \\
        [--perception P] [--family eval|train] [--segments N] WEIGHTS

With ``--family eval`` (the default) these are the evaluation crawl segments of
``bioavoid run --seed S``: the probe only explains counts already reported (it
changes nothing and chooses nothing). ``--check`` runs each segment again with
``run_crawl_segment`` and asserts the same count. ≈ 15 s per 10 m segment (twice
that with ``--check``) on one core of an AMD EPYC.
Measured values are in ``sims/README.md`` ("Where the parallax crawl collides").
"""

from __future__ import annotations

import argparse
import math
import os
from collections import Counter, deque

import mujoco
import numpy as np

os.environ.setdefault("MUJOCO_GL", "egl")

from bioavoid import Lstm  # noqa: E402
from bioavoid.experiments import trials as T  # noqa: E402
from bioavoid.experiments.runner import CRAWL_SEGMENT_M  # noqa: E402

FIELD_DEG = 39.0  # half the camera's horizontal field
TURNING = 0.4  # |steering| of a turn, as in failure_anatomy_probe.py


def touched(env: T.HexapodArenaEnv) -> str:
    """The first obstacle or wall geom the robot touches (name, else body name)."""
    m, d = env.model, env.data
    for k in range(d.ncon):
        g1, g2 = int(d.contact.geom1[k]), int(d.contact.geom2[k])
        for r, o in ((g1, g2), (g2, g1)):
            if env._robot_geom[r] and env._obstacle_geom[o]:
                return (
                    mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_GEOM, o)
                    or m.body(m.geom_bodyid[o]).name
                )
    return "?"


def kind(name: str) -> str:
    for k in ("table", "chair", "box", "barrier", "ring", "wall", "shelf"):
        if k in name:
            return k
    return name.split("_")[0]


def replay(env: T.HexapodArenaEnv, lstm: Lstm, seed: int, segment: int, perception: str):
    """The copy of run_crawl_segment's loop; returns (rows, collisions, walked)."""
    distance_m = CRAWL_SEGMENT_M
    cap = distance_m / 0.04
    rng = np.random.default_rng([int(seed), int(segment), 0xC4A])
    env.reset(seed=seed, options={"arena_seed": T.crawl_arena_seed(seed, segment)})
    brain = T._Brain("lstm", lstm, env, perception, (0.0, 0.0), seed, 1.0)
    dt = env.frame_dt
    backoff = max(1, round(T.BACKOFF_S / dt))
    stuck_n = max(1, round(T.STUCK_S / dt))
    poses: deque = deque(maxlen=backoff)
    progress: deque = deque(maxlen=stuck_n)
    steer: deque = deque(maxlen=round(2.0 / dt))
    obs, _, _, _, info = env.step(T._act(0.0))
    brain.reset()
    obs, info, _ = T._warm_up(env, brain, obs, info)
    walked = t = since = 0.0
    count, rows = 0, []
    while walked < distance_m and t < cap:
        out = brain.step(obs, info)
        steer.append(out["steering"])
        before = info["distance_walked"]
        poses.append(tuple(info["pose"]))
        obs, _, terminated, _, info = env.step(T._act(out["steering"]))
        t += dt
        since += dt
        walked += info["distance_walked"] - before
        progress.append(walked)
        reason = None
        if info["collision"]:
            count += 1
            reason = "collision"
            bearing = T._contact_bearing(env)
            s = np.asarray(steer)
            turning = float(np.mean(np.abs(s) >= TURNING))
            side = "right" if np.sum(s[np.abs(s) >= TURNING]) > 0 else "left"
            rows.append(
                (segment, touched(env), None if bearing is None else math.degrees(bearing),
                 since, turning, side if turning else "-")
            )  # fmt: skip
        elif terminated:
            reason = "fallen"
        elif len(progress) == stuck_n and progress[-1] - progress[0] < T.STUCK_M:
            reason = "stuck"
        if reason is None:
            continue
        bearing = T._contact_bearing(env)
        side = -math.copysign(1.0, bearing) if bearing is not None else float(rng.choice([-1, 1]))
        bx, by, byaw = poses[0]
        if reason == "fallen":
            env.reset(seed=seed, options={"arena_seed": T.crawl_arena_seed(seed, segment)})
            bx, by, byaw = env.arena.start
        T.set_pose(env, bx, by, byaw + side * math.radians(float(rng.uniform(100, 160))))
        poses.clear()
        progress.clear()
        steer.clear()
        obs, _, _, _, info = env.step(T._act(0.0))
        brain.reset()
        obs, info, hits = T._warm_up(env, brain, obs, info)
        t += (1 + T.WARMUP_FRAMES) * dt
        since = 0.0
        for _ in range(hits + int(info["collision"])):
            count += 1
            rows.append((segment, touched(env), None, 0.0, 0.0, "set-down"))
    return rows, count, walked


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("weights", help="LSTM weights (.npz)")
    ap.add_argument("--seed", type=int, default=0, help="bioavoid run's --seed (0)")
    ap.add_argument("--perception", default="parallax", help="the weights' perception")
    ap.add_argument("--family", default="eval", choices=("eval", "train"))
    ap.add_argument("--segments", type=int, default=14, help="10 m segments (14 = 140 m)")
    ap.add_argument("--check", action="store_true", help="assert run_crawl_segment's counts")
    args = ap.parse_args()
    env = T.make_env(camera_rate=5.0, perception=args.perception, family=args.family)
    lstm = Lstm.load(args.weights)
    rows, total, walked_all = [], 0, 0.0
    for segment in range(args.segments):
        seg_rows, count, walked = replay(env, lstm, args.seed, segment, args.perception)
        if args.check:
            ref = T.run_crawl_segment(
                env, "lstm", lstm, seed=args.seed, segment=segment, distance_m=CRAWL_SEGMENT_M,
                perception=args.perception,
            )  # fmt: skip
            assert ref["collisions"] == count, (segment, ref["collisions"], count)
        rows += seg_rows
        total += count
        walked_all += walked
        for r in seg_rows:
            b = "set-down" if r[5] == "set-down" else "?" if r[2] is None else f"{r[2]:+.0f} deg"
            print(f"segment {r[0]:2d}: {r[1]} at {b}, {r[3]:.1f} s after the last recovery, "
                  f"turning {r[4]:.0%} of the last 2 s ({r[5]})", flush=True)  # fmt: skip
    print(f"{total} collisions in {walked_all:.1f} m")
    print("by kind:", dict(Counter(kind(r[1]) for r in rows).most_common()))
    bins = Counter("< 2 s" if r[3] < 2 else "2-6 s" if r[3] < 6 else ">= 6 s" for r in rows)
    print("since the last recovery:", dict(bins))
    seen = Counter(
        "set-down" if r[5] == "set-down" else "unknown" if r[2] is None
        else "in the field" if abs(r[2]) <= FIELD_DEG else "beside"
        for r in rows
    )  # fmt: skip
    print("contact bearing:", dict(seen))


if __name__ == "__main__":
    main()
