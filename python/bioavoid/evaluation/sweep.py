"""``bioavoid sweep SYSTEM --grid FILE.toml``: a system's trials over a grid of its
config values and seeds, as one table and one plot per swept field.

The grid file (``examples/sweeps/`` has one per system that sweeps)::

    [sweep]
    seeds = [0, 1]        # experiment seeds
    trials = 2            # trials per seed and grid point: index 0 … trials − 1
    metric = "success"    # the plotted metric (default: the system's headline)

    [sweep.set]           # sweep-config fields of every job
    perception = "nearness"

    [sweep.grid]          # sweep-config fields swept: every combination of their values
    lstm_gain = [0.8, 1.0]

The fields are those of the system's sweep config (its run config, or the
``sweep_config`` it registers: ``bioavoid sweep --help`` lists them per system).
A job is one trial, the system's ``sweep_entry`` (``trial(config, *, seed, index)``):
a pure function of its config, seed and index, so that any backend
(:mod:`bioavoid.evaluation.backends`) gives the same result. Jobs run in the order
grid point × seed × index. A job that raises is a row with status "failed", its
error and traceback in ``sweep.json``; the others still run. Ctrl-C keeps the rows
done so far (``interrupted`` in ``sweep.json``).

Writes into ``out``: ``sweep.csv`` (one row per job: the swept fields, seed, index,
status, error, the trial's metrics), ``sweep.json`` (the grid, the backend, the rows,
the failures with tracebacks, the summary per swept value) and
``sweep_<field>.png`` per swept field: the metric's mean at each value over the
other fields, the seeds and the trials, with 95 % intervals (Wilson for a 0/1
metric, else mean ± 1.96 standard errors).
"""

from __future__ import annotations

import csv
import dataclasses
import itertools
import json
import math
import os
import sys
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from bioavoid.config import config_from_mapping
from bioavoid.errors import ConfigError

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

__all__ = ["SweepGrid", "SweepJob", "load_grid", "plan_sweep", "run_sweep", "run_sweep_job"]

_SWEEP_KEYS = {"seeds", "trials", "metric", "set", "grid"}


@dataclass(frozen=True)
class SweepGrid:
    """A sweep (module docstring): ``seeds``, ``trials`` per seed and grid point, the
    plotted ``metric`` (None: the system's headline), the fields ``fixed`` in every
    job and the ``grid`` of swept fields (name → values, in the file's order)."""

    seeds: tuple[int, ...]
    trials: int = 1
    metric: str | None = None
    fixed: Mapping[str, Any] = field(default_factory=dict)
    grid: Mapping[str, tuple[Any, ...]] = field(default_factory=dict)
    source: str = ""

    def __post_init__(self) -> None:
        src = self.source
        if not self.seeds or not all(
            isinstance(s, int) and not isinstance(s, bool) and s >= 0 for s in self.seeds
        ):
            raise ConfigError("seeds", f"expected a list of integers >= 0, got {self.seeds!r}", src)
        if len(set(self.seeds)) != len(self.seeds):
            raise ConfigError("seeds", f"a seed is listed twice: {list(self.seeds)}", src)
        if isinstance(self.trials, bool) or not isinstance(self.trials, int) or self.trials < 1:
            raise ConfigError("trials", f"expected an integer >= 1, got {self.trials!r}", src)
        if self.metric is not None and not isinstance(self.metric, str):
            raise ConfigError("metric", f"expected a metric name, got {self.metric!r}", src)
        for name, values in self.grid.items():
            if not isinstance(values, tuple) or not values:
                raise ConfigError(f"grid.{name}", "expected a non-empty list of values", src)
            if len(set(map(repr, values))) != len(values):
                raise ConfigError(f"grid.{name}", f"a value is listed twice: {list(values)}", src)
        both = sorted(set(self.grid) & set(self.fixed))
        if both:
            raise ConfigError(f"grid.{both[0]}", "is both set and swept", src)

    @property
    def points(self) -> list[dict[str, Any]]:
        """Every combination of the swept values, in the grid's order."""
        names = list(self.grid)
        combos = itertools.product(*self.grid.values())
        return [dict(zip(names, combo, strict=True)) for combo in combos]


def load_grid(path: str | os.PathLike[str]) -> SweepGrid:
    """The :class:`SweepGrid` of the ``[sweep]`` table of TOML file ``path``
    (FileNotFoundError, or ConfigError naming the key and the file)."""
    p = Path(path)
    if not p.is_file():
        raise FileNotFoundError(f"grid: no such file {p}")
    try:
        data = tomllib.loads(p.read_text())
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise ConfigError("grid", f"not a TOML file ({exc})", str(p)) from None
    table = data.get("sweep")
    if not isinstance(table, dict):
        raise ConfigError("sweep", "expected a [sweep] table", str(p))
    unknown = sorted(set(table) - _SWEEP_KEYS)
    if unknown:
        raise ConfigError(unknown[0], f"unknown key (expected {sorted(_SWEEP_KEYS)})", str(p))
    if "seeds" not in table:
        raise ConfigError("seeds", "missing: the list of seeds to run", str(p))
    fixed, grid = table.get("set", {}), table.get("grid", {})
    for key, value in (("set", fixed), ("grid", grid)):
        if not isinstance(value, dict):
            raise ConfigError(key, "expected a table", str(p))
    for name, values in grid.items():
        if not isinstance(values, list):
            raise ConfigError(f"grid.{name}", f"expected a list of values, got {values!r}", str(p))
    seeds = table["seeds"]
    if not isinstance(seeds, list):
        raise ConfigError("seeds", f"expected a list of integers >= 0, got {seeds!r}", str(p))
    return SweepGrid(
        seeds=tuple(seeds),
        trials=table.get("trials", 1),
        metric=table.get("metric"),
        fixed=dict(fixed),
        grid={k: tuple(v) for k, v in grid.items()},
        source=str(p),
    )


@dataclass(frozen=True)
class SweepJob:
    """One job of a sweep: the system's sweep ``entry`` ("module:function"), the run
    ``config`` of its grid ``point``, the ``seed`` and the trial ``index``."""

    entry: str
    config: Any
    point: tuple[tuple[str, Any], ...]
    seed: int
    index: int


def run_sweep_job(job: SweepJob) -> dict[str, Any]:
    """Run one :class:`SweepJob` here (in a worker of either backend): the trial's
    scalar metrics."""
    import importlib

    module, _, name = job.entry.partition(":")
    trial = getattr(importlib.import_module(module), name)
    metrics: dict[str, Any] = trial(job.config, seed=job.seed, index=job.index)
    return metrics


def plan_sweep(system: Any, grid: SweepGrid) -> list[SweepJob]:
    """The jobs of ``grid`` on ``system`` (a :class:`~bioavoid.systems.registry.System`
    with a sweep): grid point × seed × index. Every point's config is built and
    checked here, before anything runs (ConfigError naming the field and the file)."""
    if system.sweep_entry is None:
        raise ValueError(f"system: {system.name} has no sweep")
    cls: type = system.sweep_config
    known = [f.name for f in dataclasses.fields(cls)]
    for name in (*grid.fixed, *grid.grid):
        if name not in known:
            raise ConfigError(name, f"not a field of {system.name}'s sweep config (expected "
                              f"one of {', '.join(known)})", grid.source)  # fmt: skip
    jobs = []
    for point in grid.points:
        config: Any = config_from_mapping(cls, {**grid.fixed, **point}, grid.source)
        for seed in grid.seeds:
            for index in range(grid.trials):
                jobs.append(SweepJob(system.sweep_entry, config, tuple(point.items()), seed,
                                     index))  # fmt: skip
    return jobs


def _interval(values: list[float], binary: bool) -> tuple[float, float | None, float | None]:
    """(mean, low, high): Wilson for a 0/1 metric, else mean ± 1.96 standard errors
    (no interval from one value)."""
    from bioavoid.evaluation.stats import wilson_interval

    n = len(values)
    mean = sum(values) / n
    if binary:
        low, high = wilson_interval(int(sum(values)), n)
        return mean, low, high
    if n < 2:
        return mean, None, None
    sd = math.sqrt(sum((v - mean) ** 2 for v in values) / (n - 1))
    half = 1.96 * sd / math.sqrt(n)
    return mean, mean - half, mean + half


def _number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def summarise(rows: list[dict[str, Any]], names: list[str], metric: str) -> dict[str, Any]:
    """Per swept field and value: n, mean and 95 % interval of ``metric`` over the
    finished rows (the other fields, the seeds and the trials pooled), and how many
    finished rows have no value of it (``missing``). The interval is Wilson's if the
    metric is 0 or 1 in every finished row, else mean ± 1.96 standard errors."""
    summary: dict[str, Any] = {}
    ok = [r for r in rows if r["status"] == "ok"]
    binary = all(r.get(metric) in (0, 1) for r in ok if _number(r.get(metric)))
    for name in names or ["seed"]:
        values: dict[str, list[float]] = {}
        missing: dict[str, int] = {}
        order: list[Any] = []
        for r in ok:
            key = r[name]
            if repr(key) not in values:
                order.append(key)
                values[repr(key)], missing[repr(key)] = [], 0
            if _number(r.get(metric)):
                values[repr(key)].append(float(r[metric]))
            else:
                missing[repr(key)] += 1
        entries = []
        for key in order:
            v = values[repr(key)]
            mean, low, high = _interval(v, binary) if v else (None, None, None)
            entries.append({"value": key, "n": len(v), "missing": missing[repr(key)],
                            "mean": None if mean is None else round(mean, 6),
                            "ci95": None if low is None or high is None
                            else [round(low, 6), round(high, 6)]})  # fmt: skip
        summary[name] = entries
    return summary


def _plot(summary: dict[str, Any], metric: str, system: str, out: Path) -> dict[str, str]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    files = {}
    for name, entries in summary.items():
        entries = [e for e in entries if e["mean"] is not None]
        if not entries:
            continue
        fig, ax = plt.subplots(figsize=(5.5, 3.6))
        labels = [str(e["value"]) for e in entries]
        numeric = all(isinstance(e["value"], (int, float)) and not isinstance(e["value"], bool)
                      for e in entries)  # fmt: skip
        xs = [float(e["value"]) for e in entries] if numeric else list(range(len(entries)))
        means = [e["mean"] for e in entries]
        ci = [e["ci95"] or [e["mean"], e["mean"]] for e in entries]
        err = [[m - c[0] for m, c in zip(means, ci, strict=True)],
               [c[1] - m for m, c in zip(means, ci, strict=True)]]  # fmt: skip
        ax.errorbar(xs, means, yerr=err, fmt="o-", capsize=4)
        if all(0.0 <= c[0] and c[1] <= 1.0 for c in ci):
            ax.set_ylim(-0.05, 1.05)  # a share: its whole range
        if not numeric:
            ax.set_xticks(xs, labels)
        ax.set_xlabel(name)
        ax.set_ylabel(f"{metric} (mean, 95 % interval)")
        ax.set_title(f"bioavoid sweep {system}: {metric} against {name}")
        for x, e in zip(xs, entries, strict=True):
            ax.annotate(f"n={e['n']}", (x, e["mean"]), textcoords="offset points",
                        xytext=(4, 4), fontsize=7)  # fmt: skip
        fig.tight_layout()
        path = out / f"sweep_{name}.png"
        fig.savefig(path, dpi=110)
        plt.close(fig)
        files[f"plot_{name}"] = path.name
    return files


def _write(out: Path, header: dict[str, Any], rows: list[dict[str, Any]],
           failures: list[dict[str, Any]], names: list[str], metric: str,
           system: str, plots: bool) -> dict[str, Any]:  # fmt: skip
    rows = sorted(rows, key=lambda r: r["job"])
    metrics: list[str] = []
    for r in rows:
        for k in r.get("metrics", []):
            if k not in metrics:
                metrics.append(k)
    flat = [{**{k: r[k] for k in ("job", *names, "seed", "index", "status", "error")},
             **{m: r.get(m) for m in metrics}} for r in rows]  # fmt: skip
    with open(out / "sweep.csv", "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=["job", *names, "seed", "index", "status",
                                                "error", *metrics])  # fmt: skip
        writer.writeheader()
        for r in flat:
            writer.writerow({k: "" if v is None else v for k, v in r.items()})
    summary = summarise(flat, names, metric)
    files = {"table": "sweep.csv", "json": "sweep.json"}
    if plots:
        files.update(_plot(summary, metric, system, out))
    result = {**header, "metric": metric, "done": len(rows), "files": files,
              "summary": summary, "rows": flat, "failures": failures}  # fmt: skip
    with open(out / "sweep.json", "w") as fh:
        json.dump(result, fh, indent=1, default=str)
    return result


def run_sweep(
    system: Any,
    grid: SweepGrid,
    out: str | os.PathLike[str],
    *,
    workers: int | None = None,
    progress: bool = True,
    plots: bool = True,
    log: Callable[[str], None] | None = None,
) -> dict[str, Any]:
    """Run ``grid`` on ``system`` on the current backend and write ``out`` (module
    docstring). Returns what ``sweep.json`` holds. On Ctrl-C the rows done so far are
    written, then KeyboardInterrupt is raised again."""
    from tqdm import tqdm

    from bioavoid.evaluation.backends import JobFailure, current_backend, run_jobs

    jobs = plan_sweep(system, grid)
    metric = grid.metric or system.headline
    if metric is None:
        raise ConfigError("metric", f"{system.name} names no headline metric; set one",
                          grid.source)  # fmt: skip
    if workers is not None and (isinstance(workers, bool) or workers < 1):
        raise ValueError(f"workers: must be >= 1, got {workers}")
    names = list(grid.grid)
    reserved = {"job", "seed", "index", "status", "error", *names}
    outdir = Path(out)
    outdir.mkdir(parents=True, exist_ok=True)
    backend, address = current_backend()
    n_workers = max(1, min(workers or os.cpu_count() or 1, len(jobs)))
    header = {
        "system": system.name, "backend": backend, "address": address,
        "workers": n_workers, "grid": {"seeds": list(grid.seeds), "trials": grid.trials,
        "set": dict(grid.fixed), "grid": {k: list(v) for k, v in grid.grid.items()}},
        "jobs": len(jobs),
    }  # fmt: skip
    rows: list[dict[str, Any]] = []
    failures: list[dict[str, Any]] = []
    interrupted = False
    t0 = time.perf_counter()
    bar = tqdm(total=len(jobs), desc=f"sweep {system.name}", unit="job", disable=not progress)
    say = log or bar.write
    outcomes = run_jobs(run_sweep_job, jobs, n_workers,
                        warn=lambda m: bar.write(f"bioavoid sweep: {m}"))  # fmt: skip
    try:
        for index, outcome in outcomes:
            job = jobs[index]
            row: dict[str, Any] = {"job": index, **dict(job.point), "seed": job.seed,
                                   "index": job.index}  # fmt: skip
            if isinstance(outcome, JobFailure):
                row.update(status="failed", error=str(outcome))
                failures.append({"job": index, "point": dict(job.point), "seed": job.seed,
                                 "index": job.index, "error": outcome.error,
                                 "message": outcome.message,
                                 "traceback": outcome.traceback})  # fmt: skip
                say(f"bioavoid sweep: job {index} ({_describe(job)}) failed: {outcome}")
            else:
                clash = sorted(reserved & set(outcome))
                if clash:
                    raise ValueError(f"metric {clash[0]!r} of {job.entry} is also a column "
                                     "of the table (a field or job, seed, index, status, "
                                     "error)")  # fmt: skip
                if metric not in outcome:
                    raise ConfigError("metric", f"{metric!r} is not a metric of "
                                      f"{system.name} (its metrics: {', '.join(outcome)})",
                                      grid.source)  # fmt: skip
                row.update(status="ok", error=None, metrics=list(outcome), **outcome)
            rows.append(row)
            bar.update()
    except KeyboardInterrupt:
        interrupted = True
    finally:
        getattr(outcomes, "close", lambda: None)()  # stop the workers' remaining jobs
        bar.close()
        header.update(interrupted=interrupted, wall_s=round(time.perf_counter() - t0, 3))
        result = _write(outdir, header, rows, failures, names, metric, system.name, plots)
    if interrupted:
        raise KeyboardInterrupt
    return result


def _describe(job: SweepJob) -> str:
    point = ", ".join(f"{k}={v!r}" for k, v in job.point)
    return f"{point + ', ' if point else ''}seed {job.seed}, trial {job.index}"
