"""``bioavoid train car``: seed 003's REINFORCE (:mod:`bioavoid.systems.car.reinforce`)
from several seeds, the learning curves, and the policies ``bioavoid run car``
evaluates.

:class:`TrainConfig` is the recipe (a TOML table ``[car]``; ``recipes/authors.toml``
is the authors' code's settings, ``recipes/bioavoid.toml`` bioavoid's own, which made
the shipped policies). :func:`train` runs one job per seed on a process pool and
writes, into ``out`` (or ``weights``):

- ``car_<name>_s<seed>.npz``: the policies (:meth:`bioavoid.Lstm.save` files of the
  23-36-2 softmax LSTM, reading the raw state vector), each with its model card
  (``.md``);
- ``car_<name>_manifest.json``: the recipe, and for each policy its wall time, its
  greedy outcome on the training scenario (``scenario``, the authors' Fig. 4 file
  with their recipe) and its learning curve;
- ``car_<name>_learning_curves.csv`` and ``.png``: return and goal share per
  :data:`CURVE_EPISODES` episodes, each seed and their spread.

This module imports nothing heavy at import time.
"""

from __future__ import annotations

import json
import multiprocessing as mp
import os
import threading
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from bioavoid.config import config_to_mapping, option
from bioavoid.errors import ConfigError

__all__ = [
    "CURVE_EPISODES",
    "TrainConfig",
    "manifest_name",
    "policy_name",
    "reinforce_config",
    "train",
    "train_one",
]

#: Episodes per point of the learning curves.
CURVE_EPISODES = 100
#: The recipes shipped in ``recipes/`` (``<name>.toml``).
RECIPES = ("authors", "bioavoid")


def policy_name(name: str, seed: int) -> str:
    """File name of recipe ``name``'s policy learnt with ``seed``."""
    return f"car_{name}_s{seed}.npz"


def manifest_name(name: str) -> str:
    """File name of recipe ``name``'s manifest."""
    return f"car_{name}_manifest.json"


def _check(name: str, ok: bool, message: str) -> None:
    if not ok:
        raise ConfigError(name, message)


@dataclass(frozen=True)
class TrainConfig:
    """Seed 003's REINFORCE (spec 003 §5) for ``seeds`` seeds (0 … seeds−1): each an
    LSTM policy from its own random initialisation, trained for ``episodes`` episodes
    on ``scenario`` (``update`` per-step or per-episode, the authors') or on seeded
    random scenarios of ``conditions`` (``update = "batch"``); the defaults are the
    authors' code's settings (``recipes/authors.toml``)."""

    name: str = option("authors", "recipe name: the policies' file names", metavar="NAME")
    seeds: int = option(5, "policies to train (seeds 0..N-1)", metavar="N")
    scenario: str = option(
        "ex_static_no_obs_success", "authors' scenario to train on (per-step / per-episode)"
    )
    preset: str = option("authors", "kinematics", choices=("authors", "paper"))
    state: str | None = option(
        None, "state vector (default: the preset's)", choices=("authors", "clean", "steering")
    )
    reward: str = option("heading", "goal term of the reward", choices=("heading", "distance"))
    clearance_m: float | None = option(
        None, "clearance penalty inside this range (m; bioavoid's shaping)"
    )
    episodes: int = option(8000, "episodes per policy", metavar="N")
    time_limit: int = option(250, "steps before the timeout", metavar="N")
    gamma: float = option(0.95, "discount of the returns")
    lr: float = option(1e-5, "Adam learning rate")
    lr_end: float | None = option(None, "learning rate at the end, reached linearly (batch)")
    loss: str = option(
        "log-prob", "per-step loss: -log pi, or the authors' code's (per-step, per-episode)",
        choices=("log-prob", "authors"),
    )  # fmt: skip
    update: str = option("per-step", "update scheme", choices=("per-step", "per-episode", "batch"))
    baseline: bool = option(False, "subtract the episode's mean return (per-step, per-episode)")
    normalize: bool = option(False, "divide by the returns' spread (per-step, per-episode)")
    hidden: int = option(36, "LSTM hidden units", metavar="N")
    conditions: tuple[str, ...] = option(
        (), "random scenarios of these conditions (batch)", choices=("open", "static", "moving"),
        metavar="C",
    )  # fmt: skip
    warmup: int = option(0, "first episodes drawing the first condition only (batch)", metavar="N")
    batch: int = option(1, "episodes per update (batch)", metavar="N")
    validate_every: int = option(
        0, "episodes between greedy validation checks; keep the best (batch; 0: none)",
        metavar="N",
    )  # fmt: skip
    validate_starts: int = option(30, "validation starts a condition", metavar="N")
    input_scale: tuple[float, ...] = option(
        (), "23 factors of the state vector before the network (batch)", metavar="X", cli=False
    )
    exploration: str = option(
        "class", "how a training step explores (batch)", choices=("class", "gaussian")
    )
    sigma: float = option(0.3, "spread of the Gaussian exploration")
    entropy: float = option(0.0, "weight of the entropy bonus (batch)")
    advantage: str = option(
        "normalized", "advantages: returns less their mean, or less a linear value baseline "
        "(batch)", choices=("normalized", "linear"),
    )  # fmt: skip
    check_steps: int = option(
        1000, "steps of the greedy check on the training scenario", metavar="N"
    )

    def __post_init__(self) -> None:
        _check("name", self.name.isidentifier(), f"expected a plain word, got {self.name!r}")
        _check("seeds", 1 <= self.seeds <= 100, f"must be in 1..100, got {self.seeds}")
        _check("check_steps", self.check_steps >= 1, f"must be >= 1, got {self.check_steps}")
        try:
            reinforce_config(self, 0)
        except ValueError as exc:
            field, _, reason = str(exc).partition(": ")
            raise ConfigError(field, reason) from None


def reinforce_config(config: TrainConfig, seed: int) -> Any:
    """The :class:`~bioavoid.systems.car.reinforce.ReinforceConfig` of seed ``seed``."""
    from bioavoid.systems.car.reinforce import ReinforceConfig

    m = config_to_mapping(config)
    for k in ("name", "seeds", "check_steps"):
        m.pop(k)
    for k in ("conditions", "input_scale"):
        m[k] = tuple(m.get(k, ()))
    return ReinforceConfig(seed=seed, **m)


def _curve(history: list[dict[str, Any]]) -> list[list[float]]:
    """Per block of :data:`CURVE_EPISODES` episodes: [first episode, mean return,
    goal share]."""
    out = []
    for start in range(0, len(history), CURVE_EPISODES):
        block = history[start : start + CURVE_EPISODES]
        ret = sum(r["return"] for r in block) / len(block)
        goal = sum(r["outcome"] == "goal" for r in block) / len(block)
        out.append([start, round(ret, 4), round(goal, 4)])
    return out


#: Episodes a pool worker trains between two progress reports.
PROGRESS_EVERY = 100


def train_one(job: tuple[Any, ...], progress: Any = None) -> dict[str, Any]:
    """One (config, seed[, queue]) job: the policy's state_dict, its learning curve
    and its greedy check on the training scenario (a pool worker's function: with a
    queue it puts the episodes done there every :data:`PROGRESS_EVERY`)."""
    from bioavoid.systems.car.env import CarEnv
    from bioavoid.systems.car.reinforce import rollout, train_batched, train_reinforce

    config, seed = job[0], job[1]
    if len(job) > 2 and progress is None:
        queue = job[2]

        def progress(episode: int, record: dict[str, Any]) -> None:
            if (episode + 1) % PROGRESS_EVERY == 0:
                queue.put(PROGRESS_EVERY)

    rc = reinforce_config(config, seed)
    t = time.perf_counter()
    fn = train_batched if rc.update == "batch" else train_reinforce
    lstm, history = fn(rc, progress=progress)
    seconds = time.perf_counter() - t
    env = CarEnv(scenario=config.scenario, preset=config.preset, state=config.state,
                 reward=config.reward, clearance_m=config.clearance_m,
                 time_limit=config.check_steps)  # fmt: skip
    _, _, rewards, info = rollout(env, lstm, None)
    checks = [r["validation"] for r in history if "validation" in r]
    return {
        "seed": seed,
        "state_dict": {k: v.tolist() for k, v in lstm.state_dict().items()},
        "seconds": round(seconds, 2),
        "episodes": len(history),
        # The validation checks (episodes, goals, goals by condition) and the one whose
        # policy this is (None: no checks, the last policy).
        "validation": [[c["episodes"], c["goals"], c["by_condition"]] for c in checks],
        "chosen_episode": checks[-1]["chosen_so_far"] if checks else None,
        "check": {"scenario": config.scenario, "outcome": info["outcome"], "steps": len(rewards)},
        "curve": _curve(history),
    }


def model_card(record: dict[str, Any], config: TrainConfig) -> str:
    """The model card (Markdown) of one policy of the manifest."""
    c = record["check"]
    state = config.state or ("authors" if config.preset == "authors" else "clean")
    return (
        f"# `{record['file']}` — seed 003's car policy, recipe `{config.name}`, seed "
        f"{record['seed']}\n\n"
        "**What it is.** A `bioavoid.Lstm` (23 inputs, 36 hidden, a 2-way softmax head: "
        "P(L), P(R)) run on the last 5 states from the zero state each step; it reads "
        f'the raw state vector `state="{state}"` '
        f"of `bioavoid/CarArena-v0` with preset `{config.preset}` and steers by "
        "P(L) − P(R). Trained by REINFORCE (sriharis2022, seed 003; spec 003 §5) for "
        f"{record['episodes']} episodes in {record['seconds']:.0f} s on one core"
        + (
            f"; it is the policy of the validation check after {record['chosen_episode']} "
            "episodes, the one with the most goals on the validation starts"
            if record.get("chosen_episode") is not None
            else ""
        )
        + ". Greedy "
        f"on `{c['scenario']}` it ends in `{c['outcome']}` after {c['steps']} steps.\n\n"
        f"**Recipe.** `recipes/{config.name}.toml`, seed {record['seed']}; the manifest "
        f"`{manifest_name(config.name)}` holds its learning curve:\n\n"
        "```bash\n"
        f"bioavoid train car --config python/bioavoid/systems/car/recipes/{config.name}.toml "
        f"--seeds {record['seed'] + 1} --out DIR --weights DIR\n"
        "```\n"
    )


def write_curves_csv(records: list[dict[str, Any]], path: Path) -> None:
    """The learning curves, a row per (seed, block): seed, first episode, mean
    return, goal share."""
    lines = ["seed,episode,return,goal_share"]
    for r in records:
        lines += [f"{r['seed']},{e},{ret},{g}" for e, ret, g in r["curve"]]
    path.write_text("\n".join(lines) + "\n")


def train(
    config: TrainConfig,
    out: Path,
    *,
    workers: int | None = None,
    progress: bool = True,
    weights: str | Path | None = None,
) -> dict[str, Any]:
    """Train every seed of ``config``; write the policies, the manifest and the
    learning curves into ``weights`` (a folder; default ``out``), the plot into
    ``out``."""
    import numpy as np
    from tqdm import tqdm

    from bioavoid._lstm import Lstm
    from bioavoid.evaluation.parallel import imap_unordered
    from bioavoid.systems.car.plots import plot_learning_curves

    out = Path(out)
    folder = Path(weights) if weights is not None else out
    out.mkdir(parents=True, exist_ok=True)
    folder.mkdir(parents=True, exist_ok=True)
    n_workers = max(1, min(workers or os.cpu_count() or 1, config.seeds))
    bar = tqdm(total=config.episodes * config.seeds, desc=f"train car {config.name}",
               unit="episode", disable=not progress)  # fmt: skip
    started = time.perf_counter()
    records: list[dict[str, Any]] = []
    results: Iterator[dict[str, Any]]
    reported = {"episodes": 0}
    from bioavoid.evaluation.backends import current_backend
    from bioavoid.evaluation.parallel import runs_here

    pumped = n_workers > 1 and current_backend()[0] == "local"
    if runs_here(n_workers):
        # In this process: the bar moves episode by episode.
        jobs: list[tuple[Any, ...]] = [(config, s) for s in range(config.seeds)]
        results = (train_one(job, lambda e, r: bar.update(1)) for job in jobs)
    elif not pumped:
        # On Ray no queue reaches the driver: the bar moves a seed at a time.
        jobs = [(config, s) for s in range(config.seeds)]

        def each_seed() -> Iterator[dict[str, Any]]:
            for rec in imap_unordered(train_one, jobs, n_workers):
                bar.update(config.episodes)
                reported["episodes"] += config.episodes
                yield rec

        results = each_seed()
    else:
        # Workers report their episodes through a queue; a thread moves the bar.
        manager = mp.get_context("spawn").Manager()
        queue = manager.Queue()
        jobs = [(config, s, queue) for s in range(config.seeds)]
        stop = threading.Event()

        def pump() -> None:
            while not stop.is_set():
                try:
                    n = queue.get(timeout=0.2)
                except Exception:  # queue.Empty, or the manager gone at the end
                    continue
                reported["episodes"] += n
                bar.update(n)

        thread = threading.Thread(target=pump, daemon=True)
        thread.start()
        results = imap_unordered(train_one, jobs, n_workers)
    for rec in results:
        state = {k: np.asarray(v) for k, v in rec.pop("state_dict").items()}
        path = folder / policy_name(config.name, rec["seed"])
        Lstm.from_state_dict(state, "softmax").save(path)
        rec["file"] = path.name
        path.with_suffix(".md").write_text(model_card(rec, config))
        records.append(rec)
    if pumped:
        stop.set()
        thread.join()
        manager.shutdown()
    if n_workers > 1 or not pumped:
        bar.update(config.episodes * config.seeds - reported["episodes"])
    bar.close()
    records.sort(key=lambda r: r["seed"])
    manifest = {
        "recipe": config_to_mapping(config),
        "command": f"bioavoid train car --config recipes/{config.name}.toml --out DIR",
        "wall_s": round(time.perf_counter() - started, 1),
        "curve_fields": ["episode", "return", "goal_share"],
        "policies": records,
    }
    with open(folder / manifest_name(config.name), "w") as fh:
        json.dump(manifest, fh, separators=(",", ":"))
    csv = out / f"car_{config.name}_learning_curves.csv"
    write_curves_csv(records, csv)
    png = out / f"car_{config.name}_learning_curves.png"
    plot_learning_curves(records, png, title=f"car, recipe {config.name}")
    lines = [
        f"seed {r['seed']}: {r['episodes']} episodes in {r['seconds']:.0f} s; greedy on "
        f"{r['check']['scenario']}: {r['check']['outcome']} after {r['check']['steps']} steps"
        for r in records
    ]
    lines.append(
        f"wrote {len(records)} policies and {manifest_name(config.name)} to {folder}, "
        f"{csv.name} and {png.name} to {out}"
    )
    return {"summary": "\n".join(lines), "manifest": str(folder / manifest_name(config.name)),
            "learning_curves": str(png), **manifest}  # fmt: skip
