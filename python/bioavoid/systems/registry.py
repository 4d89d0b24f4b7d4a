"""The system registry: each reproduced paper's robot system, declared once.

A system package (``bioavoid.systems.<name>``) declares itself with
:func:`register`; :func:`systems` imports every package under
``bioavoid.systems`` (so a new folder is a new system) and lists them by name.
The declaration is cheap to import: the system's ``run`` and ``train`` are named
by entry points (``"module:function"``) and imported only when called, so listing the
systems or building the CLI does not load MuJoCo.
"""

from __future__ import annotations

import importlib
import pkgutil
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from bioavoid.evaluation.report import Report

__all__ = ["EnvSpec", "Paper", "System", "get", "register", "register_envs", "systems"]


@dataclass(frozen=True)
class Paper:
    """The paper a system reproduces: ``citation`` key (``cizek2017``), the full
    reference, and its seed file under ``shared/seeds``."""

    citation: str
    reference: str
    seed_file: str


@dataclass(frozen=True)
class EnvSpec:
    """A Gymnasium env of a system: its id, entry point (``"module:Class"``) and the
    episode length ``gym.make`` gives it (``TimeLimit``; None: no limit)."""

    id: str
    entry_point: str
    max_episode_steps: int | None = None


@dataclass(frozen=True)
class System:
    """A registered system.

    ``config`` is its run config type (a dataclass of :func:`bioavoid.config.option`
    fields), ``train_config`` its training recipe type (``None``: it does not train);
    ``envs`` its Gymnasium env ids with their entry points; ``run_entry`` and
    ``train_entry`` (``"module:function"``, imported when called) the functions
    ``run(config, out, *, workers, progress, log) -> Report`` and, where it trains,
    ``train(config, out, *, workers, progress, weights) -> dict``; ``sweep_entry``
    (where it has one) the function ``trial(config, *, seed, index) -> dict`` of one
    sweep job (:mod:`bioavoid.evaluation.sweep`) on the config type
    ``sweep_config_entry`` names (``"module:Class"``; default: the run config), whose
    scalar metrics include ``headline``.
    """

    name: str
    summary: str
    robot: str
    paper: Paper
    envs: tuple[EnvSpec, ...]
    config: type
    run_entry: str
    train_config: type | None = None
    train_entry: str | None = None
    sweep_entry: str | None = None
    sweep_config_entry: str | None = None
    headline: str | None = None

    def run(
        self,
        config: Any,
        out: str | Path,
        *,
        workers: int | None = None,
        progress: bool = True,
        log: Callable[[str], None] | None = None,
    ) -> Report:
        """Run the system's reproduction with ``config`` and write it to ``out``."""
        if not isinstance(config, self.config):
            raise TypeError(
                f"config: expected a {self.config.__name__}, got {type(config).__name__}"
            )
        fn = _load(self.run_entry)
        report: Report = fn(config, Path(out), workers=workers, progress=progress, log=log)
        return report

    def train(
        self,
        config: Any,
        out: str | Path,
        *,
        workers: int | None = None,
        progress: bool = True,
        weights: str | Path | None = None,
    ) -> dict[str, Any]:
        """Train the system's controller with the recipe ``config`` into ``out``."""
        if self.train_config is None or self.train_entry is None:
            raise ValueError(f"system: {self.name} has nothing to train")
        if not isinstance(config, self.train_config):
            raise TypeError(
                f"config: expected a {self.train_config.__name__}, got {type(config).__name__}"
            )
        fn = _load(self.train_entry)
        result: dict[str, Any] = fn(
            config, Path(out), workers=workers, progress=progress, weights=weights
        )
        return result

    def sweep_trial(self) -> Callable[..., dict[str, Any]]:
        """The function of one sweep job (ValueError if the system has none)."""
        if self.sweep_entry is None:
            raise ValueError(f"system: {self.name} has no sweep")
        return _load(self.sweep_entry)

    @property
    def sweep_config(self) -> type:
        """The config type of the system's sweep jobs (module docstring)."""
        if self.sweep_config_entry is None:
            return self.config
        cls = _load(self.sweep_config_entry)
        if not isinstance(cls, type):
            raise TypeError(f"sweep_config_entry: {self.sweep_config_entry} is not a class")
        return cls


def _load(entry: str) -> Callable[..., Any]:
    module, _, name = entry.partition(":")
    fn: Callable[..., Any] = getattr(importlib.import_module(module), name)
    return fn


_REGISTRY: dict[str, System] = {}
_DISCOVERED = False


def register(system: System) -> System:
    """Add ``system`` to the registry (ValueError if its name or an env id is taken)."""
    if system.name in _REGISTRY and _REGISTRY[system.name] != system:
        raise ValueError(f"system: {system.name!r} is already registered")
    taken = {e.id for s in _REGISTRY.values() if s.name != system.name for e in s.envs}
    for env in system.envs:
        if env.id in taken:
            raise ValueError(f"system: env id {env.id!r} is already registered")
    _REGISTRY[system.name] = system
    return system


def _discover() -> None:
    global _DISCOVERED
    if _DISCOVERED:
        return
    import bioavoid.systems as package

    for info in pkgutil.iter_modules(package.__path__):
        if info.ispkg:
            importlib.import_module(f"{package.__name__}.{info.name}")
    _DISCOVERED = True


def systems() -> dict[str, System]:
    """Every registered system, in the order of their seed files (the papers' order:
    seed 000 first), then by name."""
    _discover()
    return dict(sorted(_REGISTRY.items(), key=lambda kv: (kv[1].paper.seed_file, kv[0])))


def get(name: str) -> System:
    """The system called ``name``; ValueError listing the known ones otherwise."""
    known = systems()
    if name not in known:
        raise ValueError(f"system: unknown system {name!r} (expected one of {sorted(known)})")
    return known[name]


def register_envs() -> None:
    """Register every system's Gymnasium env ids (idempotent)."""
    import gymnasium

    for system in systems().values():
        for env in system.envs:
            if env.id not in gymnasium.registry:
                gymnasium.register(
                    id=env.id, entry_point=env.entry_point, max_episode_steps=env.max_episode_steps
                )
