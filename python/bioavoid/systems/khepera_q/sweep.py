"""``bioavoid sweep khepera-q``: one learning run of seed 002's online neural
Q-learning (§IV, eqs. (3)–(5)) and a greedy run of the network it learnt, as a sweep
job: RL runs over random seeds and learning parameters.

:class:`SweepConfig` holds the training recipe's fields
(:class:`~bioavoid.systems.khepera_q.train.TrainConfig`, its defaults and checks)
for one ``controller``, and the greedy run's ``eval_steps``. Trial ``index`` of
experiment ``seed`` learns from random initialisation ``1000·seed + index`` (seed 0's
trials 0…4 are the shipped recipe's five seeds), then runs ``eval_steps`` greedy
steps with the noise seed ``bioavoid run khepera-q`` gives that network.
"""

from __future__ import annotations

import dataclasses
from typing import Any

from bioavoid.config import option, subconfig
from bioavoid.systems.khepera_q.train import CONTROLLER_NAMES, TrainConfig

__all__ = ["SweepConfig", "trial"]

#: The recipe's fields a sweep job does not take (it learns one controller, one seed).
_NOT_SWEPT = ("controllers", "seeds")


def train_config(config: Any) -> TrainConfig:
    """The training recipe of a sweep job (its checks raise ConfigError)."""
    values = {f.name: getattr(config, f.name) for f in dataclasses.fields(TrainConfig)
              if f.name not in _NOT_SWEPT}  # fmt: skip
    return TrainConfig(**values, controllers=(config.controller,), seeds=1)


def _check(self: Any) -> None:
    from bioavoid.errors import ConfigError

    train_config(self)
    if self.eval_steps < 1:
        raise ConfigError("eval_steps", f"must be ≥ 1, got {self.eval_steps}")


SweepConfig = subconfig(
    "SweepConfig", TrainConfig, lambda name: name not in _NOT_SWEPT, module=__name__,
    doc="One learning run: a controller, the training recipe's fields and the greedy "
        "run's length.",
    check=_check,
    before=[("controller", str, option("A", "the controller to learn",
                                       choices=CONTROLLER_NAMES))],
    after=[("eval_steps", int, option(3000, "greedy steps of the run after learning",
                                      metavar="N"))],
)  # fmt: skip


def trial(config: Any, *, seed: int, index: int) -> dict[str, Any]:
    """Learn from initialisation ``1000·seed + index``, then run greedily (module
    docstring). Returns the scalar metrics: ``learned`` (1/0, the headline: a check
    passed), ``steps_to_learn``, ``steps_run``, ``learn_collisions``, and of the greedy
    run ``collisions``, ``forward_share``, ``distance_m`` and ``band_fraction``."""
    from bioavoid.systems.khepera_q.learning import evaluate, learn
    from bioavoid.systems.khepera_q.train import learn_config

    if seed < 0 or index < 0:
        raise ValueError(f"seed, index: must be >= 0, got {seed}, {index}")
    recipe = train_config(config)
    learning_seed = 1000 * seed + index
    result = learn(learn_config(recipe, config.controller, learning_seed))
    ev = evaluate(result.network, config.controller, maze_seed=recipe.maze_seed,
                  steps=config.eval_steps, seed=learning_seed)  # fmt: skip
    return {
        "learned": int(result.steps_to_learn is not None),
        "steps_to_learn": result.steps_to_learn,
        "steps_run": int(result.steps_run),
        "learn_collisions": int(sum(result.collisions)),
        "collisions": int(ev["collisions"]),
        "forward_share": ev["action_share"]["forward"],
        "distance_m": ev["distance_m"],
        "band_fraction": ev["band_fraction"],
    }
