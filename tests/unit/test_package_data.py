"""What the installed package ships: every system's MJCF, weights, recipes and model
cards, and no other Markdown (no lab notebooks in the wheel)."""

from __future__ import annotations

import importlib
from pathlib import Path

import bioavoid
import pytest
from bioavoid.systems import systems

PACKAGE = Path(bioavoid.__file__).resolve().parent
SECTIONS = ("Action Space", "Observation Space", "Info", "Rewards", "Episode End", "Arguments")


def test_markdown_in_the_package_is_model_cards_only():
    found = sorted(PACKAGE.rglob("*.md"))
    for path in found:
        rel = path.relative_to(PACKAGE).parts
        assert rel[0] == "systems" and rel[2] == "weights", path
        assert any(path.with_suffix(ext).is_file() for ext in (".npz", ".onnx")), (
            f"{path}: a card without its weights"
        )


def test_every_system_ships_its_model_and_recipes():
    for name in systems():
        folder = PACKAGE / "systems" / name.replace("-", "_")
        assert list((folder / "assets").glob("*.xml")), name
        for weights in [*(folder / "weights").glob("*.npz"), *(folder / "weights").glob("*.onnx")]:
            assert weights.with_suffix(".md").is_file(), f"{weights}: no model card"
        if systems()[name].train_config is not None:
            assert list((folder / "recipes").glob("*.toml")), name


@pytest.mark.sim
def test_every_env_documents_its_sections():
    for system in systems().values():
        for env in system.envs:
            env_id = env.id
            module, _, cls = env.entry_point.partition(":")
            doc = getattr(importlib.import_module(module), cls).__doc__ or ""
            for section in SECTIONS:
                assert f"## {section}" in doc, (env_id, section)
