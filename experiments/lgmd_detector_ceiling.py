"""Probe: how much of the seed 000 trial task can (u_left, u_right) support at all?

Not a controller of the package and not the seed's method — a hand-made reference
that reads the same two LGMD outputs the LSTM gets: when the summed output
u_left + u_right rises more than THETA above its own slow average (time constants
0.4 s and 4 s), turn right at the tightest turn (e = 0.5, Φ = 100 mm) for HOLD_S
seconds. With SIDE = "lgmd" the side is taken from sign(u_left − u_right) instead.
SIDE = "blind" is the null model: the same right turns, but started at random
(a Poisson process, one per THETA seconds on average, seeded per trial), without
looking at the LGMD at all — what turning this much buys by itself.
It runs the 20 trials of ``bioavoid run`` (seed 0, evaluation arenas, 4 m, 75 s)
through the trial runner's own code, at CAMERA_HZ frames per second::

    MUJOCO_GL=egl python experiments/lgmd_detector_ceiling.py CAMERA_HZ THETA HOLD_S [SIDE]

The rule each trial steers with is built by ``MAKE_DETECTOR[0](trial index)``;
``experiments/smoothed_direct_probe.py`` puts its own rule there and reuses
``job``. The printed "turning" share is the mean over trials of each trial's
share of frames with the rule turning. ``CEILING_LIGHTING=room`` lights the arenas
by their lamps (:func:`bioavoid.envs.arena.build_arena`);
``CEILING_PERCEPTION=grey-zone-derotated`` (or another grey-camera perception of
:mod:`bioavoid.experiments.perception`) gives the rule that perception's
(u_left, u_right) instead of the grey LGMD's. ``CEILING_FAMILY=train
CEILING_SEED=500 CEILING_TRIALS=40`` runs the closed-loop selection's aimed
trials (training-family arenas) instead. Measured values are in
``sims/README.md`` ("The LGMD rate, and what the two LGMD outputs can carry",
and later sections).
"""

import math
import multiprocessing as mp
import os
import sys

import numpy as np
from bioavoid import Lstm
from bioavoid.envs.hexapod import turn_to_steering
from bioavoid.experiments import trials as T

#: Set from the command line in __main__ (fork workers inherit it).
CONFIG = {"rate": 5.0, "theta": 0.05, "hold_s": 2.0, "side": "right"}
LIGHTING = os.environ.get("CEILING_LIGHTING", "headlight")
PERCEPTION = os.environ.get("CEILING_PERCEPTION", "grey")
TRIAL_SEED = int(os.environ.get("CEILING_SEED", "0"))
TRIALS = int(os.environ.get("CEILING_TRIALS", "20"))
FAMILY = os.environ.get("CEILING_FAMILY", "eval")


class LoomingSumDetector:
    """The reference rule; ``step(ul, ur)`` returns the turn (mm), ``last_error`` e.
    Also used by ``experiments/lstm_learnability_probe.py`` to label data."""

    def __init__(
        self, dt: float, theta: float, hold_s: float, side: str = "right", seed: int = 0
    ) -> None:
        self.dt, self.theta, self.hold_s, self.side_mode = dt, theta, hold_s, side
        self.rng = np.random.default_rng(seed)
        self.reset()

    def reset(self) -> None:
        self.fast = self.slow = math.nan
        self.frames_left = 0
        self.side = 1
        self.last_error = 0.0

    def step(self, ul: float, ur: float) -> float:
        total = ul + ur
        if math.isnan(self.fast):
            self.fast = self.slow = total
        self.fast += (1 - math.exp(-self.dt / 0.4)) * (total - self.fast)
        self.slow += (1 - math.exp(-self.dt / 4.0)) * (total - self.slow)
        if self.frames_left > 0:
            self.frames_left -= 1
        elif (
            self.side_mode == "blind" and self.rng.random() < 1 - math.exp(-self.dt / self.theta)
        ) or (self.side_mode != "blind" and self.fast - self.slow > self.theta):
            self.frames_left = int(self.hold_s / self.dt)
            self.side = 1 if self.side_mode == "right" else (1 if ul >= ur else -1)
        self.last_error = 0.5 * self.side if self.frames_left > 0 else 0.0
        return 50.0 / self.last_error if self.last_error else 10000.0


def sum_rise_cue(total: np.ndarray, dt: float) -> np.ndarray:
    """The rule's looming cue for a whole walk: u_left + u_right averaged over
    0.4 s minus averaged over 4 s (both started at the first frame), per frame."""
    fast = slow = float(total[0])
    cue = np.empty(len(total))
    for i, v in enumerate(total):
        fast += (1 - math.exp(-dt / 0.4)) * (v - fast)
        slow += (1 - math.exp(-dt / 4.0)) * (v - slow)
        cue[i] = fast - slow
    return cue


_step, _reset = T._Brain.step, T._Brain.reset


def _sum_rise_detector(index: int) -> LoomingSumDetector:
    c = CONFIG
    return LoomingSumDetector(1.0 / c["rate"], c["theta"], c["hold_s"], c["side"], seed=index)


#: What each trial's brain steers with, built from the trial index (fork workers
#: inherit it); ``experiments/smoothed_direct_probe.py`` puts its own rule here.
MAKE_DETECTOR = [_sum_rise_detector]


def _brain_step(self, obs, info):
    out = _step(self, obs, info)  # LGMD, e_direct and e_rnn as in every trial
    if not hasattr(self, "detector"):
        self.detector = MAKE_DETECTOR[0](_INDEX[0])
    turn = self.detector.step(out["u_left"], out["u_right"])
    out.update(turn_mm=turn, steering=turn_to_steering(turn))
    out["e_control"] = self.detector.last_error
    return out


def _brain_reset(self):
    _reset(self)
    if hasattr(self, "detector"):
        self.detector.reset()


_INDEX = [0]


def job(index: int) -> tuple[str, str, float, float]:
    _INDEX[0] = index
    T._Brain.step, T._Brain.reset = _brain_step, _brain_reset
    env = T.make_env(camera_rate=CONFIG["rate"], lighting=LIGHTING, family=FAMILY)
    rec = T.run_trial(
        env, "direct", Lstm(2, 16, 1, seed=0), seed=TRIAL_SEED, index=index, perception=PERCEPTION
    )
    e = rec["frames"][:, T.FRAME_KEYS.index("e_control")]
    return rec["start"]["target_kind"], rec["outcome"], rec["path_m"], float(np.mean(e != 0))


def run_rule_trials(label: str, trials: int = TRIALS) -> list[tuple[str, str, float, float]]:
    """Run ``trials`` aimed trials with ``MAKE_DETECTOR[0]`` on all cores and
    print one line: successes (by aimed obstacle), mean path, share turning."""
    with mp.get_context("fork").Pool(os.cpu_count() or 1) as pool:
        runs = pool.map(job, range(trials))
    ok = sum(r[1] == "success" for r in runs)
    by_kind = {k: [r[1] == "success" for r in runs if r[0] == k] for k in {r[0] for r in runs}}
    kinds = ", ".join(f"{k} {sum(v)}/{len(v)}" for k, v in sorted(by_kind.items()))
    print(
        f"{label}: {ok}/{trials} ({FAMILY} family, trial seed {TRIAL_SEED}; {kinds}), "
        f"mean path {np.mean([r[2] for r in runs]):.2f} m, "
        f"turning {100 * np.mean([r[3] for r in runs]):.0f} % of frames",
        flush=True,
    )
    return runs


if __name__ == "__main__":
    RATE, THETA, HOLD_S = (float(v) for v in sys.argv[1:4])
    SIDE = sys.argv[4] if len(sys.argv) > 4 else "right"
    CONFIG.update(rate=RATE, theta=THETA, hold_s=HOLD_S, side=SIDE)
    os.environ.setdefault("MUJOCO_GL", "egl")
    with mp.get_context("fork").Pool(os.cpu_count() or 1) as pool:
        runs = pool.map(job, range(TRIALS))
    ok = sum(r[1] == "success" for r in runs)
    print(
        f"{PERCEPTION}, {RATE:g} Hz, theta {THETA:g}, hold {HOLD_S:g} s, side {SIDE}: "
        f"{ok}/{TRIALS} succeed ({FAMILY} family, trial seed {TRIAL_SEED}), "
        f"mean path {np.mean([r[2] for r in runs]):.2f} m, "
        f"turning {100 * np.mean([r[3] for r in runs]):.0f} % of frames"
    )
    for kind in sorted({r[0] for r in runs}):
        rs = [r for r in runs if r[0] == kind]
        print(f"  {kind}: {sum(r[1] == 'success' for r in rs)}/{len(rs)}")
