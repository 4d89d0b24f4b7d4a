"""Probe: the reactive guide by itself on the selection trials (training side).

``ReactiveGuide`` steers the aimed trials of ``run_trial`` as the ``expert``
controller (as ``reactive_teacher_probe.py guide`` does on the evaluation
trials), but on the closed-loop selection's arenas: training family, trial seed
500 (``selection_seed(0)``), nearness camera, 5 Hz. The evaluation arenas are
not used. Prints the passes and every failed trial (index, aimed obstacle,
outcome, path, nearest obstacle)::

    MUJOCO_GL=egl python experiments/guide_alone_probe.py TRIGGER_M RELEASE_M [TRIALS]

``GUIDE_RAYS=79`` sets the ray count (37), ``GUIDE_SEE_CENTRE=1`` gives
``blind_centre=False``, ``GUIDE_TURN_E=0.3`` turns at that |e| instead of 0.5
(gentler), ``GUIDE_REVERSE=1`` adds a rule tried once and dropped:
while turning, reverse when the half turned towards is nearer than the other by
the margin and nearer than the trigger. ``GUIDE_SIDE_DEG`` and
``GUIDE_SIDE_MEMORY_S`` as in ``guide_trigger_probe.py``. ≈ 45 s per 20 trials
on 2 cores. Measured values are in ``sims/README.md`` ("A guide that sees
straight ahead" and "Turning into what it passed").
"""

import multiprocessing as mp
import os
import sys

import numpy as np

TRIGGER_M, RELEASE_M = float(sys.argv[1]), float(sys.argv[2])
TRIALS = int(sys.argv[3]) if len(sys.argv) > 3 else 40
# GUIDE_TURN_E=0.3: the guide's |e| while turning (0.5, the tightest turn, Φ = 100 mm).
TURN_E = float(os.environ.get("GUIDE_TURN_E", "0.5"))
if not 0.2 <= TURN_E <= 0.5:  # below 0.2 eq. (9) walks straight; 0.5 is the tightest turn
    sys.exit(f"GUIDE_TURN_E: expected 0.2 ≤ |e| ≤ 0.5, got {TURN_E}")
TURN_SCALE = TURN_E / 0.5


def _guide_class():
    from bioavoid.experiments import expert as X

    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    from guide_trigger_probe import guide_options

    options = guide_options(TRIGGER_M, RELEASE_M)
    reverse = os.environ.get("GUIDE_REVERSE") == "1"

    class Guide(X.ReactiveGuide):
        def __init__(self, **_: object) -> None:
            super().__init__(**options)

        def step(self, env, dt=None):  # type: ignore[no-untyped-def]
            turn_before = self._turn
            e = super().step(env, dt) * TURN_SCALE
            self.last_error = e
            if not (reverse and turn_before != 0 and self._turn == turn_before):
                return e
            raw = env.unwrapped
            dist, _ = self.scan(raw.model, raw.data)
            d_left, d_right = float(np.min(dist[self.left])), float(np.min(dist[self.right]))
            towards, away = (d_right, d_left) if self._turn > 0 else (d_left, d_right)
            if min(d_left, d_right) < self.guide_trigger and towards < away - self.margin:
                self._turn = -self._turn
                self.last_error = 0.5 * TURN_SCALE * self._turn
            return self.last_error

    return X, Guide


def trial(index: int) -> tuple[int, str, str, float, float]:
    os.environ.setdefault("MUJOCO_GL", "egl")
    from bioavoid import Lstm
    from bioavoid.experiments import trials as T
    from bioavoid.experiments.selection import selection_seed

    X, guide = _guide_class()
    X.Expert = guide  # type: ignore[misc]  (ExpertController builds X.Expert)
    env = T.make_env(camera_rate=5.0, perception="nearness", family="train")
    rec = T.run_trial(env, "expert", Lstm(2, 16, 1, seed=0), seed=selection_seed(0), index=index)
    kind = rec["start"]["target_kind"]
    return index, kind, rec["outcome"], rec["path_m"], rec["min_nearest_obstacle_m"]


if __name__ == "__main__":
    with mp.get_context("spawn").Pool(2) as pool:
        runs = sorted(pool.map(trial, range(TRIALS)))
    passes = sum(r[2] == "success" for r in runs)
    flags = {k: v for k, v in os.environ.items() if k.startswith("GUIDE_")}
    print(f"guide {TRIGGER_M:g}/{RELEASE_M:g} m {flags}: {passes}/{TRIALS}")
    for i, kind, outcome, path, near in runs:
        if outcome != "success":
            print(f"  trial {i}: {kind} {outcome} after {path:.2f} m, nearest {near:.2f} m")
