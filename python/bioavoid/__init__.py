"""bioavoid: bio-inspired visual obstacle avoidance.

Insect looming detectors (LGMD), central pattern generators and small recurrent
controllers with a Rust core, for closed-loop experiments on camera frames.
"""

from bioavoid._core import (
    BinocularLgmd,
    ChaoticCpg,
    DerotatedBinocularLgmd,
    HexapodGait,
    HexapodGaitBatch,
    HexapodKinematics,
    HopfNetwork,
    HopfNetworkBatch,
    Lgmd,
    LgmdBatch,
    LgmdParams,
    Lstm,
)
from bioavoid._core import __version__ as __version__

__all__ = [
    "BinocularLgmd",
    "ChaoticCpg",
    "DerotatedBinocularLgmd",
    "HexapodGait",
    "HexapodGaitBatch",
    "HexapodKinematics",
    "HopfNetwork",
    "HopfNetworkBatch",
    "Lgmd",
    "LgmdBatch",
    "LgmdParams",
    "Lstm",
    "__version__",
]

# Environments are registered by name only; MuJoCo loads when one is made.
from bioavoid.envs import register_envs as _register_envs  # noqa: E402

_register_envs()
