"""Probe: does the nearness LSTM learn better from a guide with other settings?

The same pipeline as ``bioavoid train hexapod --perception nearness --fits 4
--select closed-loop`` — ten guided walks on training arenas 0–9, four fits on one
held-out split, 20 aimed trials per fit on training-family arenas of trial seed
500 — runs with the given trigger and release (and the guide options below), and
prints the selection trials only. The evaluation arenas are not used: a
training-side comparison. The guide's first distances (0.75 m / 0.9 m) gave 12,
11, 8 and 11 of 20; 0.9 / 1.05 m gave 16, 15, 14, 17 (the seventh session's
shipped weights). Exploratory (≈ 7 min on 2 cores)::

    MUJOCO_GL=egl python experiments/guide_trigger_probe.py TRIGGER_M RELEASE_M OUT

``GUIDE_RAYS=79`` sets the guide's ray count, ``GUIDE_SEE_CENTRE=1`` lets the
rays within ±2.9° of straight ahead trigger it (``ReactiveGuide(blind_centre=False)``;
with both, 0.9 / 1.05 m gives the shipped weights' walks and fits).
``GUIDE_SIDE_DEG=120`` chooses a turn's side from rays out to ±120° too
(``side_deg``), ``GUIDE_SIDE_MEMORY_S=4`` from the camera's hits of the last
4 s (``side_memory_s``).

Measured values are in ``sims/README.md`` ("The nearness perception in the
package", "A guide that sees straight ahead" and "Turning into what it passed").
"""

import os
import sys

from bioavoid.experiments.collect import collect, save_trajectories
from bioavoid.experiments.selection import closed_loop_successes, selection_seed
from bioavoid.train import HEXAPOD_RECIPE, fit_candidates

OPTIONS = {**HEXAPOD_RECIPE, "progress": False}  # bioavoid train hexapod's defaults


def guide_options(trigger: float, release: float) -> dict:
    """``ReactiveGuide`` options: the distances, plus ``GUIDE_RAYS``,
    ``GUIDE_SEE_CENTRE``, ``GUIDE_SIDE_DEG`` and ``GUIDE_SIDE_MEMORY_S`` from the
    environment (also read by guide_alone_probe)."""
    guide: dict = {"trigger": trigger, "release": release}

    def number(name: str, kind: type) -> float:
        try:
            return kind(os.environ[name])
        except ValueError:
            sys.exit(f"{name}: expected a {kind.__name__}, got {os.environ[name]!r}")

    if "GUIDE_RAYS" in os.environ:  # ray count of the guide's fan (37)
        guide["n_rays"] = number("GUIDE_RAYS", int)
    if os.environ.get("GUIDE_SEE_CENTRE") == "1":  # the centre rays trigger too
        guide["blind_centre"] = False
    if "GUIDE_SIDE_DEG" in os.environ:  # the side also weighs rays out to ±this (0: off)
        guide["side_deg"] = number("GUIDE_SIDE_DEG", float)
    if "GUIDE_SIDE_MEMORY_S" in os.environ:  # ... or camera hits of the last N s
        guide["side_memory_s"] = number("GUIDE_SIDE_MEMORY_S", float)
    return guide


if __name__ == "__main__":
    trigger, release, out = float(sys.argv[1]), float(sys.argv[2]), sys.argv[3]
    os.makedirs(out, exist_ok=True)
    guide = guide_options(trigger, release)
    walks = collect(10, 22530, seed=0, progress=False, camera_rate=5.0, perception="nearness",
                    teacher="reactive", expert_kwargs=guide)  # fmt: skip
    save_trajectories(os.path.join(out, "trajectories.npz"), walks)
    dist, hits = sum(t.distance_m for t in walks), sum(t.collisions for t in walks)
    print(f"guide {trigger:g}/{release:g} m: {dist:.1f} m, {hits} collisions", flush=True)
    x, y = [t.inputs for t in walks], [t.targets for t in walks]
    fits = fit_candidates(x, y, fits=4, seed=0, validation=0.2, **OPTIONS)
    paths = [os.path.join(out, f"fit{k}.npz") for k in range(len(fits))]
    for path, (model, _) in zip(paths, fits, strict=True):
        model.save(path)
    wins = closed_loop_successes(
        paths, perception="nearness", trials=20, seed=selection_seed(0), progress=False
    )
    for k, (_, h) in enumerate(fits):
        print(f"fit {k}: best validation {float(h.val_loss.min()):.4f}, selection {wins[k]}/20")
