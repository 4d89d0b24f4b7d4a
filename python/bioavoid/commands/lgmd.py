"""``bioavoid lgmd``: run a looming detector on a video, or plot the stimulus suite."""

from __future__ import annotations

import argparse


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser("lgmd", help="LGMD looming detector commands")
    p.set_defaults(func=lambda a: p.print_help())
