"""Probe: does the seed 000 pipeline work when its two inputs carry obstacle information?

A control for the LGMD results. Everything is as in ``bioavoid train hexapod`` and
``bioavoid run`` — the same expert (``side_bias=1.0``) guiding 10 walks of 2253
frames on training arenas 0–9 at 5 Hz, the same 2-16-1 LSTM trained by BPTT on
e + 0.5 (1000 iterations, lr 0.03, clip 0.05, arenas 4 and 6 held out), the same
eq. (9) mapping and the same 20 trials (seed 0, evaluation arenas, 4 m) — except
that the two inputs are not the LGMD outputs but **range eyes**: for each camera
half (rays at +3°…+39° and −39°…−3°, 0.06 m above the floor, the expert's own
ray caster), u = 0.5 + 0.5·max(0, 1 − d/1 m) with d the nearest hit, so u lies in
the LGMD's [0.5, 1] and rises as an obstacle in that half comes within 1 m. The
images are still rendered (the trial runner needs them) but not used.

If this reaches the paper's 17/20 the imitation, the network and the closed loop
are sound and the LGMD's outputs are what falls short. Exploratory (not a test;
≈ 3.5 min on 2 cores)::

    MUJOCO_GL=egl python experiments/range_input_probe.py ['{"side_bias": 1.0}' [ITERATIONS]]

The optional arguments are the expert's keyword arguments as JSON (default: those
of ``bioavoid train hexapod``) and the training iterations (1000).

Measured values are in ``sims/README.md`` ("What the LGMD outputs encode").
"""

import json
import math
import multiprocessing as mp
import os
import sys

import numpy as np
from bioavoid.envs import hexapod as H
from bioavoid.experiments import collect as C
from bioavoid.experiments import perception as P
from bioavoid.experiments import trials as T
from bioavoid.experiments.expert import Expert

RANGE_M = 1.0
# Read only when run as a script (other probes import RangeEyes from here).
_ARGS = sys.argv[1:] if os.path.basename(sys.argv[0]) == "range_input_probe.py" else []
EXPERT_KWARGS = json.loads(_ARGS[0]) if _ARGS else {"side_bias": 1.0}
ITERATIONS = int(_ARGS[1]) if len(_ARGS) > 1 else 1000
_CURRENT: list[H.HexapodArenaEnv] = []
_observe = H.HexapodArenaEnv._observe


def _observe_and_remember(self: H.HexapodArenaEnv) -> np.ndarray:
    _CURRENT[:] = [self]  # the range eyes read the env that produced the frame
    return _observe(self)


class RangeEyes:
    """Drop-in for ``BinocularLgmd`` in this probe: ``step(frame) -> (u_left, u_right)``."""

    def __init__(self, *_: object, **__: object) -> None:
        self.scanner = Expert(n_rays=37, fan_deg=39.0)
        self.left = self.scanner.angles > math.radians(2.9)
        self.right = self.scanner.angles < -math.radians(2.9)

    def reset(self) -> None:
        pass

    def step(self, frame: np.ndarray) -> tuple[float, float]:
        env = _CURRENT[0]
        dist, _ = self.scanner.scan(env.model, env.data)
        out = []
        for half in (self.left, self.right):
            d = float(np.min(dist[half]))
            out.append(0.5 + 0.5 * max(0.0, 1.0 - d / RANGE_M) if math.isfinite(d) else 0.5)
        return out[0], out[1]


def _patch() -> None:
    H.HexapodArenaEnv._observe = _observe_and_remember  # type: ignore[method-assign]
    P.BinocularLgmd = RangeEyes  # type: ignore[misc,assignment]  (collect and trials use it)


def collect_one(arena: int) -> C.Trajectory:
    _patch()
    return C.run_expert(arena, 2253, camera_rate=5.0, expert_kwargs=EXPERT_KWARGS)


def fit_seeds() -> list[int]:
    """The fit seeds of ``FIT_SEEDS`` (comma-separated; default ``0``, as shipped),
    parsed before any walk is collected so that a typo fails at once."""
    text = os.environ.get("FIT_SEEDS", "0")
    try:
        seeds = [int(v) for v in text.split(",") if v.strip()]
    except ValueError:
        sys.exit(f"FIT_SEEDS: expected comma-separated integers, got {text!r}")
    if not seeds:
        sys.exit(f"FIT_SEEDS: no seed in {text!r}")
    return seeds


def best_validation(history) -> float:
    """The lowest validation loss of a fit (NaN if it held nothing out)."""
    return float(np.min(history.val_loss)) if history.val_loss is not None else math.nan


def fit_as_shipped(trajs: list[C.Trajectory], iterations: int = 1000, seed: int = 0):
    """The 2-16-1 LSTM fitted as ``bioavoid train hexapod`` does (lr 0.03, clip
    0.05, 20 % of the walks held out); returns (model, history, mean-target loss).
    ``seed`` (0, as shipped) draws the initial weights and the held-out walks."""
    from bioavoid.train import fit_lstm

    model, history = fit_lstm(
        [t.inputs for t in trajs],
        [t.targets for t in trajs],
        hidden=16,
        iterations=iterations,
        lr=0.03,
        seed=seed,
        head_activation="sigmoid",
        validation=0.2,
        clip_norm=0.05,
        progress=False,
    )
    e = np.concatenate([t.arrays["e"] for t in trajs])
    return model, history, float(np.mean((e - e.mean()) ** 2))


def lstm_trial(args: tuple[str, int]) -> tuple[str, str, float]:
    """One of the 20 trials of ``bioavoid run`` (seed 0, 5 Hz) with the LSTM weights
    at ``args[0]``, on whatever inputs the process has patched in (none: the LGMD)."""
    from bioavoid import Lstm

    weights, index = args
    env = T.make_env(camera_rate=5.0)
    rec = T.run_trial(env, "lstm", Lstm.load(weights), seed=0, index=index)
    return rec["start"]["target_kind"], rec["outcome"], rec["path_m"]


def trial(args: tuple[str, int]) -> tuple[str, str, float]:
    _patch()
    return lstm_trial(args)


if __name__ == "__main__":
    import tempfile

    os.environ.setdefault("MUJOCO_GL", "egl")
    ctx = mp.get_context("fork")
    with ctx.Pool(os.cpu_count() or 1) as pool:
        trajs = pool.map(collect_one, range(10))
    print(
        f"collected {sum(len(t) for t in trajs)} samples, "
        f"{sum(t.distance_m for t in trajs):.1f} m, {sum(t.collisions for t in trajs)} collisions"
    )
    model, history, baseline = fit_as_shipped(trajs, ITERATIONS)
    print(
        f"expert {EXPERT_KWARGS}, {ITERATIONS} iterations: training loss "
        f"{history.loss[0]:.4f} -> {history.loss[-1]:.4f}, "
        f"mean-target baseline {baseline:.4f}"
    )
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "range_lstm.npz")
        model.save(path)
        with ctx.Pool(os.cpu_count() or 1) as pool:
            runs = pool.map(trial, [(path, i) for i in range(20)])
    ok = sum(r[1] == "success" for r in runs)
    print(f"range eyes -> 2-16-1 LSTM -> eq. (9): {ok}/20 trials succeed")
    for kind in sorted({r[0] for r in runs}):
        rs = [r for r in runs if r[0] == kind]
        print(f"  {kind}: {sum(r[1] == 'success' for r in rs)}/{len(rs)}")
