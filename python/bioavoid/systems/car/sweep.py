"""``bioavoid sweep car``: one random start of seed 003's evaluation (the greedy LSTM
policy steering the Ackermann car by LIDAR to the goal, §3–4) as a sweep job.

:class:`SweepConfig` picks the policy (a shipped bioavoid policy by its training
seed, one of the authors' two, or a policy file of ``bioavoid train car``), the
condition, the engine and the time limit. Trial ``index`` of experiment ``seed`` is
random start ``index`` of ``bioavoid run car --seed SEED`` (scenario seed
``2⁴⁰ + 1000·seed + index``), driven alone rather than in a batch of 50.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from bioavoid.config import option
from bioavoid.errors import ConfigError

__all__ = ["POLICIES", "SweepConfig", "trial"]

#: The policies a sweep job can run: bioavoid's recipe (the shipped policy of
#: ``policy_seed``, or ``policy_file``) and the authors' two weight files.
POLICIES = ("bioavoid", "authors_static_starting", "authors_dynamic_obs")
_CONDITIONS = ("open", "static", "moving")


@dataclass(frozen=True)
class SweepConfig:
    """One evaluation episode: the policy, the condition, the engine, the time limit."""

    policy: str = option("bioavoid", "the policy", choices=POLICIES)
    policy_seed: int = option(0, "the shipped bioavoid policy's training seed (0-2)")
    policy_file: str | None = option(
        None, "a policy .npz of bioavoid train car (bioavoid's recipe) instead of a shipped one"
    )
    condition: str = option("static", "the obstacles", choices=_CONDITIONS)
    engine: str = option("kinematic", "the simulator", choices=("kinematic", "mujoco"))
    time_limit: int = option(400, "steps before the episode times out", metavar="N")

    def __post_init__(self) -> None:
        if self.time_limit < 1:
            raise ConfigError("time_limit", f"must be >= 1, got {self.time_limit}")
        if self.policy != "bioavoid" and self.policy_file is not None:
            raise ConfigError("policy_file", "only with policy bioavoid")
        if self.policy != "bioavoid" and self.engine != "kinematic":
            raise ConfigError("engine", "the authors' policies run on the kinematic engine")


def _policy(config: SweepConfig) -> tuple[Any, dict[str, Any]]:
    """The policy's LSTM (softmax head) and its recipe's env settings."""
    from bioavoid._lstm import Lstm
    from bioavoid.systems.car.policy import authors_policy, shipped_policy
    from bioavoid.systems.car.runner import RECIPE_ENV

    if config.policy == "bioavoid":
        lstm = (Lstm.load(config.policy_file) if config.policy_file is not None
                else shipped_policy("bioavoid", config.policy_seed))  # fmt: skip
        recipe = "bioavoid"
    else:
        lstm, recipe = authors_policy(config.policy.removeprefix("authors_")), "authors"
    state = {k: v for k, v in lstm.state_dict().items()}
    return Lstm.from_state_dict(state, "softmax"), RECIPE_ENV[recipe]


def trial(config: SweepConfig, *, seed: int, index: int) -> dict[str, Any]:
    """Random start ``index`` of experiment ``seed`` (module docstring). Returns the
    scalar metrics: ``goal`` (1/0, the headline), ``outcome``, ``steps``,
    ``circling`` and ``contacts``."""
    from bioavoid.systems.car.evaluation import EVALUATION_SEED0, evaluate_policy, is_circling

    if seed < 0 or index < 0:
        raise ValueError(f"seed, index: must be >= 0, got {seed}, {index}")
    lstm, env = _policy(config)
    _, infos = evaluate_policy(lstm, config.condition, n=1, seed=seed, engine=config.engine,
                               env_kwargs={**env, "time_limit": config.time_limit},
                               seed0=EVALUATION_SEED0 + index)  # fmt: skip
    info = infos[0]
    return {
        "goal": int(info["outcome"] == "goal"),
        "outcome": info["outcome"],
        "steps": int(info["step"]),
        "circling": int(is_circling(info["path"])),
        "contacts": int(info.get("contacts", 0)),
    }
