"""The registry's entry of seed 001's system, ``khepera-lgmd``: declared here so that
importing it loads no MuJoCo (the run is named by its entry point)."""

from __future__ import annotations

from bioavoid.systems.khepera_lgmd.protocol import CITATION, RunConfig
from bioavoid.systems.registry import EnvSpec, Paper, System, register

__all__ = ["SYSTEM"]

SYSTEM = register(
    System(
        name="khepera-lgmd",
        summary="binocular LGMD (3x3) -> proportional wheel control",
        robot="Khepera I, panoramic camera",
        paper=Paper(
            citation=CITATION,
            reference="Yue & Rind, Near Range Path Navigation Using LGMD Visual Neural Networks",
            seed_file="001_1a3bc9cb144378dc.txt",
        ),
        envs=(
            EnvSpec(
                "bioavoid/KheperaLgmd-v0",
                "bioavoid.systems.khepera_lgmd.env:KheperaLgmdEnv",
                # env.MAX_EPISODE_STEPS (64 frames, 8 s at 8 Hz), kept here so that
                # listing systems loads no MuJoCo.
                max_episode_steps=64,
            ),
        ),
        config=RunConfig,
        run_entry="bioavoid.systems.khepera_lgmd.protocol:run",
        sweep_entry="bioavoid.systems.khepera_lgmd.sweep:trial",
        sweep_config_entry="bioavoid.systems.khepera_lgmd.sweep:SweepConfig",
        headline="success",
    )
)
