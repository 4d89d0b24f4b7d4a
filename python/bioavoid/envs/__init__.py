"""Gymnasium environments over MuJoCo models, one module per robot/task.

``import bioavoid`` registers ``bioavoid/HexapodArena-v0`` (seed 000's hexapod in a
cluttered lab arena, :mod:`bioavoid.envs.hexapod`).
"""

from __future__ import annotations

import os

# Offscreen rendering through EGL unless the user chose a backend: it works headless
# (Mesa's software renderer) and on GPUs, where MuJoCo's default (GLFW) needs a display.
# Set before bioavoid imports mujoco; a user who imported mujoco first keeps theirs.
os.environ.setdefault("MUJOCO_GL", "egl")


def register_envs() -> None:
    import gymnasium

    if "bioavoid/HexapodArena-v0" not in gymnasium.registry:
        gymnasium.register(
            id="bioavoid/HexapodArena-v0",
            entry_point="bioavoid.envs.hexapod:HexapodArenaEnv",
        )
