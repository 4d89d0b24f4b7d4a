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


def add_perception_option(parser: argparse.ArgumentParser, help_tail: str = "") -> None:
    """``--perception`` for ``train hexapod`` and ``run``; the choices are
    :data:`bioavoid.experiments.perception.PERCEPTIONS` (not imported here, so
    ``--help`` does not load MuJoCo), ``help_tail`` ends the help text."""
    parser.add_argument(
        "--perception",
        choices=(
            "grey",
            "grey-derotated",
            "grey-zone",
            "grey-zone-derotated",
            "nearness",
            "parallax",
        ),
        default="grey",
        help="what the LGMD sees: grey = seed 000's camera frames (default); "
        "grey-derotated = the same frames with the camera's rotation removed; grey-zone = "
        "the same frames' rows below the floor's 3 m line only; grey-zone-derotated = "
        "those rows with the camera's rotation removed; nearness = "
        "a depth-derived nearness image with the camera's rotation removed; parallax = "
        "no LGMD, how much and how near motion parallax (grey frames, gyro, odometry) "
        "puts things within 1 m in each camera half" + help_tail,
    )
