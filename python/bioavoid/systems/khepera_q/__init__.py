"""Seed 002 (Ganapathy & Lui): a Khepera II that learns obstacle avoidance and wall
following online with a neural Q-function over its IR sensors and its K213 line
camera, and a fuzzy fusion of the two.

- :mod:`~bioavoid.systems.khepera_q.env`: :class:`KheperaQEnv`, the robot in a
  seeded maze, the five actions and the four controllers' rewards;
- :mod:`~bioavoid.systems.khepera_q.mazes`: the mazes (MjSpec, seeded) in their
  three looks;
- :mod:`~bioavoid.systems.khepera_q.robot`: the Khepera II, its IR response and
  camera;
- :mod:`~bioavoid.systems.khepera_q.learning`: the online learning loop (§IV steps
  (i)–(x)) and the greedy evaluation;
- :mod:`~bioavoid.systems.khepera_q.train`, :mod:`~bioavoid.systems.khepera_q.runner`,
  :mod:`~bioavoid.systems.khepera_q.protocol`: ``bioavoid train khepera-q`` and
  ``bioavoid run khepera-q`` (the shipped networks in ``weights/``, their recipe in
  ``recipes/``);
- :mod:`~bioavoid.systems.khepera_q.config`: the seed's and the robot's constants.

The system's registry entry (``SYSTEM``, in :mod:`~bioavoid.systems.khepera_q.system`)
is declared on import; the names below are loaded on first use, so that ``import
bioavoid`` (which imports every system package) does not load MuJoCo.
"""

from __future__ import annotations

import importlib
from typing import Any

from bioavoid.systems.khepera_q.protocol import RunConfig
from bioavoid.systems.khepera_q.system import SYSTEM
from bioavoid.systems.khepera_q.train import TrainConfig

__all__ = ["SYSTEM", "KheperaQEnv", "RunConfig", "TrainConfig", "build_maze", "khepera2_spec"]

_LAZY = {
    "KheperaQEnv": "bioavoid.systems.khepera_q.env",
    "build_maze": "bioavoid.systems.khepera_q.mazes",
    "khepera2_spec": "bioavoid.systems.khepera_q.robot",
}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
