"""Subcommands of the ``bioavoid`` CLI, one module per command group."""

import argparse


class CliError(Exception):
    """An error worth one line on stderr and a non-zero exit, without a traceback."""


def add_lighting_option(parser: argparse.ArgumentParser) -> None:
    """``--lighting`` for the commands that build arenas (``train hexapod``, ``run``);
    the choices are :data:`bioavoid.envs.arena.LIGHTINGS` (not imported here, so
    ``--help`` does not load MuJoCo)."""
    parser.add_argument(
        "--lighting",
        choices=("headlight", "room"),
        default="headlight",
        help="how the rooms are lit: headlight = mostly by a lamp on the camera "
        "(default, what every shipped result was measured under); room = by room "
        "lamps under the ceiling (bioavoid.envs.arena.build_arena)",
    )
