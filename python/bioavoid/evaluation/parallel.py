"""Jobs over local worker processes that survive a worker's death.

``multiprocessing.Pool.imap_unordered`` waits forever for the job of a worker
that died in native code (a segfault): the pool replaces the process but the
job's result never comes. :func:`imap_unordered` runs the jobs on a
``concurrent.futures.ProcessPoolExecutor`` instead, which breaks when a worker
dies; the jobs that had not finished then run again in a new pool, at most
``restarts`` times, and after that a RuntimeError says so. The experiments' jobs
are deterministic, so a rerun job gives what it would have given.

:func:`imap_unordered` runs on the backend :func:`bioavoid.evaluation.backends.use_backend`
selected: this local pool by default (:func:`local_imap_unordered`), or Ray.
"""

from __future__ import annotations

import multiprocessing as mp
import sys
from collections.abc import Callable, Iterator, Sequence
from typing import TypeVar

__all__ = [
    "POOL_RESTARTS",
    "WorkerLostError",
    "imap_unordered",
    "local_imap_unordered",
    "runs_here",
]

J = TypeVar("J")
R = TypeVar("R")

#: How many times a pool whose worker died is replaced.
POOL_RESTARTS = 2

_UNGUARDED = (
    "worker processes are spawned and re-import the main script, so the call that "
    'starts them must be under `if __name__ == "__main__":`'
)


def _warn(message: str) -> None:
    print(message, file=sys.stderr, flush=True)


class WorkerLostError(RuntimeError):
    """Worker processes kept dying: no pool restart is left. ``unfinished`` holds the
    indices of the jobs that never finished."""

    def __init__(self, message: str, unfinished: Sequence[int]) -> None:
        super().__init__(message)
        self.unfinished = tuple(unfinished)


def runs_here(workers: int, jobs: int = 2) -> bool:
    """Whether a runner runs its ``jobs`` in this process: one worker, or one job, on
    the local backend. On Ray every job is a task."""
    from bioavoid.evaluation.backends import current_backend

    return current_backend()[0] == "local" and (workers <= 1 or jobs <= 1)


def imap_unordered(
    fn: Callable[[J], R],
    jobs: Sequence[J],
    workers: int,
    *,
    initializer: Callable[[], None] | None = None,
    restarts: int = POOL_RESTARTS,
    counter: dict[str, int] | None = None,
    warn: Callable[[str], None] = _warn,
) -> Iterator[R]:
    """Yield ``fn(job)`` for every job, in completion order, on the current backend
    (:mod:`bioavoid.evaluation.backends`): :func:`local_imap_unordered` over
    ``workers`` processes, or Ray tasks (its own retries replace ``restarts``).
    Exceptions raised by ``fn`` propagate as they are."""
    from bioavoid.evaluation.backends import current_backend, ray_imap_unordered

    if current_backend()[0] == "ray":
        return ray_imap_unordered(fn, jobs, workers, initializer=initializer, warn=warn)
    return local_imap_unordered(fn, jobs, workers, initializer=initializer, restarts=restarts,
                                counter=counter, warn=warn)  # fmt: skip


def local_imap_unordered(
    fn: Callable[[J], R],
    jobs: Sequence[J],
    workers: int,
    *,
    initializer: Callable[[], None] | None = None,
    restarts: int = POOL_RESTARTS,
    counter: dict[str, int] | None = None,
    warn: Callable[[str], None] = _warn,
) -> Iterator[R]:
    """Yield ``fn(job)`` for every job, in completion order, from ``workers``
    spawned processes (each runs ``initializer`` first).

    When a worker dies, the unfinished jobs run again in a new pool (up to
    ``restarts`` times; ``warn`` is told each time and ``counter["restarts"]``
    counts them). Exceptions raised by ``fn`` propagate as they are.
    """
    from concurrent.futures import ProcessPoolExecutor, as_completed
    from concurrent.futures.process import BrokenProcessPool

    if workers < 1:
        raise ValueError(f"workers: must be >= 1, got {workers}")
    if restarts < 0:
        raise ValueError(f"restarts: must be >= 0, got {restarts}")
    ctx = mp.get_context("spawn")
    pending = list(range(len(jobs)))
    done = 0
    while pending:
        finished: set[int] = set()
        pool = ProcessPoolExecutor(
            min(workers, len(pending)), mp_context=ctx, initializer=initializer
        )
        try:
            futures = {pool.submit(fn, jobs[i]): i for i in pending}
            for future in as_completed(futures):
                result = future.result()
                finished.add(futures[future])
                yield result
        except BrokenProcessPool:
            left = len(pending) - len(finished)
            if done >= restarts:
                # No job finished at all: most often the workers died starting up.
                hint = f" (if this runs from a script: {_UNGUARDED})" if left == len(jobs) else ""
                raise WorkerLostError(
                    f"a worker process died in pool {done + 1} of {restarts + 1} (no restart "
                    f"left); {left} of {len(jobs)} jobs unfinished{hint}",
                    [i for i in pending if i not in finished],
                ) from None
            done += 1
            if counter is not None:
                counter["restarts"] = done
            warn(
                f"a worker process died; rerunning the {left} unfinished jobs in a new "
                f"pool (restart {done} of {restarts})"
            )
        finally:
            # As multiprocessing.Pool's exit: do not wait for jobs nobody will read
            # (a job's exception, Ctrl-C, or the caller leaving the loop).
            pool.shutdown(wait=False, cancel_futures=True)
        pending = [i for i in pending if i not in finished]
