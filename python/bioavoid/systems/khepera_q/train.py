"""``bioavoid train khepera-q``: seed 002's online learning (§IV steps (i)–(x)) of
each controller from several random initialisations, the learning curves, and the
Q-networks that ``bioavoid run khepera-q`` evaluates.

:class:`TrainConfig` is the recipe (a TOML table ``[khepera-q]``;
``recipes/shipped.toml`` made the shipped networks); :func:`train` runs one job per
(controller, seed) on a process pool and writes, into ``out`` (or ``weights``):

- ``khepera_q_<controller>_s<seed>.npz``: the networks (:class:`bioavoid.QNetwork`
  files, 229 parameters for 8-16-5, 453 for 8-32-5), each with its model card
  (``.md``);
- ``khepera_q_manifest.json``: for each network the steps it took to learn (None:
  the budget ran out first), its checks and the collisions met while learning, and
  the recipe;
- ``learning_curves.png``: collisions per ``check_every`` learning steps, by seed.

This module imports nothing heavy at import time.
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from bioavoid.config import config_to_mapping, option
from bioavoid.errors import ConfigError

__all__ = [
    "CHECK_FIELDS",
    "CONTROLLER_NAMES",
    "MANIFEST",
    "TrainConfig",
    "learn_config",
    "model_card",
    "network_name",
    "train",
    "train_one",
]

#: The controllers (``learning.CONTROLLERS``), named here so that the CLI loads no MuJoCo.
CONTROLLER_NAMES = ("A", "B", "C", "C64", "D")
#: The manifest's file name, beside the networks.
MANIFEST = "khepera_q_manifest.json"
#: What a row of a network's ``checks`` in the manifest holds.
CHECK_FIELDS = ("step", "steps", "collisions", "forward_share", "band_fraction", "distance_m")


def network_name(controller: str, seed: int) -> str:
    """File name of the network of ``controller`` learnt with ``seed``."""
    return f"khepera_q_{controller}_s{seed}.npz"


def _check(name: str, ok: bool, message: str) -> None:
    if not ok:
        raise ConfigError(name, message)


@dataclass(frozen=True)
class TrainConfig:
    """Seed 002's online neural Q-learning for each of ``controllers`` from ``seeds``
    random initialisations (seeds 0 … seeds−1) in maze ``maze_seed``: Boltzmann
    selection at T_{t+1} = T_min + β(T_t − T_min) (eqs. (3)–(5)), γ rising from
    ``gamma0`` towards ``gamma_max`` (time constant ``tau`` steps), one gradient step
    a transition; every ``check_every`` steps a greedy run of ``check_steps`` steps
    from the start, and learning stops at the first with no collision and forward on
    at least ``min_forward_share`` of the steps (for B, wall following: a front
    reading in 250–600 on at least ``min_band_fraction`` and a path of at least
    ``min_distance_m``) (step (x)), or after ``steps``."""

    controllers: tuple[str, ...] = option(
        CONTROLLER_NAMES, "controllers to train", choices=CONTROLLER_NAMES, metavar="C"
    )
    seeds: int = option(5, "random initialisations per controller (seeds 0..N-1)", metavar="N")
    steps: int = option(150_000, "learning steps at most per network", metavar="N")
    maze_seed: int = option(0, "training maze (seed of mazes.maze_layout)")
    t0: float = option(2.0, "initial temperature T_0 (eq. (5))")
    t_min: float = option(0.3, "temperature floor T_min (eq. (5))")
    beta: float = option(0.9999, "temperature decay beta a step (eq. (5))")
    gamma0: float = option(0.1, "discount at the start (§V.E: start low)")
    gamma_max: float = option(0.95, "discount it rises towards")
    tau: float = option(10_000.0, "time constant of the discount's rise (steps)")
    lr: float = option(0.02, "learning rate of the gradient step")
    momentum: float = option(0.0, "momentum (Matlab traingdx's mc)")
    adaptive_lr: bool = option(False, "adapt the learning rate (Matlab traingda)")
    check_every: int = option(2_500, "learning steps between greedy checks", metavar="N")
    check_steps: int = option(3_000, "greedy steps of a check", metavar="N")
    min_forward_share: float = option(0.5, "forward share a passing check needs")
    min_band_fraction: float = option(
        0.6, "controller B: share of steps with a front reading in 250-600 a passing check needs"
    )
    min_distance_m: float = option(1.0, "controller B: path (m) a passing check needs")

    def __post_init__(self) -> None:
        _check("controllers", len(self.controllers) > 0, "must name at least one controller")
        for c in self.controllers:
            _check(
                "controllers",
                c in CONTROLLER_NAMES,
                f"expected each of {CONTROLLER_NAMES}, got {c!r}",
            )
        _check("controllers", len(set(self.controllers)) == len(self.controllers), "repeated")
        for name in ("seeds", "steps", "check_every", "check_steps"):
            v = getattr(self, name)
            _check(name, v >= 1, f"must be ≥ 1, got {v}")
        _check(
            "maze_seed", 0 <= self.maze_seed < 2**31, f"must be in [0, 2**31), got {self.maze_seed}"
        )
        _check("t0", self.t0 > 0, f"must be > 0, got {self.t0}")
        _check("t_min", 0 < self.t_min <= self.t0, f"must be in (0, t0], got {self.t_min}")
        _check("beta", 0 < self.beta <= 1, f"must be in (0, 1], got {self.beta}")
        _check("gamma0", 0 <= self.gamma0 <= 1, f"must be in [0, 1], got {self.gamma0}")
        _check(
            "gamma_max",
            self.gamma0 <= self.gamma_max < 1,
            f"must be in [gamma0, 1), got {self.gamma_max}",
        )
        _check("tau", self.tau > 0, f"must be > 0, got {self.tau}")
        _check("lr", 0 < self.lr <= 1, f"must be in (0, 1], got {self.lr}")
        _check("momentum", 0 <= self.momentum < 1, f"must be in [0, 1), got {self.momentum}")
        for name in ("min_forward_share", "min_band_fraction"):
            v = getattr(self, name)
            _check(name, 0 <= v <= 1, f"must be in [0, 1], got {v}")
        _check(
            "min_distance_m", self.min_distance_m >= 0, f"must be ≥ 0, got {self.min_distance_m}"
        )


def learn_config(config: TrainConfig, controller: str, seed: int, **env_kwargs: Any) -> Any:
    """The :class:`~bioavoid.systems.khepera_q.learning.LearnConfig` of one job."""
    from bioavoid.systems.khepera_q.learning import LearnConfig

    m = config_to_mapping(config)
    for k in ("controllers", "seeds"):
        m.pop(k)
    return LearnConfig(controller=controller, seed=seed, env_kwargs=env_kwargs, **m)


def model_card(record: dict[str, Any], recipe: dict[str, Any]) -> str:
    """The model card (Markdown) of one network of the manifest: what it is, how it
    was learnt and how to regenerate it."""
    from bioavoid.systems.khepera_q.learning import CONTROLLERS

    c = CONTROLLERS[record["controller"]]
    learnt = (
        f"passed its check after {record['steps_to_learn']} learning steps"
        if record["steps_to_learn"] is not None
        else f"did not pass a check within the budget of {record['steps_run']} steps; "
        "this is the network at the end of it"
    )
    inputs = {"ir": "the 8 IR readings / 1023", "segments": "the 8 camera segment means / 255",
              "camera": "the 64 camera pixels / 255",
              "fused": "the 8 fused outputs / 1023"}[c.observation]  # fmt: skip
    n_inputs = 64 if c.observation == "camera" else 8
    return (
        f"# `{record['file']}` — seed 002's controller {record['controller']}, seed "
        f"{record['seed']}\n\n"
        f"**What it is.** A `bioavoid.QNetwork` ({n_inputs} → {c.hidden} tanh → 5 linear: the Q "
        "values of forward, turn left, turn right, rotate left, rotate right) learnt "
        f"online by ganapathy2008 (seed 002) §IV on `bioavoid/KheperaQ-v0` with "
        f"observation `{c.observation}`, reward table `{c.reward}` and the `{c.look}` "
        f"maze {recipe['maze_seed']}. Its inputs: {inputs}. It {learnt} "
        f"({record['seconds']:.0f} s on one core). `bioavoid run khepera-q` evaluates "
        "it greedily.\n\n"
        "**Recipe.** `python/bioavoid/systems/khepera_q/recipes/shipped.toml`, learning "
        f"seed {record['seed']}; the manifest `{MANIFEST}` holds its checks and the "
        "collisions met while learning:\n\n"
        "```bash\n"
        "bioavoid train khepera-q --config python/bioavoid/systems/khepera_q/recipes/"
        "shipped.toml \\\n"
        f"    --controllers {record['controller']} --seeds {record['seed'] + 1} --out DIR "
        "--weights DIR\n"
        "```\n"
    )


def train_one(job: tuple[TrainConfig, str, int, dict[str, Any]]) -> dict[str, Any]:
    """One (config, controller, seed, env kwargs) job: the network's weights and its
    learning record (a process-pool worker's function: the network travels as
    arrays)."""
    from bioavoid.systems.khepera_q.learning import learn

    config, controller, seed, env_kwargs = job
    t = time.perf_counter()
    result = learn(learn_config(config, controller, seed, **env_kwargs))
    return {
        "controller": controller,
        "seed": seed,
        "weights": result.network.weights(),
        "steps_to_learn": result.steps_to_learn,
        "steps_run": result.steps_run,
        "collisions": result.collisions,
        # Each check's headline counts, a row of CHECK_FIELDS (the whole evaluations
        # would make the manifest of 25 networks half a megabyte).
        "checks": [
            [
                c["step"],
                c["steps"],
                c["collisions"],
                c["action_share"]["forward"],
                c["band_fraction"],
                c["distance_m"],
            ]
            for c in result.checks
        ],
        "seconds": round(time.perf_counter() - t, 2),
    }


def train(
    config: TrainConfig,
    out: Path,
    *,
    workers: int | None = None,
    progress: bool = True,
    weights: str | Path | None = None,
) -> dict[str, Any]:
    """Train every (controller, seed) of ``config`` and write the networks, the
    manifest and the learning curves into ``weights`` (a folder; default ``out``)."""
    import os

    from bioavoid import QNetwork
    from bioavoid.evaluation.parallel import imap_unordered
    from bioavoid.systems.khepera_q.learning import CONTROLLERS
    from bioavoid.systems.khepera_q.plots import plot_learning

    out = Path(out)
    folder = Path(weights) if weights is not None else out
    out.mkdir(parents=True, exist_ok=True)
    folder.mkdir(parents=True, exist_ok=True)
    jobs: list[tuple[TrainConfig, str, int, dict[str, Any]]] = [
        (config, c, s, {}) for c in config.controllers for s in range(config.seeds)
    ]
    n_workers = max(1, min(workers or os.cpu_count() or 1, len(jobs)))
    records: list[dict[str, Any]] = []
    bar = _bar(len(jobs), "train khepera-q", progress)
    started = time.perf_counter()
    for rec in imap_unordered(train_one, jobs, n_workers):
        c = CONTROLLERS[rec["controller"]]
        net = QNetwork.from_weights(rec.pop("weights"))
        assert net.n_hidden == c.hidden
        path = folder / network_name(rec["controller"], rec["seed"])
        net.save(path)
        rec["file"] = path.name
        path.with_suffix(".md").write_text(model_card(rec, config_to_mapping(config)))
        records.append(rec)
        bar.update(1)
    bar.close()
    records.sort(key=lambda r: (CONTROLLER_NAMES.index(r["controller"]), r["seed"]))
    manifest = {
        "recipe": config_to_mapping(config),
        "command": "bioavoid train khepera-q --config recipes/shipped.toml --out DIR",
        "wall_s": round(time.perf_counter() - started, 1),
        "check_fields": list(CHECK_FIELDS),
        "networks": records,
    }
    with open(folder / MANIFEST, "w") as fh:
        json.dump(manifest, fh, separators=(",", ":"))
    png = out / "learning_curves.png"
    plot_learning(records, config.check_every, png)
    lines = [
        f"{rec['controller']:>3} seed {rec['seed']}: "
        + (
            f"learnt in {rec['steps_to_learn']} steps"
            if rec["steps_to_learn"] is not None
            else f"not learnt in {rec['steps_run']} steps"
        )
        + f" ({rec['seconds']:.0f} s)"
        for rec in records
    ]
    lines.append(f"wrote {len(records)} networks and {MANIFEST} to {folder}, {png.name} to {out}")
    return {
        "summary": "\n".join(lines),
        "manifest": str(folder / MANIFEST),
        "learning_curves": str(png),
        **manifest,
    }


def _bar(total: int, desc: str, enabled: bool) -> Any:
    from tqdm import tqdm

    return tqdm(total=total, desc=desc, unit="net", disable=not enabled)
