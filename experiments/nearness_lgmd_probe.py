"""Probe: the seed's LGMD on a *nearness* image instead of the grey camera image.

Not seed 000's perception — an extension in the direction of its related work
[11] (nearness from depth) — to see whether the same LGMD equations become an
obstacle detector when what they difference is how near things are rather than
how bright. The forward camera renders depth d (m) and the floor is removed (as a
depth camera's ground-plane fit would), and the frame the LGMD gets is
255 · min(1, NEAR_M / d) with NEAR_M = H.NEARNESS_RANGE_M m (floor pixels 0): near edges jump
by a hundred grey levels, far ones by a few. Everything else is as in
``experiments/reactive_teacher_probe.py``: ``ReactiveGuide`` guides 10 walks on
training arenas, the 2-16-1 LSTM learns its e from the two LGMD outputs, and the
20 trials of ``bioavoid run`` follow. Mode ``direct`` runs eq. (9) on the
nearness LGMD instead of the LSTM; ``info`` prints the read-outs of
``experiments/lgmd_information_probe.py`` on it (the expert guiding). Exploratory::

    MUJOCO_GL=egl python experiments/nearness_lgmd_probe.py lstm|direct|info

Measured values are in ``sims/README.md`` ("What the LGMD outputs encode").
"""

import os
import sys

import numpy as np
from bioavoid.envs import hexapod as H

NEAR_M = H.NEARNESS_RANGE_M
MODE = sys.argv[1] if len(sys.argv) > 1 else "lstm"


def depth_and_geoms(env: H.HexapodArenaEnv) -> tuple[np.ndarray, np.ndarray]:
    """The forward camera's depth (m) and geom id per pixel (−1: nothing)."""
    r = env._renderer
    r.update_scene(env.data, "forward")
    r.enable_depth_rendering()
    depth = r.render().copy()
    r.disable_depth_rendering()
    r.enable_segmentation_rendering()
    geoms = r.render()[..., 0].copy()
    r.disable_segmentation_rendering()
    return depth, geoms


_observe = H.HexapodArenaEnv._observe


def _nearness_observe(self: H.HexapodArenaEnv) -> np.ndarray:
    """The env's own ``camera="nearness"`` frame (NEAR_M is its NEARNESS_RANGE_M),
    whatever camera the env was built with."""
    camera, self.camera = self.camera, "nearness"
    try:
        return _observe(self)
    finally:
        self.camera = camera


def patch() -> None:
    H.HexapodArenaEnv._observe = _nearness_observe  # type: ignore[method-assign]


if __name__ == "__main__":
    os.environ.setdefault("MUJOCO_GL", "egl")
    here = os.path.dirname(os.path.abspath(__file__))
    sys.path.insert(0, here)
    patch()
    if MODE == "info":
        sys.argv = [os.path.join(here, "lgmd_information_probe.py")]
        import runpy

        runpy.run_path(sys.argv[0], run_name="__main__")
        sys.exit(0)
    sys.argv = [os.path.join(here, "reactive_teacher_probe.py"), "lgmd"]
    import reactive_teacher_probe as RT

    RT.MODE = "lgmd"
    if MODE == "direct":
        import multiprocessing as mp

        with mp.get_context("fork").Pool(os.cpu_count() or 1) as pool:
            runs = pool.map(RT.trial, [("direct", "", i) for i in range(20)])
        RT.report("nearness LGMD -> eq. (9)", runs)
        sys.exit(0)
    import runpy

    runpy.run_path(sys.argv[0], run_name="__main__")
