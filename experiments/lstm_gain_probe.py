"""Probe: does a trained LSTM's e carry a warning below eq. (9)'s dead zone?

An MSE fit answers the conditional mean of the teacher's e. The reactive
guide turns at |e| = 0.5 (the privileged expert at 0.2–0.5), and eq. (9) turns
only at |e| ≥ 0.2, so a network unsure whether a turn starts now (for the
guide: P(turn, this side | inputs) below ≈ 0.4) walks straight. This probe
steers with :class:`bioavoid.control.LstmController` at ``gain`` = GAIN, i.e.
e = GAIN · e_rnn (limited to ±0.5) before Φ(e) (seed 000 eq. (9)), so that
weaker estimates turn too; GAIN = 1 is the seed's controller (``bioavoid run
--lstm-gain`` runs the same controller with the crawl). It runs aimed trials
through the trial runner's own code (``experiments/lgmd_detector_ceiling.py``'s
job, so its ``CEILING_*`` settings apply: perception, arena family, trial
seed, number of trials)::

    MUJOCO_GL=egl GAIN_WEIGHTS=W.npz CEILING_PERCEPTION=grey-zone-derotated \\
        CEILING_FAMILY=train CEILING_SEED=500 CEILING_TRIALS=40 \\
        python experiments/lstm_gain_probe.py GAIN [GAIN ...]

Measured values: ``sims/README.md``, "A gain on the network's estimate".
"""

import os
import sys

import lgmd_detector_ceiling as L
from bioavoid import Lstm
from bioavoid.control import LstmController

WEIGHTS = os.environ.get("GAIN_WEIGHTS", "")


class GainedLstm(LstmController):
    """The LSTM controller at a gain; ``last_error`` is 0 unless eq. (9) turns
    (L.job counts turning frames by it)."""

    def __init__(self, weights: str, gain: float) -> None:
        super().__init__(Lstm.load(weights), gain=gain)

    def step(self, u_left: float, u_right: float) -> float:
        turn = super().step(u_left, u_right)
        if abs(self.last_error) < self.threshold:
            self.last_error = 0.0
        return turn


if __name__ == "__main__":
    os.environ.setdefault("MUJOCO_GL", "egl")
    if not WEIGHTS or len(sys.argv) < 2:
        sys.exit("usage: GAIN_WEIGHTS=W.npz lstm_gain_probe.py GAIN [GAIN ...]")
    for gain in (float(v) for v in sys.argv[1:]):
        L.MAKE_DETECTOR[0] = lambda _index, g=gain: GainedLstm(WEIGHTS, g)
        L.run_rule_trials(f"{L.PERCEPTION}, gain {gain:g}")
