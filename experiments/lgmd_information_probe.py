"""Probe: what do (u_left, u_right) tell about the obstacles around the walker?

The expert (``Expert(side_bias=1.0)``, as in ``bioavoid train hexapod``) walks
training arenas 0–5 for 2253 frames each at CAMERA_HZ (default 5) while the
binocular LGMD runs, and every frame records (u_left, u_right), the expert's e and
its ray scan (73 rays over ±72° at 0.06 m). Targets derived from the scan:

- ``front20`` / ``front39``: distance (m, capped at 2.5) to the nearest hit within
  ±20° / ±39° (the camera's half field) of the heading;
- ``side``: which half of the camera's field holds the nearer hit;
- ``turning``: the expert turns (|e| ≥ 0.2); ``e``: the expert's e.

Also, on frames walked straight with a hit within NEAR_SIDE_M (1 m) in the
scan's ±39°: how often u_left > u_right when the left or the right holds the
nearer hit, and the balanced accuracy of that sign and of a held-out ridge
read-out (ties dropped).

Two read-outs, both scored on arenas not used to fit them (R² = 1 − SSE/SST on
the held-out arena; ≤ 0 means no better than that arena's mean):

1. ridge regression on the last 16 frames (the LSTM's 16 states ≈ 3.2 s at
   5 Hz) of u_left + u_right and u_left − u_right, leave-one-arena-out; also on
   frames walked straight for those 16 frames only;
2. the 2-16-1 LSTM itself (sigmoid head, ``fit_lstm`` as ``bioavoid train
   hexapod``: 1000 iterations, lr 0.03, clip 0.05), trained on four arenas and
   tested on the other two, three splits; targets scaled to [0, 1].

Exploratory (not a test; ≈ 3 min on 2 cores)::

    MUJOCO_GL=egl python experiments/lgmd_information_probe.py [CAMERA_HZ]

(``INFO_RIDGE_ONLY=1`` stops after the ridge read-outs; ``INFO_LIGHTING=room``
lights the arenas by their lamps, :func:`bioavoid.envs.arena.build_arena`.)

Measured values are in ``sims/README.md`` ("What the LGMD outputs encode").
"""

import multiprocessing as mp
import os
import sys

import numpy as np

RATE = float(sys.argv[1]) if len(sys.argv) > 1 else 5.0
LIGHTING = os.environ.get("INFO_LIGHTING", "headlight")
ARENAS = range(6)
FRAMES = 2253
HISTORY = 16
CAP_M = 2.5
#: The side is only worth knowing when something is near: ``side, near`` scores it
#: on frames with a hit within this range in the camera's field, walked straight.
NEAR_SIDE_M = 1.0


def record_scans(expert) -> list[np.ndarray]:
    """Keep every ray scan the expert takes (its own perception), in order."""
    scans: list[np.ndarray] = []
    scan = expert.scan

    def recording_scan(model, data):
        out = scan(model, data)
        scans.append(out[0].copy())
        return out

    expert.scan = recording_scan
    return scans


def balanced(says_left: np.ndarray, left: np.ndarray) -> float:
    """Balanced accuracy of a left/right call: 0.5 is chance whatever the shares."""
    return 0.5 * (says_left[left].mean() + (~says_left[~left]).mean())


def walk(arena: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    from bioavoid import BinocularLgmd, LgmdParams
    from bioavoid.envs.hexapod import HexapodArenaEnv
    from bioavoid.experiments.expert import Expert

    env = HexapodArenaEnv(
        family="train",
        arena_seed=arena,
        camera_rate=RATE,
        max_episode_steps=10**6,
        lighting=LIGHTING,
    )
    obs, _ = env.reset(seed=0)
    expert = Expert(side_bias=1.0)
    expert.reset()
    scans = record_scans(expert)
    lgmd = BinocularLgmd(144, 176, LgmdParams.cizek2017(), overlap=0.10)
    u, e = [], []
    for _ in range(FRAMES):
        u.append(lgmd.step(obs))
        e.append(expert.step(env))
        obs, _, terminated, _, _ = env.step(np.array([expert.steering(e[-1])], np.float32))
        if terminated:
            break
    env.close()
    return np.array(u), np.array(e), np.array(scans), np.degrees(expert.angles)


def targets(e: np.ndarray, scan: np.ndarray, angles: np.ndarray) -> dict[str, np.ndarray]:
    d = np.minimum(np.where(np.isfinite(scan), scan, CAP_M), CAP_M)
    half = np.abs(angles) <= 39
    left = d[:, (angles > 0) & half].min(1)
    right = d[:, (angles < 0) & half].min(1)
    return {
        "front20": d[:, np.abs(angles) <= 20].min(1) / CAP_M,
        "front39": d[:, half].min(1) / CAP_M,
        "side": 0.5 + 0.5 * np.sign(right - left),  # 1: the left half holds the nearer hit
        "near": np.minimum(left, right) < NEAR_SIDE_M,
        "turning": (np.abs(e) >= 0.2).astype(float),
        "e": e + 0.5,
    }


def lagged(u: np.ndarray) -> np.ndarray:
    s, d = u[:, 0] + u[:, 1], u[:, 0] - u[:, 1]
    cols = [np.roll(v, lag) for lag in range(HISTORY) for v in (s, d)]
    x = np.stack(cols, 1)[HISTORY:]
    return np.hstack([x, np.ones((len(x), 1))])


def r2(y: np.ndarray, pred: np.ndarray) -> float:
    return float(1 - ((y - pred) ** 2).sum() / ((y - y.mean()) ** 2).sum())


def ridge_scores(xs: list[np.ndarray], ys: list[np.ndarray]) -> list[float]:
    out = []
    for hold in range(len(xs)):
        xtr = np.vstack([x for i, x in enumerate(xs) if i != hold])
        ytr = np.concatenate([y for i, y in enumerate(ys) if i != hold])
        w = np.linalg.solve(xtr.T @ xtr + np.eye(xtr.shape[1]), xtr.T @ ytr)
        out.append(r2(ys[hold], xs[hold] @ w))
    return out


def show(name: str, scores: list[float]) -> None:
    per_arena = " ".join(f"{v:+.2f}" for v in scores)
    print(f"  {name:9s} {per_arena}   mean {np.mean(scores):+.3f}")


if __name__ == "__main__":
    os.environ.setdefault("MUJOCO_GL", "egl")
    with mp.get_context("fork").Pool(os.cpu_count() or 1) as pool:
        runs = pool.map(walk, ARENAS)
    tgts = [targets(e, scan, ang) for _, e, scan, ang in runs]
    xs = [lagged(u) for u, *_ in runs]
    print(f"{RATE:g} Hz, training arenas {list(ARENAS)}; held-out R^2 per arena")
    print("ridge on 16 frames of (sum, difference):")
    for key in tgts[0]:
        if key != "near":
            show(key, ridge_scores(xs, [t[key][HISTORY:] for t in tgts]))
    straight = []
    for _, e, _, _ in runs:
        turned = np.convolve((np.abs(e) >= 0.2).astype(float), np.ones(HISTORY))[: len(e)] > 0
        straight.append(~turned[HISTORY:])
    print("ridge, frames walked straight for the 16 frames before:")
    for key in ("front20", "front39"):
        show(
            key,
            ridge_scores(
                [x[k] for x, k in zip(xs, straight, strict=True)],
                [t[key][HISTORY:][k] for t, k in zip(tgts, straight, strict=True)],
            ),
        )
    # Side of a near hit, frames walked straight: does the present difference, or a
    # held-out ridge read-out of 16 frames, tell which half is nearer? Balanced
    # accuracy (0.5 = chance whatever the share of each side); tied frames dropped.
    near = [t["near"][HISTORY:] & k for t, k in zip(tgts, straight, strict=True)]
    near = [
        k & (t["side"][HISTORY:] != 0.5) & (x[:, 1] != 0)
        for k, t, x in zip(near, tgts, xs, strict=True)
    ]
    left_nearer, diff_pos, ridge_pos = [], [], []
    for hold in range(len(xs)):
        others = [i for i in range(len(xs)) if i != hold]
        xtr = np.vstack([xs[i][near[i]] for i in others])
        ytr = np.concatenate([tgts[i]["side"][HISTORY:][near[i]] for i in others])
        w = np.linalg.solve(xtr.T @ xtr + np.eye(xtr.shape[1]), xtr.T @ (ytr - 0.5))
        k = near[hold]
        left_nearer.append(tgts[hold]["side"][HISTORY:][k] > 0.5)
        diff_pos.append(xs[hold][k][:, 1] > 0)  # column 1: u_left − u_right, lag 0
        ridge_pos.append(xs[hold][k] @ w > 0)
    left = np.concatenate(left_nearer)

    d = np.concatenate(diff_pos)
    print(
        f"side of a hit within {NEAR_SIDE_M:g} m, frames walked straight ({len(left)}; left "
        f"nearer in {left.mean():.0%}): P(u_left > u_right | left nearer) {d[left].mean():.2f}, "
        f"| right nearer) {d[~left].mean():.2f}; balanced accuracy (0.5: chance) of "
        f"sign(u_left − u_right) {balanced(d, left):.2f}, of the held-out ridge read-out "
        f"{balanced(np.concatenate(ridge_pos), left):.2f}"
    )
    if os.environ.get("INFO_RIDGE_ONLY") == "1":
        sys.exit(0)
    from bioavoid.train import fit_lstm

    print("2-16-1 LSTM, trained on 4 arenas, tested on 2:")
    for key in [k for k in tgts[0] if k != "near"]:
        scores = []
        for test in ((0, 1), (2, 3), (4, 5)):
            train = [i for i in ARENAS if i not in test]
            model, _ = fit_lstm(
                [runs[i][0] for i in train],
                [tgts[i][key][:, None] for i in train],
                hidden=16,
                iterations=1000,
                lr=0.03,
                seed=0,
                head_activation="sigmoid",
                clip_norm=0.05,
                progress=False,
            )
            for i in test:
                model.reset()
                pred = np.asarray(model.forward(np.asarray(runs[i][0], np.float64))).reshape(-1)
                scores.append(r2(tgts[i][key], pred))
        show(key, scores)
