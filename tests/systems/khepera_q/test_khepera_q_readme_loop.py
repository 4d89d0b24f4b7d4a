"""README.md's Khepera II loop (a shipped network, then seed 002's online learning "in
a loop of your own") runs as written."""

from __future__ import annotations

import contextlib
import io
import re
from pathlib import Path

import pytest

pytest.importorskip("mujoco")
pytest.importorskip("gymnasium")

README = Path(__file__).resolve().parents[3] / "README.md"


def _loop_block() -> str:
    text = README.read_text(encoding="utf-8")
    marker = text.index("## The MuJoCo Khepera II")
    block = re.search(r"```python\n(.*?)```", text[marker:], re.S)
    assert block is not None, "README: the Khepera II loop's code block is missing"
    return block.group(1)


def test_readme_khepera_q_loop_runs_the_shipped_network_and_learns() -> None:
    namespace: dict[str, object] = {}
    with contextlib.redirect_stdout(io.StringIO()) as printed:
        exec(compile(_loop_block(), str(README), "exec"), namespace)
    info = namespace["info"]
    assert isinstance(info, dict)
    # The shipped network A, seed 0, drives 500 steps without a collision.
    assert info["collisions"] == 0 and info["time"] == pytest.approx(500 * 0.064, abs=0.01)
    assert info["distance"] > 0.5
    distance, collisions = printed.getvalue().split()
    assert float(distance) == pytest.approx(info["distance"]) and int(collisions) == 0
    net = namespace["net"]
    assert net.n_updates == 2000  # type: ignore[attr-defined]
