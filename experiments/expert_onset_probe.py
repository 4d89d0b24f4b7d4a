"""Probe: how well does the LGMD predict the expert's next turn in training data?

Reads a ``trajectories.npz`` written by ``bioavoid train hexapod`` and, on every
frame walked straight for the last second, computes the looming cue of
``experiments/lgmd_detector_ceiling.py`` (u_left + u_right minus its own slow
average, time constants 0.4 s and 4 s) and whether the expert starts a turn
(|e| ≥ 0.2) within the next second. Prints P(turn within 1 s) per cue bin: what an
LSTM trained on these labels can at best learn about *when* to turn from the sum.
Exploratory (not a test)::

    python experiments/expert_onset_probe.py DIR/trajectories.npz [CAMERA_HZ]

Measured values are in ``sims/README.md`` ("Ceiling and furniture texture").
"""

import math
import sys

import numpy as np
from lgmd_detector_ceiling import sum_rise_cue

path = sys.argv[1]
dt = 1.0 / (float(sys.argv[2]) if len(sys.argv) > 2 else 5.0)
horizon = max(1, round(1.0 / dt))
data = np.load(path)
n_traj = len([k for k in data.files if k.startswith("e_")])
cues, labels = [], []
for k in range(n_traj):
    total = data[f"u_left_{k}"] + data[f"u_right_{k}"]
    turning = np.abs(data[f"e_{k}"]) >= 0.2
    cue = sum_rise_cue(total, dt)
    for i in range(2 * horizon, len(total) - horizon):
        if turning[i - horizon : i + 1].any():
            continue
        cues.append(cue[i])
        labels.append(bool(turning[i + 1 : i + 1 + horizon].any()))
c, lab = np.asarray(cues), np.asarray(labels)
print(f"{len(lab)} straight frames; P(expert turns within 1 s) = {lab.mean():.3f}")
for lo, hi in ((-9, -0.05), (-0.05, 0), (0, 0.05), (0.05, 0.1), (0.1, 0.2), (0.2, 9)):
    m = (c >= lo) & (c < hi)
    p = lab[m].mean() if m.any() else math.nan
    print(f"  cue in [{lo:g}, {hi:g}): {int(m.sum())} frames, P = {p:.3f}")
