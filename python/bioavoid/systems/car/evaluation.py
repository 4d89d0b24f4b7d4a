"""Seed 003's outcomes counted over seeded random starts: goal, collision, timeout,
and circling (the report's "local minima", spec 003 §6), with Wilson intervals.

Circling (the issue's definition): over the last :data:`CIRCLING_STEPS` steps of an
episode the heading turned by more than 2π in one sense (the unwrapped heading's net
change) while the car moved less than :data:`CIRCLING_DISTANCE_M` from where it was.
A circling episode is also counted by its outcome (a timeout, mostly).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import numpy.typing as npt

from bioavoid.evaluation.stats import wilson_interval
from bioavoid.systems.car.scenario import CONDITIONS, random_scenario

__all__ = [
    "CIRCLING_DISTANCE_M",
    "CIRCLING_STEPS",
    "EVALUATION_SEED0",
    "VALIDATION_SEED0",
    "OUTCOMES",
    "count_outcomes",
    "evaluate_policy",
    "is_circling",
]

CIRCLING_STEPS = 100
CIRCLING_DISTANCE_M = 20.0
OUTCOMES = ("goal", "collision", "timeout")
#: Offset of the evaluation's scenario seeds: above any the training draws
#: (``seed · 1 000 003 + episode``), so that no evaluation scenario was trained on.
EVALUATION_SEED0 = 2**40
#: Offset of the scenario seeds of the validation checks that pick a policy while it
#: trains (``ReinforceConfig.validate_every``): apart from training and evaluation.
VALIDATION_SEED0 = 2**39


def is_circling(path: npt.ArrayLike) -> bool:
    """Whether a path of poses (x, y, θ a row, θ in [0, 2π) as the env reports it)
    ends circling (module docstring); False for a path shorter than the window."""
    p = np.asarray(path, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != 3:
        raise ValueError(f"path: expected (T, 3) poses, got shape {p.shape}")
    if len(p) <= CIRCLING_STEPS:
        return False
    last = p[-(CIRCLING_STEPS + 1) :]
    turned = abs(float(np.unwrap(last[:, 2])[-1] - last[0, 2]))
    moved = math.hypot(last[-1, 0] - last[0, 0], last[-1, 1] - last[0, 1])
    return turned > 2.0 * math.pi and moved < CIRCLING_DISTANCE_M


def count_outcomes(infos: list[dict[str, Any]]) -> dict[str, Any]:
    """``n``, the count of each outcome and of circling episodes, and the goal
    share's 95 % Wilson interval, from episodes' last infos (with ``path``)."""
    n = len(infos)
    out: dict[str, Any] = {"n": n}
    for o in OUTCOMES:
        out[o] = sum(i["outcome"] == o for i in infos)
    out["circling"] = sum(is_circling(i["path"]) for i in infos)
    lo, hi = wilson_interval(out["goal"], n) if n else (math.nan, math.nan)
    out["goal_share"] = out["goal"] / n if n else math.nan
    out["goal_ci95"] = [lo, hi]
    return out


def evaluate_policy(
    lstm: Any,
    condition: str,
    *,
    n: int = 100,
    seed: int = 0,
    engine: str = "kinematic",
    env_kwargs: dict[str, Any] | None = None,
    batch: int = 50,
    seed0: int = EVALUATION_SEED0,
) -> tuple[dict[str, Any], list[dict[str, Any]]]:
    """The greedy policy (steering P(L) − P(R)) on ``n`` seeded random scenarios of
    ``condition`` (scenario seeds ``seed0`` + 1000·seed + k), on ``engine``
    (``"kinematic"`` or ``"mujoco"``); the counts of :func:`count_outcomes` and the
    episodes' last infos."""
    from bioavoid.systems.car.env import CarEnv
    from bioavoid.systems.car.reinforce import batched_rollout

    if condition not in CONDITIONS:
        raise ValueError(f"condition: expected one of {CONDITIONS}, got {condition!r}")
    if engine not in ("kinematic", "mujoco"):
        raise ValueError(f"engine: expected 'kinematic' or 'mujoco', got {engine!r}")
    cls: Any = CarEnv
    if engine == "mujoco":
        from bioavoid.systems.car.mujoco_env import CarMujocoEnv

        cls = CarMujocoEnv
    kwargs = dict(env_kwargs or {})
    infos: list[dict[str, Any]] = []
    for start in range(0, n, batch):
        envs = [
            cls(scenario=random_scenario(condition, seed0 + 1000 * seed + k), **kwargs)
            for k in range(start, min(n, start + batch))
        ]
        *_, got = batched_rollout(envs, lstm, None, np.ones(lstm.input_size))
        infos.extend(got)
        for env in envs:
            env.close()
    return count_outcomes(infos), infos
