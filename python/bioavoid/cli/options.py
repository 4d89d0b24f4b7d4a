"""What the ``bioavoid`` subcommands share: the one-line error, and configs built from
defaults, a TOML file and the command line (:mod:`bioavoid.config`)."""

from __future__ import annotations

import argparse
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

from bioavoid.config import load_config, option_name
from bioavoid.errors import ConfigError

__all__ = ["CliError", "add_backend_options", "backend_of", "config_error", "load_system_config"]


class CliError(Exception):
    """An error worth one line on stderr and a non-zero exit, without a traceback."""


def config_error(exc: ConfigError) -> CliError:
    """A :class:`ConfigError` as the command line says it: a field set from a file is
    named as in the file, one set by an option by the option (``--crawl-m``)."""
    if exc.source:
        return CliError(str(exc))
    if exc.field == "config":
        return CliError(f"--config: {exc.reason}")
    names = "/".join(option_name(f) for f in exc.field.split("/"))
    return CliError(f"{names}: {exc.reason}")


def load_system_config(cls: type, table: str, path: str | None) -> Any:
    """``cls`` from the ``[table]`` of the TOML file ``path`` (defaults without one)."""
    try:
        return cls() if path is None else load_config(cls, path, table)
    except ConfigError as exc:
        raise config_error(exc) from None


def positive_workers(args: argparse.Namespace) -> int | None:
    """``--workers`` if it is None or ≥ 1, else CliError."""
    if args.workers is not None and args.workers < 1:
        raise CliError(f"--workers: must be ≥ 1, got {args.workers}")
    workers: int | None = args.workers
    return workers


def add_backend_options(p: argparse.ArgumentParser) -> None:
    """``--backend local|ray`` and ``--address ADDR`` (:mod:`bioavoid.evaluation.backends`)."""
    p.add_argument("--backend", choices=("local", "ray"), default="local",
                   help="where the jobs run: worker processes here (local, the default) or "
                        "a Ray cluster (ray; pip install 'bioavoid[ray]')")  # fmt: skip
    p.add_argument("--address", default=None, metavar="ADDR",
                   help="the Ray cluster's address (default: RAY_ADDRESS, else a Ray "
                        "instance started here); with --backend ray only")  # fmt: skip


@contextmanager
def backend_of(args: argparse.Namespace) -> Iterator[None]:
    """Run the command's jobs on the backend its options chose (CliError if Ray is
    missing or the options do not fit)."""
    from bioavoid.evaluation.backends import use_backend

    backend, address = getattr(args, "backend", "local"), getattr(args, "address", None)
    if address is not None and backend != "ray":
        raise CliError("--address: only with --backend ray")
    try:
        context = use_backend(backend, address)
        context.__enter__()
    except ImportError as exc:
        raise CliError(f"--backend: {exc}".replace("backend: ", "", 1)) from None
    try:
        yield
    except ConnectionError as exc:
        raise CliError(f"--address: {exc}".replace("address: ", "", 1)) from None
    finally:
        context.__exit__(None, None, None)
