"""README.md's car loop (the shipped policy on both engines, then REINFORCE "in a loop
of your own") runs as written."""

from __future__ import annotations

import contextlib
import io
import re
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("mujoco")

README = Path(__file__).resolve().parents[3] / "README.md"


def _loop_block() -> str:
    text = README.read_text(encoding="utf-8")
    marker = text.index("## The Ackermann car")
    block = re.search(r"```python\n(.*?)```", text[marker:], re.S)
    assert block is not None, "README: the car loop's code block is missing"
    return block.group(1)


def test_readme_car_loop_runs_the_shipped_policy_on_both_engines_and_trains():
    namespace: dict[str, object] = {}
    with contextlib.redirect_stdout(io.StringIO()) as printed:
        exec(compile(_loop_block(), str(README), "exec"), namespace)
    lines = printed.getvalue().split("\n")[:2]
    kinematic, mujoco = (line.split() for line in lines)
    assert kinematic[0] == "kinematic" and mujoco[0] == "mujoco"
    # One scenario, one policy: the same episode on both engines.
    assert kinematic[1:] == mujoco[1:] and kinematic[1].startswith("static-")
    assert kinematic[2] in ("goal", "collision", "timeout")
    from bioavoid import Lstm

    fresh = Lstm(23, 36, 2, head_activation="softmax", seed=0).parameters()
    trained = namespace["lstm"].parameters()  # type: ignore[attr-defined]
    assert not np.array_equal(trained, fresh)  # three Adam steps moved it
