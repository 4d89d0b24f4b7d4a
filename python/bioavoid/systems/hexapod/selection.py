"""Closed-loop model selection for ``bioavoid train hexapod --select closed-loop``.

A network fitted by imitation is scored on its one-step loss over held-out walks,
but driving changes what it sees (its own errors take it where the teacher never
went), so the fit with the lowest validation loss need not steer best. This
module scores each candidate the way ``bioavoid run`` scores the shipped weights
— the aimed trials of :func:`bioavoid.systems.hexapod.trials.run_trial` (start
1–1.5 m from an obstacle, 4 m without contact) — but on **training-family**
arenas of a selection seed that the training walks did not use, so the
evaluation arenas stay unseen until ``bioavoid run``. :func:`crawl_collisions`
scores them on the continuous crawl the same way (training-family layouts of
the selection seed), for what the aimed trials do not test: long walks that
recover from collisions and go on.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Iterator, Sequence
from typing import Any, TypeVar

from bioavoid.control import check_gain
from bioavoid.evaluation.parallel import imap_unordered, runs_here
from bioavoid.systems.hexapod.perception import Sensing

__all__ = ["closed_loop_successes", "crawl_collisions", "selection_seed"]

_WORKER: dict[str, Any] = {}
J = TypeVar("J")
R = TypeVar("R")


def selection_seed(train_seed: int) -> int:
    """The trial seed of the selection trials: (train_seed + 500) mod 1000. Its
    arenas (training family, ``seed·1000 + …``) never hold a training walk of
    ``train_seed`` (those are ``train_seed·1000 + k``)."""
    if not 0 <= train_seed < 1000:
        raise ValueError(f"train_seed: expected 0 ≤ seed < 1000, got {train_seed}")
    return (train_seed + 500) % 1000


def _trial(job: tuple[str, Sensing, int, int, float]) -> tuple[str, int, bool]:
    from bioavoid.systems.hexapod import trials as T
    from bioavoid.systems.hexapod.weights import load_lstm_cached

    weights, sensing, seed, index, lstm_gain = job
    lstm = load_lstm_cached(weights, _WORKER)
    rec = T.run_trial(
        _worker_env(sensing), "lstm", lstm, seed=seed, index=index, perception=sensing.perception,
        lstm_gain=lstm_gain,
    )  # fmt: skip
    return weights, index, bool(rec["success"])


def _each(fn: Callable[[J], R], jobs: list[J], workers: int, bar: Any) -> Iterator[R]:
    """fn(job) for every job, in this process (``workers`` 1) or over worker
    processes, in completion order; ``bar`` (tqdm) counts them."""
    here = runs_here(workers)
    results = map(fn, jobs) if here else imap_unordered(fn, jobs, workers, warn=bar.write)
    for result in results:
        yield result
        bar.update()


def _worker_env(sensing: Sensing) -> Any:
    from bioavoid.systems.hexapod import trials as T

    os.environ.setdefault("MUJOCO_GL", "egl")
    if _WORKER.get("env_key") != sensing.env_key:
        _WORKER["env"] = T.make_env(family="train", **sensing.env_kwargs)
        _WORKER["env_key"] = sensing.env_key
    return _WORKER["env"]


def _crawl(job: tuple[str, Sensing, int, int, float, float]) -> tuple[str, int, int, float]:
    from bioavoid.systems.hexapod import trials as T
    from bioavoid.systems.hexapod.weights import load_lstm_cached

    weights, sensing, seed, segment, distance_m, lstm_gain = job
    env = _worker_env(sensing)
    rec = T.run_crawl_segment(
        env, "lstm", load_lstm_cached(weights, _WORKER), seed=seed, segment=segment,
        distance_m=distance_m, perception=sensing.perception, lstm_gain=lstm_gain,
    )  # fmt: skip
    return weights, segment, int(rec["collisions"]), float(rec["distance_m"])


def crawl_collisions(
    weights: Sequence[str | os.PathLike[str]],
    *,
    perception: str = "grey",
    lighting: str = "headlight",
    crawl_m: float = 140.0,
    seed: int,
    camera_rate: float | None = None,
    workers: int | None = None,
    progress: bool = True,
    lstm_gain: float = 1.0,
) -> list[tuple[int, float]]:
    """(collisions, metres walked) of each LSTM weights file in a continuous crawl
    of ``crawl_m`` m (:func:`bioavoid.systems.hexapod.trials.run_crawl_segment`, in
    segments of :data:`bioavoid.systems.hexapod.runner.CRAWL_SEGMENT_M` as ``bioavoid
    run`` splits it) on **training-family** layouts of crawl seed ``seed``; the
    rest as :func:`closed_loop_successes`. A segment that reaches its time cap is
    not made up (the walked distance says so). Deterministic for a seed."""
    from tqdm.auto import tqdm

    from bioavoid.systems.hexapod.config import camera_rate_or_default
    from bioavoid.systems.hexapod.runner import (
        CRAWL_SEGMENT_M,
        MAX_CRAWL_SEGMENTS,
        crawl_segments,
        segment_distances,
    )

    sensing = Sensing(perception, camera_rate_or_default(camera_rate), lighting)
    if not (isinstance(crawl_m, int | float) and math.isfinite(crawl_m) and crawl_m > 0):
        raise ValueError(f"crawl_m: must be a finite distance > 0, got {crawl_m!r}")
    n = crawl_segments(crawl_m)
    if n > MAX_CRAWL_SEGMENTS:
        raise ValueError(
            f"crawl_m: at most {MAX_CRAWL_SEGMENTS * CRAWL_SEGMENT_M:g} m, got {crawl_m:g}"
        )
    paths = [str(w) for w in weights]
    gain = check_gain(lstm_gain, "lstm_gain")
    dists = segment_distances(crawl_m)
    jobs = [(w, sensing, seed, k, d, gain) for w in paths for k, d in enumerate(dists)]
    workers = workers or os.cpu_count() or 1
    got: dict[str, dict[int, tuple[int, float]]] = {w: {} for w in paths}
    bar = tqdm(total=len(jobs), unit="segment", desc="select crawl", disable=not progress)
    try:
        for w, k, hits, walked in _each(_crawl, jobs, workers, bar):
            got[w][k] = (hits, walked)
    finally:
        bar.close()
    # Summed in segment order, so the total does not depend on completion order.
    return [
        (sum(got[w][k][0] for k in range(n)), math.fsum(got[w][k][1] for k in range(n)))
        for w in paths
    ]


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
    (:func:`bioavoid.systems.hexapod.arena.build_arena`). Deterministic for a seed."""
    from tqdm.auto import tqdm

    from bioavoid.systems.hexapod.config import camera_rate_or_default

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
        for w, _, ok in _each(_trial, jobs, workers, bar):
            wins[w] += ok
    finally:
        bar.close()
    return [wins[w] for w in paths]
