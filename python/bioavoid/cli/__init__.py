"""The ``bioavoid`` command line. Each command group lives in ``bioavoid.cli.<name>``
and adds itself through ``register(subparsers)``; this module only collects them."""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

from bioavoid import __version__
from bioavoid.cli.options import CliError

__all__ = ["CliError", "build_parser", "main"]

#: Modules under bioavoid.cli that add subcommands (one per command group).
COMMAND_MODULES = ["systems", "run", "train", "sweep", "lgmd", "gait", "gecko", "pool"]


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="bioavoid",
        description="Bio-inspired visual obstacle avoidance: LGMD, CPGs, LSTM controllers.",
    )
    parser.add_argument("--version", action="version", version=f"bioavoid {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    for name in COMMAND_MODULES:
        importlib.import_module(f"bioavoid.cli.{name}").register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args_list = list(sys.argv[1:] if argv is None else argv)
    # `lgmd stimuli` shares its first word with `lgmd VIDEO`; route it to its parser.
    if args_list[:2] == ["lgmd", "stimuli"]:
        args_list = ["lgmd-stimuli", *args_list[2:]]
    parser = build_parser()
    args = parser.parse_args(args_list)
    try:
        return int(args.func(args) or 0)
    except CliError as exc:
        print(f"bioavoid: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    raise SystemExit(main())
