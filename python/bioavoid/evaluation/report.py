"""What a system's ``run`` returns: its headline figures beside the paper's, the full
results (the system's ``results.json``), and the files it wrote."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

__all__ = ["Figure", "Report", "json_default", "mp4_writer"]


@dataclass(frozen=True)
class Figure:
    """One headline figure: what was measured and what the paper reports for it.

    ``measured`` / ``paper`` are the numbers (JSON-ready dictionaries, e.g.
    ``{"successes": 17, "n": 20, "ci95": [0.64, 0.95]}``; the paper's may be a
    sentence where it gives no number, or ``None``); ``measured_text`` /
    ``paper_text`` the same as printed in the table, with 95 % intervals.
    """

    key: str
    label: str
    measured: dict[str, Any]
    measured_text: str
    paper: dict[str, Any] | str | None
    paper_text: str


@dataclass
class Report:
    """A system's run: ``figures`` for the summary table, ``results`` as written to
    ``out/results.json``, ``table`` the system's own detailed table, ``files`` what
    was written (name → path), ``wall_s`` the run's wall time."""

    system: str
    citation: str
    figures: list[Figure]
    results: dict[str, Any]
    table: str
    out: Path
    files: dict[str, str] = field(default_factory=dict)
    wall_s: float = 0.0

    @classmethod
    def from_results(
        cls,
        system: str,
        citation: str,
        figures: list[Figure],
        results: dict[str, Any],
        table: str,
        out: Path,
    ) -> Report:
        """The report of a runner's ``results`` (its ``files`` and
        ``timing["wall_s"]``; a non-finite wall time counts as 0)."""
        wall = results["timing"]["wall_s"]
        return cls(system, citation, figures, results, table, Path(out),
                   files=dict(results["files"]),
                   wall_s=float(wall) if math.isfinite(wall) else 0.0)  # fmt: skip

    def summary(self) -> dict[str, Any]:
        """The system's entry of ``summary.json``."""
        return {
            "paper_citation": self.citation,
            "paper": {f.key: f.paper for f in self.figures},
            "measured": {f.key: f.measured for f in self.figures},
            "wall_s": round(self.wall_s, 1),
            "results": str(self.out / "results.json"),
        }


def json_default(value: Any) -> Any:
    """``json.dump``'s ``default`` for results: NumPy scalars and arrays as Python
    numbers and lists, tuples as lists; anything else is a TypeError."""
    import numpy as np

    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, tuple):
        return list(value)
    raise TypeError(f"not JSON-serialisable: {type(value).__name__}")


def mp4_writer(path: str | Path, fps: float, width: int, height: int) -> Any:
    """An OpenCV ``VideoWriter`` of an mp4v video at ``path`` (BGR frames of ``width``
    × ``height``), or OSError naming the file when OpenCV cannot open one."""
    import cv2

    # cv2's stubs lack VideoWriter_fourcc, which cv2 has.
    fourcc = cv2.VideoWriter_fourcc(*"mp4v")  # type: ignore[attr-defined]
    writer = cv2.VideoWriter(str(path), fourcc, float(fps), (int(width), int(height)))
    if not writer.isOpened():
        raise OSError(f"{path}: cannot open an mp4v video writer")
    return writer
