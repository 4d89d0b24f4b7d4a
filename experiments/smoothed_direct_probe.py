"""Probe: what seed 000 §4.3 says its RNN computes, applied to these LGMD outputs.

Seed 000 §4.3: "the RNN filters oscillations in the error e which would disable
the robot from avoiding the collision in a case of the direct control" (of Fig.
7a), and "The results indicate that the RNN calculates a weighted average of the
LGMD outputs over a short period". This hand-made reference is that reading
taken literally: e is
GAIN · (an exponential average of u_left − u_right with time constant TAU_S),
capped at the seed's |e| ≤ 0.5, then eq. (9) gives the turn
(``bioavoid.control.turn_radius_from_error``). GAIN = 1 with a short TAU_S is
the direct mapping with its oscillations filtered; a larger GAIN lets a smoothed
asymmetry cross eq. (9)'s 0.2. Not the seed's controller and not shipped. Only
this linear reading is tried (the sum u_left + u_right is ignored), so a
failure here says that a smoothed difference alone carries no usable side cue,
not what every RNN could find.

It runs the 20 trials of ``bioavoid run`` (seed 0, evaluation arenas, 4 m) through
``experiments/lgmd_detector_ceiling.py``'s patched trial brain, 5 Hz::

    MUJOCO_GL=egl python experiments/smoothed_direct_probe.py GAIN TAU_S [GAIN TAU_S ...]

The printed "turning" share is the mean over trials of each trial's share of
frames where eq. (9) turns (|e| ≥ 0.2). Measured values are in ``sims/README.md``
("Rotation removed on the ring, the paper's reading of its RNN", item 2).
"""

import math
import os
import sys

import lgmd_detector_ceiling as L
import numpy as np
from bioavoid.control import turn_radius_from_error

E_MAX = 0.5  # seed 000 §4.1: e ∈ [−0.5, 0.5]


class SmoothedDifference:
    """e = clip(GAIN · EMA_τ(u_left − u_right), ±0.5); ``step`` returns Φ(e) in mm."""

    def __init__(self, dt: float, gain: float, tau_s: float) -> None:
        self.alpha = 1.0 - math.exp(-dt / tau_s)
        self.gain = gain
        self.reset()

    def reset(self) -> None:
        self.mean = math.nan
        self.last_error = 0.0

    def step(self, ul: float, ur: float) -> float:
        diff = ul - ur
        self.mean = diff if math.isnan(self.mean) else self.mean + self.alpha * (diff - self.mean)
        e = float(np.clip(self.gain * self.mean, -E_MAX, E_MAX))
        turn = float(turn_radius_from_error(e))
        # e_control counts turning frames in L.job: 0 unless eq. (9) turns.
        self.last_error = e if abs(e) >= 0.2 else 0.0
        return turn


if __name__ == "__main__":
    os.environ.setdefault("MUJOCO_GL", "egl")
    args = [float(v) for v in sys.argv[1:]] or [1.0, 0.4]
    if len(args) % 2:
        sys.exit("usage: smoothed_direct_probe.py GAIN TAU_S [GAIN TAU_S ...]")
    dt = 1.0 / L.CONFIG["rate"]
    for gain, tau_s in zip(args[::2], args[1::2], strict=True):
        L.MAKE_DETECTOR[0] = lambda _index, g=gain, t=tau_s: SmoothedDifference(dt, g, t)
        L.run_rule_trials(f"gain {gain:g}, tau {tau_s:g} s", 20)
