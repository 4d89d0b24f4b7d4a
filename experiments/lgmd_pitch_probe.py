"""Probe: does pitching the forward camera down make the grey LGMD see the obstacles?

Why: the env's forward camera is level, 0.134 m above the floor while walking,
so the upper half of every frame is far background (room walls, shelves, posters, the furniture
ring 2–3 m away). The gait shakes those edges and the robot's turning sweeps them,
whatever their depth (seed 000 §1: the LGMD output "is heavily influenced by a lot
of stimuli from the distinctive edges in a far distance"). A camera pitched down
gives more of the frame to the near floor (plain) and to the near obstacles' bodies,
less to the far clutter. Seed 000 §4 does not state the C920's pitch.

The expert walks training arenas 0–5 exactly as in ``lgmd_blur_probe.py`` (its
walk, read-outs and scores), with the forward camera turned
PITCH degrees down about its horizontal image axis (0: the env as shipped); the
seed's binocular LGMD (cizek2017, 10 % overlap) runs on the frames. Exploratory
(not a test; ≈ 4 min per pitch on 2 cores)::

    MUJOCO_GL=egl python experiments/lgmd_pitch_probe.py [PITCH_DEG ...]

Measured values are in ``sims/README.md`` ("A camera pitched down").
"""

import functools
import multiprocessing as mp
import os
import sys
from pathlib import Path

import mujoco
import numpy as np

PITCHES = [float(p) for p in sys.argv[1:]] or [0.0, 10.0, 20.0, 30.0]
del sys.argv[1:]
sys.path.insert(0, str(Path(__file__).resolve().parent))
import lgmd_blur_probe as blur  # noqa: E402

info = blur.info


def pitch_camera_down(env, pitch_deg: float) -> None:
    """Turn the forward camera ``pitch_deg`` down: a rotation about its own x axis
    (image right), by −pitch so that the viewing axis (−z) tips toward the floor."""
    cam = env.model.camera("forward").id
    turn = np.zeros(4)
    mujoco.mju_axisAngle2Quat(turn, np.array([1.0, 0.0, 0.0]), -np.radians(pitch_deg))
    pitched = np.zeros(4)
    mujoco.mju_mulQuat(pitched, env.model.cam_quat[cam].copy(), turn)
    env.model.cam_quat[cam] = pitched


if __name__ == "__main__":
    os.environ.setdefault("MUJOCO_GL", "egl")
    with mp.get_context("fork").Pool(os.cpu_count() or 1) as pool:
        print(f"plain LGMD, {info.RATE:g} Hz, training arenas {list(info.ARENAS)}; "
              "held-out ridge R^2 (mean over arenas)")  # fmt: skip
        print(
            "pitch  frames front20 front39   side turning      e  side_sign  "
            "sat_turning sat_straight"
        )
        for pitch in PITCHES:
            pitch_it = functools.partial(pitch_camera_down, pitch_deg=pitch)
            runs = pool.starmap(blur.walk, [(a, pitch_it) for a in info.ARENAS])
            us = pool.starmap(blur.lgmd_outputs, [(r[0], r[4], r[5], 0.0) for r in runs])
            s = blur.scores(runs, us)
            print(
                f"{pitch:5.1f}  {sum(len(r[1]) for r in runs):6d}  {s['front20']:+.3f}  "
                f"{s['front39']:+.3f} {s['side']:+.3f}  {s['turning']:+.3f} {s['e']:+.3f}     "
                f"{s['side_sign']:.3f}        {s['sat_turning']:.3f}        "
                f"{s['sat_straight']:.3f}",
                flush=True,
            )
