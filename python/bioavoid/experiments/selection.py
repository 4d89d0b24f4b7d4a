"""Closed-loop model selection for ``bioavoid train hexapod --select closed-loop``.

A network fitted by imitation is scored on its one-step loss over held-out walks,
but driving changes what it sees (its own errors take it where the teacher never
went), so the fit with the lowest validation loss need not steer best. This
module scores each candidate the way ``bioavoid run`` scores the shipped weights
— the aimed trials of :func:`bioavoid.experiments.trials.run_trial` (start
1–1.5 m from an obstacle, 4 m without contact) — but on **training-family**
arenas of a selection seed that the training walks did not use, so the
evaluation arenas stay unseen until ``bioavoid run``.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import Any

from bioavoid.control import check_gain
from bioavoid.experiments.parallel import imap_unordered
from bioavoid.experiments.perception import Sensing

__all__ = ["closed_loop_successes", "selection_seed"]

_WORKER: dict[str, Any] = {}


def selection_seed(train_seed: int) -> int:
    """The trial seed of the selection trials: (train_seed + 500) mod 1000. Its
    arenas (training family, ``seed·1000 + …``) never hold a training walk of
    ``train_seed`` (those are ``train_seed·1000 + k``)."""
    if not 0 <= train_seed < 1000:
        raise ValueError(f"train_seed: expected 0 ≤ seed < 1000, got {train_seed}")
    return (train_seed + 500) % 1000


def _trial(job: tuple[str, Sensing, int, int, float]) -> tuple[str, int, bool]:
    from bioavoid.experiments import trials as T
    from bioavoid.experiments.weights import load_lstm_cached

    weights, sensing, seed, index, lstm_gain = job
    os.environ.setdefault("MUJOCO_GL", "egl")
    if _WORKER.get("env_key") != sensing.env_key:
        _WORKER["env"] = T.make_env(family="train", **sensing.env_kwargs)
        _WORKER["env_key"] = sensing.env_key
    lstm = load_lstm_cached(weights, _WORKER)
    rec = T.run_trial(
        _WORKER["env"], "lstm", lstm, seed=seed, index=index, perception=sensing.perception,
        lstm_gain=lstm_gain,
    )  # fmt: skip
    return weights, index, bool(rec["success"])


def closed_loop_successes(
    weights: Sequence[str | os.PathLike[str]],
    *,
    perception: str = "grey",
    lighting: str = "headlight",
    trials: int = 20,
    seed: int,
    camera_rate: float | None = None,
    workers: int | None = None,
    progress: bool = True,
    lstm_gain: float = 1.0,
) -> list[int]:
    """Successes of each LSTM weights file in ``trials`` aimed trials (LSTM
    controller at ``lstm_gain``, :class:`bioavoid.control.LstmController`) on
    training-family arenas of trial seed ``seed``, spread over ``workers``
    processes (default: all cores), lit by ``lighting``
    (:func:`bioavoid.envs.arena.build_arena`). Deterministic for a seed."""
    from tqdm.auto import tqdm

    from bioavoid.experiments import camera_rate_or_default

    # Checks perception, lighting and the rate (ValueError naming the argument).
    sensing = Sensing(perception, camera_rate_or_default(camera_rate), lighting)
    if not 1 <= trials <= 100:  # trial indices 0 … 99 (trials.trial_arena_seed)
        raise ValueError(f"trials: expected 1 … 100, got {trials}")
    paths = [str(w) for w in weights]
    gain = check_gain(lstm_gain, "lstm_gain")  # in the parent, before any worker starts
    jobs = [(w, sensing, seed, i, gain) for w in paths for i in range(trials)]
    workers = workers or os.cpu_count() or 1
    wins = dict.fromkeys(paths, 0)
    bar = tqdm(total=len(jobs), unit="trial", desc="select", disable=not progress)
    try:
        if workers == 1:
            results = map(_trial, jobs)
            for w, _, ok in results:
                wins[w] += ok
                bar.update()
        else:
            for w, _, ok in imap_unordered(_trial, jobs, workers, warn=bar.write):
                wins[w] += ok
                bar.update()
    finally:
        bar.close()
    return [wins[w] for w in paths]
