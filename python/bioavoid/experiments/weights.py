"""Where the shipped seed 000 LSTM weights live (``bioavoid train hexapod`` writes
them; ``bioavoid run`` reads them without training)."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

__all__ = ["WEIGHTS_NAME", "weights_path"]

WEIGHTS_NAME = "lstm_seed000.npz"


def weights_path(name: str = WEIGHTS_NAME, *, must_exist: bool = True) -> Path:
    """Path of the shipped 2-16-1 LSTM weights (seed 000 §3.3, §4.1) inside the
    installed package: ``bioavoid/sims/hexapod/weights/<name>``.

    Raises ``FileNotFoundError`` naming the path and the command that regenerates
    the file if it is missing (unless ``must_exist=False``).
    """
    if not isinstance(name, str) or not name or "/" in name or "\\" in name:
        raise ValueError(f"name: expected a plain file name, got {name!r}")
    path = Path(str(resources.files("bioavoid") / "sims" / "hexapod" / "weights" / name))
    if must_exist and not path.is_file():
        raise FileNotFoundError(
            f"{path}: shipped LSTM weights not found; regenerate them with "
            "`bioavoid train hexapod` (see sims/hexapod/weights/README.md) or pass --weights"
        )
    return path
