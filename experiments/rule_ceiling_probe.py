"""Probe: the hand-made sum-rise rule, tuned, as a ceiling on what the grey LGMD's two
outputs carry for the trial task.

Why: the rule of ``lgmd_detector_ceiling.py`` (u_left + u_right rising THETA above its
4 s average → turn right at the tightest turn for HOLD seconds) passes 11/20 of
``bioavoid run``'s trials at its first-chosen θ = 0.05, 2 s; the expert-trained
network 0/20. It was never tuned. Tuned on the closed-loop selection's aimed trials
(training-family arenas, seed 500, 40 trials) over the grid below and then run on
the evaluation trials of seeds 0 and 1, it says how far any controller of that
simple kind gets on these outputs. Each line also gives the median distance from
start to end of the successful trials, since a rule that turns most of the time
can pass 4 m of path near its start. Not the seed's method, not shipped::

    MUJOCO_GL=egl python experiments/rule_ceiling_probe.py grid
    MUJOCO_GL=egl python experiments/rule_ceiling_probe.py eval THETA HOLD_S

(``grid``: ≈ 100 s per setting, 33 min in all on 2 cores.) Measured values are in ``sims/README.md``
("The sum-rise rule tuned").
"""

import math
import multiprocessing as mp
import os
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import lgmd_detector_ceiling as C  # noqa: E402
from bioavoid import Lstm  # noqa: E402
from bioavoid.experiments import trials as T  # noqa: E402

THETAS = (0.02, 0.035, 0.05, 0.08, 0.12)
HOLDS_S = (1.0, 2.0, 3.0, 4.0)
#: (family, trial seed, trials) of the selection and of the evaluation runs.
SELECTION = ("train", 500, 40)
EVALUATION = (("eval", 0, 20), ("eval", 1, 20))


def job(args: tuple[str, int, int, float, float]) -> tuple[str, float]:
    """One aimed trial with the rule: (outcome, start-to-end distance in m)."""
    family, seed, index, theta, hold_s = args
    C.CONFIG.update(rate=5.0, theta=theta, hold_s=hold_s, side="right")
    C._INDEX[0] = index
    T._Brain.step, T._Brain.reset = C._brain_step, C._brain_reset
    env = T.make_env(camera_rate=5.0, family=family)
    rec = T.run_trial(env, "direct", Lstm(2, 16, 1, seed=0), seed=seed, index=index)
    env.close()
    xy = rec["frames"][:, [T.FRAME_KEYS.index("x"), T.FRAME_KEYS.index("y")]]
    return rec["outcome"], float(math.dist(xy[0], xy[-1]))


def run(pool, family: str, seed: int, trials: int, theta: float, hold_s: float) -> tuple:
    out = pool.map(job, [(family, seed, i, theta, hold_s) for i in range(trials)])
    wins = [d for o, d in out if o == "success"]
    median = float(np.median(wins)) if wins else math.nan
    print(
        f"theta {theta:<5g} hold {hold_s:g} s, {family} seed {seed}: {len(wins)}/{trials}, "
        f"successes end a median {median:.2f} m from their start",
        flush=True,
    )
    return len(wins), median


if __name__ == "__main__":
    os.environ.setdefault("MUJOCO_GL", "egl")
    mode = sys.argv[1] if len(sys.argv) > 1 else ""
    if mode not in ("grid", "eval") or (mode == "eval" and len(sys.argv) != 4):
        sys.exit("usage: rule_ceiling_probe.py grid | eval THETA HOLD_S")
    with mp.get_context("fork").Pool(os.cpu_count() or 1) as pool:
        if mode == "grid":
            scores = {}
            for theta in THETAS:
                for hold_s in HOLDS_S:
                    wins, median = run(pool, *SELECTION, theta, hold_s)
                    scores[theta, hold_s] = (wins, -math.inf if math.isnan(median) else median)
            best = max(scores, key=lambda k: scores[k])
            print(f"picked: theta {best[0]:g}, hold {best[1]:g} s")
        else:
            theta, hold_s = float(sys.argv[2]), float(sys.argv[3])
            if not (math.isfinite(theta) and math.isfinite(hold_s) and hold_s > 0):
                sys.exit("THETA, HOLD_S: finite numbers, HOLD_S > 0")
            for family, seed, trials in EVALUATION:
                run(pool, family, seed, trials, theta, hold_s)
