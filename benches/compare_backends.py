"""The Ray backend's cost per job against the local process pool, measured in the same
run on the same jobs (:mod:`bioavoid.evaluation.backends`).

    python benches/compare_backends.py                 # a Ray instance started here
    python benches/compare_backends.py --address ADDR  # a running Ray cluster
    python benches/compare_backends.py --quick         # fewer jobs

Two workloads, each run on both backends with 2 workers:

* ``empty``: jobs that return at once — the pure cost of sending a job and getting
  its result back;
* ``trial``: ``bioavoid sweep hexapod``'s job, one aimed trial (nearness perception,
  2 m path) — the cost a real sweep pays.

Each backend is warmed up first (the pool's processes spawned and their MuJoCo
imported, Ray connected and its workers started), then timed over the jobs. The
start-up is reported apart. Reported: wall time per job on each backend, Ray's
overhead per job (the difference) and the ratio Ray / local. Ray starts its workers
at niceness 15: measure on an otherwise idle machine.
"""

from __future__ import annotations

import argparse
import json
import os
import time

from bioavoid.evaluation.backends import run_jobs, use_backend
from bioavoid.evaluation.sweep import SweepJob, run_sweep_job


def empty(job: int) -> int:
    """A job that does nothing."""
    return job


def _trials(n: int) -> list[SweepJob]:
    from bioavoid.systems.hexapod.sweep import SweepConfig

    config = SweepConfig(controller="lstm", perception="nearness", path_m=2.0)
    return [SweepJob("bioavoid.systems.hexapod.sweep:trial", config, (), k % 4, k // 4)
            for k in range(n)]  # fmt: skip


def _timed(fn, jobs, workers: int) -> tuple[float, list]:
    from bioavoid.evaluation.backends import JobFailure

    t = time.perf_counter()
    out = dict(run_jobs(fn, jobs, workers))
    seconds = time.perf_counter() - t
    failed = [v for v in out.values() if isinstance(v, JobFailure)]
    if failed:
        raise SystemExit(f"compare_backends: {len(failed)} jobs failed: {failed[0]}")
    return seconds, [out[k] for k in sorted(out)]


def measure(backend: str, address: str | None, n_empty: int, n_trials: int) -> dict:
    """Start-up and per-job times of one backend."""
    with use_backend(backend, address if backend == "ray" else None):
        t = time.perf_counter()
        _timed(run_sweep_job, _trials(2), 2)  # spawn/connect, import MuJoCo in the workers
        startup = time.perf_counter() - t
        empty_s, empty_out = _timed(empty, list(range(n_empty)), 2)
        trial_s, trial_out = _timed(run_sweep_job, _trials(n_trials), 2)
    return {"startup_s": startup, "empty_s": empty_s, "trial_s": trial_s,
            "empty_out": empty_out, "trial_out": trial_out}  # fmt: skip


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--address", default=None, help="a Ray cluster (default: start one here)")
    p.add_argument("--quick", action="store_true", help="40 empty jobs and 4 trials")
    p.add_argument("--json", default=None, metavar="FILE", help="also write the numbers here")
    args = p.parse_args()
    os.environ.setdefault("MUJOCO_GL", "egl")
    n_empty, n_trials = (40, 4) if args.quick else (200, 8)
    local = measure("local", None, n_empty, n_trials)
    ray = measure("ray", args.address, n_empty, n_trials)
    same = local["trial_out"] == ray["trial_out"] and local["empty_out"] == ray["empty_out"]
    print(f"{n_empty} empty jobs and {n_trials} hexapod trials on 2 workers, warmed up")
    print(f"  start-up: local pool {local['startup_s']:.1f} s, Ray {ray['startup_s']:.1f} s")
    result = {"jobs": {"empty": n_empty, "trial": n_trials}, "same_results": same}
    for kind, n in (("empty", n_empty), ("trial", n_trials)):
        lo, ra = local[f"{kind}_s"] / n, ray[f"{kind}_s"] / n
        print(f"  {kind:<5}  local {1000 * lo:8.1f} ms/job   Ray {1000 * ra:8.1f} ms/job   "
              f"overhead {1000 * (ra - lo):+8.1f} ms/job   × {ra / lo:.2f}")  # fmt: skip
        result[kind] = {
            "local_ms": round(1000 * lo, 2),
            "ray_ms": round(1000 * ra, 2),
            "overhead_ms": round(1000 * (ra - lo), 2),
            "ratio": round(ra / lo, 3),
        }
    result["startup_s"] = {"local": round(local["startup_s"], 2), "ray": round(ray["startup_s"], 2)}
    print(f"  the two backends' results are {'equal' if same else 'DIFFERENT'}, job for job")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(result, fh, indent=1)


if __name__ == "__main__":
    main()
