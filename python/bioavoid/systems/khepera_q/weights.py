"""Where the shipped seed 002 Q-networks and their recipe live (``bioavoid train
khepera-q --config recipes/shipped.toml`` writes them; ``bioavoid run khepera-q``
reads them without learning)."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from bioavoid.config import load_config
from bioavoid.systems.khepera_q.train import TrainConfig

__all__ = ["RECIPE", "shipped_folder", "shipped_recipe"]

#: The recipe the shipped networks were learnt with.
RECIPE = "shipped.toml"


def _package_dir(*parts: str) -> Path:
    root = resources.files("bioavoid") / "systems" / "khepera_q"
    return Path(str(root)).joinpath(*parts)


def shipped_folder() -> Path:
    """The folder of the shipped networks and their manifest (inside the package)."""
    return _package_dir("weights")


def shipped_recipe() -> TrainConfig:
    """The recipe of the shipped networks (``recipes/shipped.toml``)."""
    return load_config(TrainConfig, _package_dir("recipes", RECIPE), "khepera-q")
