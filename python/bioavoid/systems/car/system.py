"""The registry's entry of seed 003's system, ``car``: declared here so that importing
it loads no MuJoCo (the run and the training are named by entry points)."""

from __future__ import annotations

from bioavoid.systems.car.protocol import CITATION, RunConfig
from bioavoid.systems.car.train import TrainConfig
from bioavoid.systems.registry import EnvSpec, Paper, System, register

__all__ = ["SYSTEM"]

SYSTEM = register(
    System(
        name="car",
        summary="LSTM policy (23-36-2 softmax) trained by REINFORCE, to a goal among obstacles",
        robot="Ackermann car (bicycle model), 18-beam LIDAR, kinematic and MuJoCo engines",
        paper=Paper(
            citation=CITATION,
            reference="LSTM Based Dynamic Obstacle Avoidance (CS 7649 project report; code "
            "sriharis123/DynamicObstacleAvoidance-RL, MIT)",
            seed_file="003_dff5d9735772e49f.txt",
        ),
        envs=(
            # The env truncates at its own time_limit (its timeout reward is part of it).
            EnvSpec("bioavoid/CarArena-v0", "bioavoid.systems.car.env:make_car_env"),
        ),
        config=RunConfig,
        run_entry="bioavoid.systems.car.protocol:run",
        train_config=TrainConfig,
        train_entry="bioavoid.systems.car.train:train",
        sweep_entry="bioavoid.systems.car.sweep:trial",
        sweep_config_entry="bioavoid.systems.car.sweep:SweepConfig",
        headline="goal",
    )
)
