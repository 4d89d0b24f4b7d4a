"""The registry's entry of seed 002's system, ``khepera-q``: declared here so that
importing it loads no MuJoCo (the run and the training are named by entry points)."""

from __future__ import annotations

from bioavoid.systems.khepera_q.protocol import CITATION, RunConfig
from bioavoid.systems.khepera_q.train import TrainConfig
from bioavoid.systems.registry import EnvSpec, Paper, System, register

__all__ = ["SYSTEM"]

SYSTEM = register(
    System(
        name="khepera-q",
        summary="online neural Q-learning (8-16-5 MLP, Boltzmann) on IR, camera, fuzzy fusion",
        robot="Khepera II, 8 IR sensors, K213 line camera",
        paper=Paper(
            citation=CITATION,
            reference="Ganapathy & Lui, Application of Neural Q-Learning Controllers on "
            "the Khepera II via Webots Software",
            seed_file="002_e2192ce3cdf6498c.txt",
        ),
        envs=(
            EnvSpec(
                "bioavoid/KheperaQ-v0",
                "bioavoid.systems.khepera_q.env:KheperaQEnv",
                # env.MAX_EPISODE_STEPS, kept here so that listing systems loads no MuJoCo.
                max_episode_steps=3000,
            ),
        ),
        config=RunConfig,
        run_entry="bioavoid.systems.khepera_q.protocol:run",
        train_config=TrainConfig,
        train_entry="bioavoid.systems.khepera_q.train:train",
        sweep_entry="bioavoid.systems.khepera_q.sweep:trial",
        sweep_config_entry="bioavoid.systems.khepera_q.sweep:SweepConfig",
        headline="learned",
    )
)
