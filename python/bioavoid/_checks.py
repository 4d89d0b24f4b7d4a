"""Argument checks shared by the pure-Python modules (messages start with the
argument's name, as the Rust core's do)."""

from __future__ import annotations

from typing import Any

import numpy as np


def integer(name: str, value: Any, minimum: int | None = None) -> int:
    """``value`` as an int: Python and NumPy integers pass; anything else (a float
    such as 4.5, a bool, a string) raises TypeError naming ``name``, and a value
    below ``minimum`` ValueError. Nothing is truncated."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"{name}: expected an integer, got {value!r}")
    if minimum is not None and value < minimum:
        raise ValueError(f"{name}: must be >= {minimum}, got {value}")
    return int(value)
