"""README.md's "shipped controller in a loop of your own" block runs as written."""

from __future__ import annotations

import contextlib
import io
import re
from pathlib import Path

import pytest

pytest.importorskip("mujoco")
pytest.importorskip("gymnasium")

README = Path(__file__).resolve().parents[1] / "README.md"


def _loop_block() -> str:
    text = README.read_text(encoding="utf-8")
    marker = text.index("The shipped controller in a loop of your own")
    block = re.search(r"```python\n(.*?)```", text[marker:], re.S)
    assert block is not None, "README: the loop's code block is missing"
    return block.group(1)


def test_readme_loop_walks_with_the_shipped_nearness_weights() -> None:
    namespace: dict[str, object] = {}
    with contextlib.redirect_stdout(io.StringIO()) as printed:
        exec(compile(_loop_block(), str(README), "exec"), namespace)
    info = namespace["info"]
    assert isinstance(info, dict)
    # 100 frames at 5 Hz: the robot walks (≈ 0.1 m/s) and the loop printed its result.
    assert info["distance_walked"] > 1.0
    distance, collisions = printed.getvalue().split()
    assert float(distance) == pytest.approx(info["distance_walked"])
    assert int(collisions) == info["collisions"]
