"""Probe: does blurring the camera frame before the grey LGMD make it depth-selective?

Why: the rendered frame's edges are about 1 px sharp, so |L_f − L_{f−1}| (seed 000
eq. (1)) reaches an edge's full contrast once it moves by a pixel: the excitation
counts the edges that moved, whatever their speed, and a near obstacle's fast
looming edges excite no more than far clutter shaken by the gait. A real camera's
frame, subsampled to 176×144, is blurred (optics, demosaicing, compression).
Where the blur is wider than the displacement, |ΔL| ≈ |∇L| · displacement, so
faster, i.e. nearer, edges excite more.

The expert walks training arenas 0–5 as in ``lgmd_information_probe.py`` (same
targets and read-outs, imported from it), the frames are kept, and the seed's
binocular LGMD (cizek2017, 10 % overlap) is run on them after a Gaussian blur of
σ = BLUR_SIGMAS px (0: none). Per σ: held-out ridge R² of the 16-frame read-out for
each target, the balanced accuracy of sign(u_left − u_right) for the side of a
hit within 1 m on frames walked straight, and the share of LGMD halves saturated
(u > 0.99) while the expert turns and while it walks straight. Exploratory (not
a test; ≈ 4 min on 2 cores)::

    MUJOCO_GL=egl python experiments/lgmd_blur_probe.py [SIGMA ...]

Measured values are in ``sims/README.md`` ("A blurred frame into the grey LGMD").
"""

import multiprocessing as mp
import os
import sys
from pathlib import Path

import cv2
import numpy as np

BLUR_SIGMAS = [float(s) for s in sys.argv[1:]] or [0.0, 1.0, 2.0, 3.0]
#: ``BLUR_DEROTATE=1``: the derotated binocular LGMD (the previous frame registered
#: by the camera's rotation, as ``--perception grey-derotated``) instead of the plain one.
DEROTATE = os.environ.get("BLUR_DEROTATE") == "1"
# The information probe reads its camera rate from argv[1]; keep its default (5 Hz).
del sys.argv[1:]
sys.path.insert(0, str(Path(__file__).resolve().parent))
import lgmd_information_probe as info  # noqa: E402


def walk(
    arena: int, before_reset=None
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, float]:
    """The information probe's expert walk, keeping the frames (and the camera's
    rotations and vertical field) instead of u. ``before_reset(env)``, if given,
    may change the model first (``lgmd_pitch_probe.py`` pitches the camera)."""
    from bioavoid.envs.hexapod import HexapodArenaEnv
    from bioavoid.experiments.expert import Expert

    env = HexapodArenaEnv(
        family="train", arena_seed=arena, camera_rate=info.RATE, max_episode_steps=10**6
    )
    if before_reset is not None:
        before_reset(env)  # reset keeps the model (same arena)
    obs, step_info = env.reset(seed=0)
    expert = Expert(side_bias=1.0)
    expert.reset()
    scans = info.record_scans(expert)
    frames, rotations, e = [], [], []
    for _ in range(info.FRAMES):
        frames.append(obs.copy())
        rotations.append(step_info["camera_rotation"])
        e.append(expert.step(env))
        obs, _, terminated, _, step_info = env.step(np.array([expert.steering(e[-1])], np.float32))
        if terminated:
            break
    env.close()
    return (np.array(frames), np.array(e), np.array(scans), np.degrees(expert.angles),
            np.array(rotations), env.camera_fovy_deg)  # fmt: skip


def lgmd_outputs(
    frames: np.ndarray, rotations: np.ndarray, fovy_deg: float, sigma: float
) -> np.ndarray:
    from bioavoid import BinocularLgmd, DerotatedBinocularLgmd, LgmdParams
    from bioavoid.lgmd import rotation_homography

    params = LgmdParams.cizek2017()
    if DEROTATE:
        lgmd = DerotatedBinocularLgmd(144, 176, params, overlap=0.10)
    else:
        lgmd = BinocularLgmd(144, 176, params, overlap=0.10)
    out = []
    for k, f in enumerate(frames):
        if sigma > 0:
            f = cv2.GaussianBlur(f, (0, 0), sigma, borderType=cv2.BORDER_REFLECT)
        f = np.ascontiguousarray(f)
        if DEROTATE:
            h = None
            if k > 0:
                h = rotation_homography(
                    rotations[k], rotations[k - 1], fovy_deg=fovy_deg, height=144, width=176
                )
            out.append(lgmd.step(f, h))
        else:
            out.append(lgmd.step(f))
    return np.array(out)


def scores(runs, u_per_arena) -> dict[str, float]:
    tgts = [info.targets(e, scan, ang) for _, e, scan, ang, *_ in runs]
    xs = [info.lagged(u) for u in u_per_arena]
    out = {}
    for key in ("front20", "front39", "side", "turning", "e"):
        out[key] = float(np.mean(info.ridge_scores(xs, [t[key][info.HISTORY :] for t in tgts])))
    calls, truth = [], []
    sat_turn, sat_straight = [], []
    for (_, e, *_), t, x, u in zip(runs, tgts, xs, u_per_arena, strict=True):
        turned = np.convolve((np.abs(e) >= 0.2).astype(float), np.ones(info.HISTORY))[: len(e)]
        straight = ~(turned > 0)[info.HISTORY :]
        k = straight & t["near"][info.HISTORY :] & (t["side"][info.HISTORY :] != 0.5)
        k &= x[:, 1] != 0
        calls.append(x[k][:, 1] > 0)
        truth.append(t["side"][info.HISTORY :][k] > 0.5)
        turning = np.abs(e) >= 0.2
        sat = u > 0.99
        sat_turn.append(sat[turning].ravel())
        sat_straight.append(sat[~turning].ravel())
    out["side_sign"] = float(info.balanced(np.concatenate(calls), np.concatenate(truth)))
    out["sat_turning"] = float(np.concatenate(sat_turn).mean())
    out["sat_straight"] = float(np.concatenate(sat_straight).mean())
    return out


if __name__ == "__main__":
    os.environ.setdefault("MUJOCO_GL", "egl")
    with mp.get_context("fork").Pool(os.cpu_count() or 1) as pool:
        runs = pool.map(walk, info.ARENAS)
        print(
            f"{'derotated' if DEROTATE else 'plain'} LGMD, {info.RATE:g} Hz, "
            f"training arenas {list(info.ARENAS)}, "
            f"{sum(len(r[1]) for r in runs)} frames; held-out ridge R^2 (mean over arenas)"
        )
        print("sigma  front20 front39   side turning      e  side_sign  sat_turning sat_straight")
        for sigma in BLUR_SIGMAS:
            us = pool.starmap(lgmd_outputs, [(r[0], r[4], r[5], sigma) for r in runs])
            s = scores(runs, us)
            print(
                f"{sigma:5.1f}  {s['front20']:+.3f}  {s['front39']:+.3f} {s['side']:+.3f}  "
                f"{s['turning']:+.3f} {s['e']:+.3f}     {s['side_sign']:.3f}        "
                f"{s['sat_turning']:.3f}        {s['sat_straight']:.3f}",
                flush=True,
            )
