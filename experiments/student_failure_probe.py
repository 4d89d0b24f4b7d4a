"""Probe: how the LSTM's failed selection trials end, per weights file (training side).

The ninth session's side-aware teachers avoided a little more by themselves, but
their students passed fewer selection trials than the camera-only teacher's. Its
guess, not tested: the side of a turn now depends on what the LSTM's inputs do
not show, so a mean-squared-error fit answers between opposite labels, in eq.
(9)'s dead zone (|e| < 0.2: straight). If so, the worse students should fail by
walking straight into things, not by turning into them.

Runs the closed-loop selection trials of ``bioavoid train hexapod --select
closed-loop`` (aimed trials, LSTM controller, 4 m without contact, 5 Hz,
training-family arenas of trial seed 500) with ``trials.run_trial`` and sorts
every failure by the last 2 s (10 frames) before it ends:

- ``turning``: |steering| ≥ 0.5 in at least 6 of the 10;
- ``straight``: steering exactly 0 (|e| < 0.2, eq. (9) walks straight) in at
  least 6 of the 10;
- ``mixed``: neither; ``timeout`` and ``fallen`` apart.

It also prints, over all frames of all trials with the nearest obstacle within
0.4 m of the trunk centre, the share walked straight::

    MUJOCO_GL=egl python experiments/student_failure_probe.py [--trials N] \
        [--perception P] WEIGHTS...

Training-side trials only (no evaluation arena). ≈ 3 min per 100 trials on 2
cores. Measured values are in ``sims/README.md`` ("Room lamps and the
derotated grey LGMD", last part).
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import os

import numpy as np

os.environ.setdefault("MUJOCO_GL", "egl")

#: Frames (5 Hz) before the end that decide a failure's class, and the counts.
LAST, NEED = 10, 6
NEAR_M = 0.4
_WORKER: dict = {}


def _trial(job: tuple[str, str, int]) -> tuple[str, int, str, str, float, int, int]:
    from bioavoid import Lstm
    from bioavoid.experiments import trials as T
    from bioavoid.experiments.selection import selection_seed

    weights, perception, index = job
    if _WORKER.get("perception") != perception:
        _WORKER["env"] = T.make_env(camera_rate=5.0, perception=perception, family="train")
        _WORKER["perception"] = perception
    rec = T.run_trial(_WORKER["env"], "lstm", Lstm.load(weights), seed=selection_seed(0),
                      index=index, perception=perception)  # fmt: skip
    frames = rec["frames"]
    steer = frames[:, T.FRAME_KEYS.index("steering")]
    near = frames[:, T.FRAME_KEYS.index("nearest_obstacle")]
    tail = steer[-LAST:]
    if rec["outcome"] == "success":
        kind = "success"
    elif rec["outcome"] in ("timeout", "fallen"):
        kind = rec["outcome"]
    elif np.sum(np.abs(tail) >= 0.5) >= NEED:
        kind = "turning"
    elif np.sum(tail == 0.0) >= NEED:
        kind = "straight"
    else:
        kind = "mixed"
    close = near < NEAR_M
    return (weights, index, rec["outcome"], kind, float(near[-1]),
            int(np.sum(close)), int(np.sum(close & (steer == 0.0))))  # fmt: skip


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("weights", nargs="+", help="LSTM weights files (.npz)")
    ap.add_argument("--trials", type=int, default=100, help="selection trials per file (100)")
    ap.add_argument("--perception", default="nearness", help="grey | grey-derotated | nearness")
    args = ap.parse_args()
    jobs = [(w, args.perception, i) for w in args.weights for i in range(args.trials)]
    os.environ.setdefault("LP_NUM_THREADS", "1")
    with mp.get_context("spawn").Pool(os.cpu_count() or 1) as pool:
        recs = pool.map(_trial, jobs, chunksize=1)
    for w in args.weights:
        mine = [r for r in recs if r[0] == w]
        kinds = {k: sum(r[3] == k for r in mine) for k in
                 ("success", "turning", "straight", "mixed", "timeout", "fallen")}  # fmt: skip
        close = sum(r[5] for r in mine)
        straight = sum(r[6] for r in mine)
        fails = [f"{r[1]}:{r[3]}@{r[4]:.2f}m" for r in mine if r[3] != "success"]
        print(f"{w}: {kinds['success']}/{len(mine)}; failures turning {kinds['turning']}, "
              f"straight {kinds['straight']}, mixed {kinds['mixed']}, timeout "
              f"{kinds['timeout']}, fallen {kinds['fallen']}; frames within {NEAR_M} m "
              f"walked straight {straight}/{close} = {straight / max(close, 1):.2f}")  # fmt: skip
        print("   ", " ".join(fails))
