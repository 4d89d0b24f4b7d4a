"""Seed 003: an Ackermann car reading a LIDAR scan and its goal's distance and
bearing, steered by an LSTM policy trained by REINFORCE, among static and moving
obstacles.

- :mod:`~bioavoid.systems.car.env`: :class:`CarEnv`, the kinematic engine (eq. (1),
  the exact ray-cast LIDAR of :class:`bioavoid.CarSim`), and ``make_car_env``, the
  entry point of ``bioavoid/CarArena-v0`` (``engine="kinematic"`` or ``"mujoco"``);
- :mod:`~bioavoid.systems.car.mujoco_env`: :class:`CarMujocoEnv`, the same car as a
  MuJoCo model (:mod:`~bioavoid.systems.car.model`) with rangefinders;
- :mod:`~bioavoid.systems.car.scenario`: the authors' scenario files and seeded
  scenarios of the report's three conditions;
- :mod:`~bioavoid.systems.car.policy`: the LSTM policy and the authors' weights;
- :mod:`~bioavoid.systems.car.reinforce`: REINFORCE on the Rust BPTT;
- :mod:`~bioavoid.systems.car.evaluation`: outcome counts over random starts;
- :mod:`~bioavoid.systems.car.train`, :mod:`~bioavoid.systems.car.runner`,
  :mod:`~bioavoid.systems.car.protocol`: ``bioavoid train car`` and ``bioavoid run
  car`` (the shipped policies in ``weights/``, their recipes in ``recipes/``).

The system's registry entry (``SYSTEM``, in :mod:`~bioavoid.systems.car.system`) is
declared on import; the names below are loaded on first use, so that ``import
bioavoid`` (which imports every system package) does not load MuJoCo.
"""

from __future__ import annotations

import importlib
from typing import Any

from bioavoid.systems.car.protocol import RunConfig
from bioavoid.systems.car.system import SYSTEM
from bioavoid.systems.car.train import TrainConfig

__all__ = ["SYSTEM", "CarEnv", "CarMujocoEnv", "RunConfig", "TrainConfig", "make_car_env"]

_LAZY = {
    "CarEnv": "bioavoid.systems.car.env",
    "make_car_env": "bioavoid.systems.car.env",
    "CarMujocoEnv": "bioavoid.systems.car.mujoco_env",
}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
