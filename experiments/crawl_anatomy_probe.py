"""Probe: where and when the continuous crawl's collisions happen.

Replays crawl segments of ``bioavoid run`` (LSTM controller, 5 Hz) with
``trials.run_crawl_segment`` and prints one row per collision: the segment, the
obstacle geom touched (its kind is the name's prefix), the contact's bearing
(+ = left, the camera's field is ±39°), the seconds since the segment's start or
the last recovery (back-off and turn), the share of the last 2 s spent turning
(|steering| ≥ 0.4) and the side of that turning, and for the last turn since
the last recovery when it began, the nearest obstacle then (trunk centre to
surface, as ``info["nearest_obstacle"]``) and its mean |steering|. A summary
follows: collisions by obstacle kind, by time since the last recovery (< 2 s,
2–6 s, ≥ 6 s), and within the camera's field or beside it::

    MUJOCO_GL=egl python experiments/crawl_anatomy_probe.py [--seed S] \\
        [--perception P] [--family eval|train] [--segments N] WEIGHTS

With ``--family eval`` (the default) these are the evaluation crawl segments of
``bioavoid run --seed S``: the probe only explains counts already reported (it
changes nothing and chooses nothing). The segments run in
``run_crawl_segment`` itself, whose ``on_collision`` hook reads each contact, so
the counts are the crawl's own. ≈ 15 s per 10 m segment on one core of an AMD
EPYC.
Measured values are in ``sims/README.md`` ("Where the parallax crawl collides",
"Which way the parallax crawl was turning").
"""

from __future__ import annotations

import argparse
import math
import os
from collections import Counter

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
    """run_crawl_segment with a collision hook; returns (rows, collisions, walked)."""
    dt = env.frame_dt
    window = round(2.0 / dt)
    steering = T.FRAME_KEYS.index("steering")
    nearest = T.FRAME_KEYS.index("nearest_obstacle")
    rows: list[tuple] = []

    def look(env, frames, recoveries, set_down):
        if set_down:  # counted while being set down after a recovery
            rows.extend([(segment, touched(env), None, 0.0, 0.0, "set-down", None)] * set_down)
            return
        steps = len(frames) - (recoveries[-1] + 1 if recoveries else 0)
        s = np.array([f[steering] for f in frames[len(frames) - min(steps, window) :]])
        bearing = T._contact_bearing(env)
        turning = float(np.mean(np.abs(s) >= TURNING))
        side = "right" if np.sum(s[np.abs(s) >= TURNING]) > 0 else "left"
        rows.append(
            (segment, touched(env), None if bearing is None else math.degrees(bearing),
             steps * dt, turning, side if turning else "-",
             last_turn(frames[len(frames) - steps :], dt))
        )  # fmt: skip

    def last_turn(since: list[list[float]], dt: float) -> tuple[float, float, float] | None:
        """The last run of turning frames since the last recovery: how long before
        the contact it began, the nearest obstacle then (m) and its mean |steering|."""
        s = np.array([f[steering] for f in since])
        idx = np.flatnonzero(np.abs(s) >= TURNING)
        if idx.size == 0:
            return None
        end = idx[-1]
        start = end
        while start > 0 and abs(s[start - 1]) >= TURNING:
            start -= 1
        return (
            (len(s) - start) * dt,
            since[start][nearest],
            float(np.mean(np.abs(s[start : end + 1]))),
        )

    rec = T.run_crawl_segment(
        env, "lstm", lstm, seed=seed, segment=segment, distance_m=CRAWL_SEGMENT_M,
        perception=perception, on_collision=look,
    )  # fmt: skip
    assert len(rows) == rec["collisions"], (segment, len(rows), rec["collisions"])
    return rows, rec["collisions"], rec["distance_m"]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("weights", help="LSTM weights (.npz)")
    ap.add_argument("--seed", type=int, default=0, help="bioavoid run's --seed (0)")
    ap.add_argument("--perception", default="parallax", help="the weights' perception")
    ap.add_argument("--family", default="eval", choices=("eval", "train"))
    ap.add_argument("--segments", type=int, default=14, help="10 m segments (14 = 140 m)")
    args = ap.parse_args()
    env = T.make_env(camera_rate=5.0, perception=args.perception, family=args.family)
    lstm = Lstm.load(args.weights)
    rows, total, walked_all = [], 0, 0.0
    for segment in range(args.segments):
        seg_rows, count, walked = replay(env, lstm, args.seed, segment, args.perception)
        rows += seg_rows
        total += count
        walked_all += walked
        for r in seg_rows:
            b = "set-down" if r[5] == "set-down" else "?" if r[2] is None else f"{r[2]:+.0f} deg"
            turn = "" if r[6] is None else (
                f"; last turn began {r[6][0]:.1f} s before, {r[6][1]:.2f} m from the nearest "
                f"obstacle, mean |steering| {r[6][2]:.2f}"
            )  # fmt: skip
            print(f"segment {r[0]:2d}: {r[1]} at {b}, {r[3]:.1f} s after the last recovery, "
                  f"turning {r[4]:.0%} of the last 2 s ({r[5]}){turn}", flush=True)  # fmt: skip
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
    # Within the field and turning in the 2 s before: toward the contact's side
    # (bearing + = left with a left turn) or away from it.
    turning_in_field = [
        r for r in rows if r[2] is not None and abs(r[2]) <= FIELD_DEG and r[5] in ("left", "right")
    ]
    toward = sum((r[2] > 0) == (r[5] == "left") for r in turning_in_field)
    print(f"within the field after turning: {len(turning_in_field) - toward} turning away from "
          f"the contact's side, {toward} toward it")  # fmt: skip
    last = [r[6] for r in rows if r[6] is not None]
    if len(last) >= 2:
        for i, what in enumerate(("began before the contact (s)", "nearest obstacle then (m)",
                                  "mean |steering|")):  # fmt: skip
            q1, med, q3 = np.percentile([v[i] for v in last], [25, 50, 75])
            print(f"last turn, {what}: median {med:.2f} (quartiles {q1:.2f}-{q3:.2f}), "
                  f"{len(last)} collisions")  # fmt: skip


if __name__ == "__main__":
    main()
