"""Calibration: the offline probes' scores for the perceptions that were run closed-loop.

The blur, FFI, pitch and LGMD-model probes (``lgmd_*_probe.py``) decide whether a
change to the grey LGMD is worth a closed-loop run by its scores on the expert's
walks: a side accuracy (sign of u_left − u_right for the side of a hit within
1 m, walked straight) ≥ 0.70 and a held-out front20 ridge R² ≥ 0.15. This probe
scores, on the same walks (the expert on training arenas 0–5, 5 Hz, 13 518
frames), the package's four perceptions as ``bioavoid run`` runs them
(:class:`bioavoid.experiments.perception.BinocularEye`): ``grey`` (closed loop
0/20), ``grey-derotated`` (0–1/20), ``nearness`` (16–19/20) and ``parallax``
(14–17/20). If the rule separates the ones that work from the ones that do not,
it is a fair screen; if it does not, the probes' verdicts need another reading.

The eyes run online during the walk, which they do not steer (the expert does),
so the grey and the nearness walks are the same trajectory (checked: the
expert's e must be identical). Exploratory (not a test; ≈ 10 min on 2 cores)::

    MUJOCO_GL=egl python experiments/probe_calibration.py

Measured values are in ``sims/README.md`` ("A camera pitched down, and the Yue &
Rind (2006) LGMD").
"""

import multiprocessing as mp
import os
import sys
from pathlib import Path

import numpy as np

del sys.argv[1:]
sys.path.insert(0, str(Path(__file__).resolve().parent))
import lgmd_blur_probe as blur  # noqa: E402

info = blur.info
EYES = {"grey": ("grey", "grey-derotated", "parallax"), "nearness": ("nearness",)}


def walk(arena: int, camera: str):
    """The blur probe's expert walk with the env's ``camera``; every eye of
    EYES[camera] steps on each frame. Returns (u per eye, e, scans, angles)."""
    from bioavoid.envs.hexapod import HexapodArenaEnv
    from bioavoid.experiments.expert import Expert
    from bioavoid.experiments.perception import BinocularEye

    env = HexapodArenaEnv(
        family="train", arena_seed=arena, camera_rate=info.RATE, max_episode_steps=10**6,
        camera=camera,
    )  # fmt: skip
    obs, step_info = env.reset(seed=0)
    eyes = {p: BinocularEye(p, fovy_deg=env.camera_fovy_deg) for p in EYES[camera]}
    for eye in eyes.values():
        eye.reset()
    expert = Expert(side_bias=1.0)
    expert.reset()
    scans = info.record_scans(expert)
    us: dict[str, list] = {p: [] for p in eyes}
    e = []
    for _ in range(info.FRAMES):
        for p, eye in eyes.items():
            us[p].append(eye.step(obs, step_info))
        e.append(expert.step(env))
        obs, _, terminated, _, step_info = env.step(np.array([expert.steering(e[-1])], np.float32))
        if terminated:
            break
    env.close()
    u_arrays = {p: np.array(v) for p, v in us.items()}
    return u_arrays, np.array(e), np.array(scans), np.degrees(expert.angles)


if __name__ == "__main__":
    os.environ.setdefault("MUJOCO_GL", "egl")
    with mp.get_context("fork").Pool(os.cpu_count() or 1) as pool:
        walks = {c: pool.starmap(walk, [(a, c) for a in info.ARENAS]) for c in EYES}
    same = all(
        np.array_equal(g[1], n[1]) for g, n in zip(walks["grey"], walks["nearness"], strict=True)
    )
    print(f"{info.RATE:g} Hz, training arenas {list(info.ARENAS)}, "
          f"{sum(len(r[1]) for r in walks['grey'])} frames; grey and nearness walks "
          f"identical: {same}")  # fmt: skip
    print(f"{'perception':15s} front20 front39   side turning      e  side_sign  "
          "sat_turning sat_straight")  # fmt: skip
    for camera, eyes in EYES.items():
        runs = walks[camera]
        for p in eyes:
            s = blur.scores(runs, [r[0][p] for r in runs])
            print(
                f"{p:15s} {s['front20']:+.3f}  {s['front39']:+.3f} {s['side']:+.3f}  "
                f"{s['turning']:+.3f} {s['e']:+.3f}     {s['side_sign']:.3f}        "
                f"{s['sat_turning']:.3f}        {s['sat_straight']:.3f}",
                flush=True,
            )
