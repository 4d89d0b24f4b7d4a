"""Seed 000 (cizek2017): a hexapod walker whose forward camera feeds a binocular LGMD,
an LSTM and a chaotic CPG that turns it away from obstacles.

- :mod:`~bioavoid.systems.hexapod.env`: ``bioavoid/HexapodArena-v0``;
- :mod:`~bioavoid.systems.hexapod.arena`: the seeded lab rooms (MjSpec);
- :mod:`~bioavoid.systems.hexapod.perception`: the binocular eye of each perception;
- :mod:`~bioavoid.systems.hexapod.expert`: the privileged expert and the reactive guide;
- :mod:`~bioavoid.systems.hexapod.trials`, :mod:`~bioavoid.systems.hexapod.runner`,
  :mod:`~bioavoid.systems.hexapod.protocol`: the aimed trials, the crawl, the report;
- :mod:`~bioavoid.systems.hexapod.train`: expert-guided walks and the LSTM fit;
- :mod:`~bioavoid.systems.hexapod.config`: the run config and the training recipe.

The names below are loaded on first use, so that ``import bioavoid`` (and the CLI's
``--help``) does not load MuJoCo.
"""

from __future__ import annotations

import importlib
from typing import Any

from bioavoid.systems.hexapod.config import RunConfig, TrainConfig
from bioavoid.systems.registry import EnvSpec, Paper, System, register

__all__ = [
    "SYSTEM",
    "BinocularEye",
    "HexapodArenaEnv",
    "RunConfig",
    "TrainConfig",
    "shipped_weights",
    "turn_to_steering",
]

SYSTEM = register(
    System(
        name="hexapod",
        summary="binocular LGMD (5x5 inhibition) -> LSTM -> chaotic CPG, turn radius",
        robot="hexapod walker (PhantomX-like), forward camera",
        paper=Paper(
            citation="cizek2017",
            reference="Čížek et al. (2017), Enhancing Neural Based Obstacle Avoidance with "
            "CPG Controlled Hexapod Walking Robot",
            seed_file="000_3e474c1e45993617.txt",
        ),
        envs=(
            EnvSpec(
                "bioavoid/HexapodArena-v0",
                "bioavoid.systems.hexapod.env:HexapodArenaEnv",
                # env.MAX_EPISODE_STEPS, kept here so that listing systems loads no MuJoCo.
                max_episode_steps=600,
            ),
        ),
        config=RunConfig,
        run_entry="bioavoid.systems.hexapod.protocol:run",
        train_config=TrainConfig,
        train_entry="bioavoid.systems.hexapod.train:train",
        sweep_entry="bioavoid.systems.hexapod.sweep:trial",
        sweep_config_entry="bioavoid.systems.hexapod.sweep:SweepConfig",
        headline="success",
    )
)

_LAZY = {
    "BinocularEye": "bioavoid.systems.hexapod.perception",
    "HexapodArenaEnv": "bioavoid.systems.hexapod.env",
    "shipped_weights": "bioavoid.systems.hexapod.weights",
    "turn_to_steering": "bioavoid.systems.hexapod.env",
}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
