"""Probe: a teacher a reactive network can follow, on range eyes and on the LGMD.

``ReactiveGuide`` steers only from what lies in the camera's field: the nearest
ray hit (the expert's ray caster, 0.06 m up) in each camera half, +3…+39° and
−39…−3°. When either is nearer than TRIGGER_M (trunk centre) it turns at the
tightest turn (e = ±0.5) away from the nearer half — to the right when the two
are within MARGIN_M of each other, as a guide with a habit would — and keeps
that direction until both halves are clear beyond RELEASE_M. No memory beyond
that, no lookahead, nothing outside the camera's ±39°.

Modes (all with seed 000's pipeline otherwise: 10 walks × 2253 frames on training
arenas 0–9 at 5 Hz, 2-16-1 LSTM, BPTT as ``bioavoid train hexapod``, eq. (9),
the 20 trials of ``bioavoid run``):

- ``guide``: the guide itself steers the 20 trials;
- ``range``: the LSTM learns the guide from range eyes
  (``experiments/range_input_probe.py``'s inputs) and steers from them;
- ``lgmd``: the LSTM learns the guide from the LGMD outputs, as shipped.

``FIT_SEEDS=0,1,2,3`` (default ``0``, as shipped) fits one network per seed on the
same 10 walks (the seed draws the initial weights and the two held-out walks) and
runs the 20 trials with each, to show how much the result depends on the fit.

Exploratory (not a test)::

    MUJOCO_GL=egl python experiments/reactive_teacher_probe.py guide|range|lgmd

Measured values are in ``sims/README.md`` ("What the LGMD outputs encode").
"""

import multiprocessing as mp
import os
import sys

import numpy as np
from bioavoid.experiments import expert as X

TRIGGER_M, RELEASE_M, MARGIN_M = 0.75, 0.9, 0.1
MODE = sys.argv[1] if len(sys.argv) > 1 else "guide"


class ReactiveGuide(X.ReactiveGuide):
    """The package's guide with this module's distances, read when it is built (a
    caller may change them first; expert keyword arguments are ignored)."""

    def __init__(self, **_: object) -> None:
        super().__init__(trigger=TRIGGER_M, release=RELEASE_M, margin=MARGIN_M)


def _patch() -> None:
    X.Expert = ReactiveGuide  # type: ignore[misc]  (collect and ExpertController look it up)
    if MODE == "range":
        sys.path.insert(0, os.path.dirname(__file__))
        import range_input_probe as R

        R._patch()


def collect_one(arena: int, lighting: str = "headlight"):
    _patch()
    from bioavoid.experiments import collect as C

    return C.run_expert(arena, 2253, camera_rate=5.0, lighting=lighting)


def trial(args: tuple[str, str, int]) -> tuple[str, str, float]:
    _patch()
    from bioavoid import Lstm
    from bioavoid.experiments import trials as T

    controller, weights, index = args
    env = T.make_env(camera_rate=5.0)
    lstm = Lstm.load(weights) if weights else Lstm(2, 16, 1, seed=0)
    rec = T.run_trial(env, controller, lstm, seed=0, index=index)
    return rec["start"]["target_kind"], rec["outcome"], rec["path_m"]


def report(name: str, runs: list[tuple[str, str, float]]) -> None:
    ok = sum(r[1] == "success" for r in runs)
    kinds = ", ".join(
        f"{k} {sum(r[1] == 'success' for r in runs if r[0] == k)}/{sum(r[0] == k for r in runs)}"
        for k in sorted({r[0] for r in runs})
    )
    print(f"{name}: {ok}/20 trials ({kinds}), mean path {np.mean([r[2] for r in runs]):.2f} m")


if __name__ == "__main__":
    import tempfile

    os.environ.setdefault("MUJOCO_GL", "egl")
    ctx = mp.get_context("fork")
    if MODE == "guide":
        with ctx.Pool(os.cpu_count() or 1) as pool:
            report("guide", pool.map(trial, [("expert", "", i) for i in range(20)]))
        sys.exit(0)
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import range_input_probe as R

    seeds = R.fit_seeds()
    with ctx.Pool(os.cpu_count() or 1) as pool:
        trajs = pool.map(collect_one, range(10))
    e = np.concatenate([t.arrays["e"] for t in trajs])
    print(
        f"collected {len(e)} samples, {sum(t.distance_m for t in trajs):.1f} m, "
        f"{sum(t.collisions for t in trajs)} guide collisions, turning {np.mean(e != 0):.0%}"
    )
    for fit_seed in seeds:
        model, history, baseline = R.fit_as_shipped(trajs, seed=fit_seed)
        print(
            f"fit seed {fit_seed}: training loss {history.loss[0]:.4f} -> "
            f"{history.loss[-1]:.4f}, best validation {R.best_validation(history):.4f}, "
            f"mean-target baseline {baseline:.4f}"
        )
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "lstm.npz")
            model.save(path)
            with ctx.Pool(os.cpu_count() or 1) as pool:
                runs = pool.map(trial, [("lstm", path, i) for i in range(20)])
        report(f"{MODE} -> LSTM (fit seed {fit_seed})", runs)
