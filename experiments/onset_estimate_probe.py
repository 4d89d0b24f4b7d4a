"""Probe: what a trained LSTM's e does before its teacher starts a turn.

Runs the network open loop on the (u_left, u_right) of a ``bioavoid train
hexapod`` run's walks (``OUT/trajectories.npz``) and, at every clean turn onset
of the teacher (no turning in the 10 frames before, at least 15 frames into the
walk), prints e signed by the turn's side for frames −10 … +5, the share of
onsets with signed e ≥ 0.2 (eq. (9)'s threshold) and ≥ 0.1, and e on the
straight frames outside the 10 frames (2 s) before each onset. Then a hit / false-alarm
table: a hit when any of frames −3 … 0 reaches the threshold, a false alarm per
straight frame that does, for |e| and for the sum-rise rule's cue of
``lgmd_detector_ceiling.py`` (u_left + u_right, averaged over 0.4 s minus over
4 s, at the walks' 5 Hz)::

    python experiments/onset_estimate_probe.py OUT/trajectories.npz WEIGHTS.npz

Measured values: ``sims/README.md``, "What the network's e does before the guide
turns".
"""

import sys

import numpy as np
from bioavoid import Lstm
from bioavoid.control import LstmController
from bioavoid.experiments.collect import load_trajectories
from lgmd_detector_ceiling import sum_rise_cue

FRAMES = np.arange(-10, 6)
DT_S = 0.2


def main() -> None:
    walks, weights = sys.argv[1], sys.argv[2]
    around, hit_e, hit_cue, far_e, far_cue = [], [], [], [], []
    for walk in load_trajectories(walks):
        ul, ur, label = (walk.arrays[k] for k in ("u_left", "u_right", "e"))
        ctl = LstmController(Lstm.load(weights))
        e = np.array([ctl.error(a, b) for a, b in zip(ul, ur, strict=True)])
        cue = sum_rise_cue(ul + ur, DT_S)
        turning = np.abs(label) > 1e-9
        onsets = np.flatnonzero(turning[1:] & ~turning[:-1]) + 1
        onsets = [
            o for o in onsets if o >= 15 and o + 6 <= len(e) and not turning[o - 10 : o].any()
        ]
        near = np.zeros(len(e), dtype=bool)
        for o in onsets:
            near[o - 10 : o + 1] = True
            side = np.sign(label[o])
            around.append(e[o + FRAMES] * side)
            hit_e.append((e[o - 3 : o + 1] * side).max())
            hit_cue.append(cue[o - 3 : o + 1].max())
        straight = ~turning & ~near
        far_e.append(e[straight])
        far_cue.append(cue[straight])
    signed = np.array(around)
    fe, fc = np.concatenate(far_e), np.concatenate(far_cue)
    he, hc = np.array(hit_e), np.array(hit_cue)
    print(f"{walks}: {len(signed)} clean onsets, {len(fe)} straight frames")
    print("frame:             " + " ".join(f"{f:6d}" for f in FRAMES))
    print("mean signed e:     " + " ".join(f"{v:6.3f}" for v in signed.mean(axis=0)))
    print("P(signed e >= 0.2): " + " ".join(f"{v:5.2f}" for v in (signed >= 0.2).mean(axis=0)))
    print("P(signed e >= 0.1): " + " ".join(f"{v:5.2f}" for v in (signed >= 0.1).mean(axis=0)))
    share = np.mean(np.abs(fe) >= 0.2)
    print(f"straight frames: mean e {fe.mean():+.3f}, |e| >= 0.2 in {share:.3f}")
    for th in (0.2, 0.15, 0.13, 0.1):
        alarms = np.mean(np.abs(fe) >= th)
        print(f"  e >= {th:.2f}: hits {np.mean(he >= th):.2f}, false alarms {alarms:.3f}")
    for th in (0.1, 0.07, 0.05):
        alarms = np.mean(fc >= th)
        print(f"  cue >= {th:.2f}: hits {np.mean(hc >= th):.2f}, false alarms {alarms:.3f}")


if __name__ == "__main__":
    main()
