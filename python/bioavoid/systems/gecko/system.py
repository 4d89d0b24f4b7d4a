"""The registry's entry of seed 004's system, ``gecko``: declared here so that
importing it loads no MuJoCo (the run is named by an entry point)."""

from __future__ import annotations

from bioavoid.systems.gecko.protocol import CITATION, RunConfig
from bioavoid.systems.gecko.train import TrainConfig
from bioavoid.systems.registry import EnvSpec, Paper, System, register

__all__ = ["SYSTEM"]

SYSTEM = register(
    System(
        name="gecko",
        summary="11-oscillator Hopf CPG crawling a 17-DOF gecko robot, open loop and calibrated",
        robot="gecko robot, 4 legs × 3 joints + 5-joint spine, 650 × 320 × 52 mm, 620 g",
        paper=Paper(
            citation=CITATION,
            reference="Xiang, Honarvar Shakibaei Asli & Ji, A Vision–Locomotion Framework "
            "Toward Obstacle Avoidance for a Bio-Inspired Gecko Robot, Electronics 15(4) "
            "882 (2026)",
            seed_file="004_4dd3311530c31939.txt",
        ),
        envs=(
            EnvSpec(
                "bioavoid/Gecko-v0",
                "bioavoid.systems.gecko.env:GeckoEnv",
                # env.MAX_EPISODE_STEPS, kept here so that listing systems loads no MuJoCo.
                max_episode_steps=600,
            ),
        ),
        config=RunConfig,
        run_entry="bioavoid.systems.gecko.protocol:run",
        train_config=TrainConfig,
        train_entry="bioavoid.systems.gecko.train:train",
        sweep_entry="bioavoid.systems.gecko.sweep:trial",
        sweep_config_entry="bioavoid.systems.gecko.sweep:SweepConfig",
        headline="success",
    )
)
