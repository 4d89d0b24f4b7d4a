"""Probe: which parts of the room make the LGMD's excitation, and which hide the side?

The expert (``Expert(side_bias=1.0)``, as in ``bioavoid train hexapod``) walks
training arenas 0–5 for FRAMES frames each at 5 Hz. Every frame the shipped
binocular LGMD (seed 000 eqs. (1)–(8), ``LgmdParams.cizek2017()``, 10 % overlap)
is recomputed in NumPy so that the thresholded summation S'_f (eq. (6)) of each
half is kept per pixel, and the forward camera's segmentation names the geom at
every pixel. The NumPy u_left, u_right are checked against the Rust kernel's.

Reported:

1. each scene class's share of U_f (eq. (7)), summed over both halves and all
   frames, against its share of the pixels;
2. on frames walked straight (the expert's |e| < 0.2 for the last 4 frames) with a
   hit within 1 m in the camera's field (``lgmd_information_probe.targets``), the
   balanced accuracy (0.5 = chance) of sign(u_left − u_right) for the real U_f,
   for U_f with one class's S' removed ("without"), and with only that class
   ("only"). Removing a class's S' is what a plain, untextured surface in its
   place would give only approximately (its edges against the rest would stay);
3. on frames walked straight and frames turning (the expert's |e| < 0.2 or ≥ 0.2
   for that frame alone), the median U_f / n_cell per half, how often a half
   saturates (u_f > 0.99), and which classes make U_f.

The side labels come from the expert's own rays (``Expert.scan``, 0.06 m above
the floor, the scan of the pose each frame shows), so a ring chair, whose seat is
above the rays, is "near" only by its legs.

The class of an S' pixel is the geom the current frame sees there, so where a
near edge has just uncovered the background its excitation is counted as
background. Exploratory (≈ 4 min on 2 cores; FRAMES defaults to 2253, as
``bioavoid train hexapod`` collects per walk)::

    MUJOCO_GL=egl python experiments/scene_source_probe.py [FRAMES]
"""

import math
import multiprocessing as mp
import os
import sys

import numpy as np

FRAMES = int(sys.argv[1]) if len(sys.argv) > 1 else 2253
ARENAS = range(6)
CLASSES = (
    "floor",
    "wall",
    "ceiling",
    "background",
    "table",
    "chair",
    "box",
    "barrier",
    "ring",
    "robot",
    "nothing",
)
STRAIGHT_FRAMES = 4


def geom_classes(env) -> np.ndarray:
    """Class index (into CLASSES) of every geom id, and of −1 (nothing) at the end."""
    m = env.model
    out = np.full(m.ngeom + 1, CLASSES.index("nothing"))
    for g in range(m.ngeom):
        name = m.geom(g).name
        if env._robot_geom[g]:
            kind = "robot"
        elif name == "floor":
            kind = "floor"
        elif name.startswith("wall_"):
            kind = "wall"
        elif name == "ceiling":
            kind = "ceiling"
        elif name.startswith(("poster", "shelf", "door")):
            kind = "background"
        elif name.startswith("ring"):  # the furniture ring around the floor
            kind = "ring"
        else:
            kind = next(k for k in ("table", "chair", "box", "barrier") if name.startswith(k))
        out[g] = CLASSES.index(kind)
    return out


def excitation_maps(
    frame: np.ndarray, prev: np.ndarray, p_prev: np.ndarray, params, half_width: int
) -> tuple[np.ndarray, list[np.ndarray]]:
    """P_f and the thresholded S'_f of each half (eqs. (1)–(6)), float64."""
    from derotated_lgmd_probe import thresholded_halves

    p = frame.astype(np.float64) - prev.astype(np.float64)
    kernel = np.asarray(params.kernel, dtype=np.float64)
    halves = thresholded_halves(
        p, p_prev, kernel, float(params.w_i), float(params.threshold), half_width
    )
    return p, halves


def walk(arena: int) -> dict[str, np.ndarray]:
    from bioavoid import BinocularLgmd, LgmdParams
    from bioavoid.envs.hexapod import HexapodArenaEnv
    from bioavoid.experiments.expert import Expert
    from lgmd_information_probe import record_scans
    from nearness_lgmd_probe import depth_and_geoms

    env = HexapodArenaEnv(family="train", arena_seed=arena, camera_rate=5.0)
    env.max_episode_steps = 10**6
    obs, _ = env.reset(seed=0)
    classes = geom_classes(env)
    expert = Expert(side_bias=1.0)
    expert.reset()
    scans = record_scans(expert)
    params = LgmdParams.cizek2017()
    rust = BinocularLgmd(144, 176, params, overlap=0.10)
    half_width = round(176 * 1.10 / 2.0)
    prev, p_prev = obs, np.zeros(obs.shape)
    rust.step(obs)
    n_cell = 144 * half_width
    per_class = np.zeros((FRAMES, 2, len(CLASSES)))
    pixels = np.zeros(len(CLASSES))
    u_np, u_rust, es = [], [], []
    near_kind: list[int] = []  # class of the nearest non-floor pixel in view
    for _ in range(FRAMES):
        es.append(expert.step(env))
        obs, _, terminated, _, _ = env.step(np.array([expert.steering(es[-1])], np.float32))
        u_rust.append(rust.step(obs))
        p, halves = excitation_maps(obs, prev, p_prev, params, half_width)
        prev, p_prev = obs, p
        depth, seg = depth_and_geoms(env)
        label = classes[np.where(seg < 0, len(classes) - 1, seg)]
        solid = (label != CLASSES.index("floor")) & (label < CLASSES.index("robot"))
        nearest = np.unravel_index(np.argmin(np.where(solid, depth, np.inf)), depth.shape)
        near_kind.append(int(label[nearest]))
        pixels += np.bincount(label.ravel(), minlength=len(CLASSES))
        k = len(es) - 1
        for h, (s, cols) in enumerate(
            zip(halves, (slice(0, half_width), slice(176 - half_width, 176)), strict=True)
        ):
            per_class[k, h] = np.bincount(
                label[:, cols].ravel(), weights=s.ravel(), minlength=len(CLASSES)
            )
        u_np.append([1.0 / (1.0 + math.exp(-per_class[k, h].sum() / n_cell)) for h in (0, 1)])
        if terminated:
            break
    # The expert scans before it steers, so scan k + 1 is of the pose frame k shows.
    expert.scan(env.model, env.data)
    env.close()
    n = len(es)
    return {
        "per_class": per_class[:n],
        "pixels": pixels,
        "u_np": np.array(u_np),
        "u_rust": np.array(u_rust),
        "e": np.array(es),
        "scan": np.array(scans[1 : n + 1]),
        "angles": np.degrees(expert.angles),
        "n_cell": np.array(n_cell),
        "near_kind": np.array(near_kind),
    }


def main() -> None:
    from lgmd_information_probe import balanced, targets

    with mp.get_context("fork").Pool(os.cpu_count() or 1) as pool:
        runs = pool.map(walk, ARENAS)
    gap = max(float(np.abs(r["u_np"] - r["u_rust"]).max()) for r in runs)
    print(f"NumPy LGMD against the Rust kernel: max |u difference| {gap:.2e}")
    per_class = np.concatenate([r["per_class"] for r in runs])
    pixels = sum(r["pixels"] for r in runs)
    total = per_class.sum(axis=(0, 1))
    print("class: share of U_f / share of pixels / U_f per pixel relative to the mean")
    for c, name in enumerate(CLASSES):
        u_share, px_share = total[c] / total.sum(), pixels[c] / pixels.sum()
        ratio = u_share / px_share if px_share > 0 else float("nan")
        print(f"  {name:10s} {u_share:6.1%} / {px_share:6.1%} / {ratio:5.2f}")
    # While the expert turns (|e| ≥ 0.2) the whole image shifts by several pixels a
    # frame: which classes make U_f then, and how high is U_f / n_cell (eq. (8)'s
    # argument; u_f > 0.99 once it passes 4.6)?
    n_cell = float(runs[0]["n_cell"])
    turning_all = np.concatenate([np.abs(r["e"]) >= 0.2 for r in runs])
    for name, frames in (("straight", ~turning_all), ("turning", turning_all)):
        per = per_class[frames]
        share = per.sum(axis=(0, 1)) / per.sum()
        top = ", ".join(f"{CLASSES[c]} {share[c]:.0%}" for c in np.argsort(share)[::-1][:4])
        level = per.sum(axis=2) / n_cell
        print(
            f"{name} frames ({frames.sum()}): U_f/n_cell per half median "
            f"{np.median(level):.2f}, share of halves with u_f > 0.99 {np.mean(level > 4.6):.0%}; "
            f"U_f from {top}"
        )
    rows, left, kinds = [], [], []
    for r in runs:
        t = targets(r["e"], r["scan"], r["angles"])
        turning = np.abs(r["e"]) >= 0.2
        straight = np.array(
            [
                not turning[max(0, k - STRAIGHT_FRAMES + 1) : k + 1].any()
                for k in range(len(turning))
            ]
        )
        keep = straight & t["near"] & (t["side"] != 0.5)
        rows.append(r["per_class"][keep])
        left.append(t["side"][keep] > 0.5)
        kinds.append(r["near_kind"][keep])
    sel = np.concatenate(rows)
    is_left = np.concatenate(left)

    def says_left(u_sum: np.ndarray) -> np.ndarray:  # u is monotone in U: compare U
        return u_sum[:, 0] > u_sum[:, 1]

    print(
        f"side of a hit within 1 m, frames walked straight ({len(is_left)}, left nearer "
        f"{is_left.mean():.0%}); balanced accuracy of sign(u_left − u_right):"
    )
    full = sel.sum(axis=2)
    print(f"  all classes: {balanced(says_left(full), is_left):.2f}")
    for c, name in enumerate(CLASSES):
        if total[c] == 0:
            continue
        without = full - sel[:, :, c]
        only = sel[:, :, c]
        tie = only[:, 0] == only[:, 1]
        print(
            f"  {name:10s} without: {balanced(says_left(without), is_left):.2f}   only: "
            f"{balanced(says_left(only[~tie]), is_left[~tie]):.2f} "
            f"({(~tie).sum()} frames not tied)"
        )
    kind = np.concatenate(kinds)
    groups = (
        ("a wall", ("wall",)),
        ("furniture", ("table", "chair", "box", "barrier")),
        ("the ring", ("ring",)),
    )
    for name, group in groups:
        k = np.isin(kind, [CLASSES.index(g) for g in group])
        if k.any():
            print(
                f"  frames whose nearest thing in view is {name} ({k.sum()}, left nearer "
                f"{is_left[k].mean():.0%}): {balanced(says_left(full[k]), is_left[k]):.2f}"
            )
    obstacles = [CLASSES.index(k) for k in ("table", "chair", "box", "barrier", "ring", "wall")]
    only = sel[:, :, obstacles].sum(axis=2)
    tie = only[:, 0] == only[:, 1]
    print(
        f"  obstacles and walls only: {balanced(says_left(only[~tie]), is_left[~tie]):.2f} "
        f"({(~tie).sum()} not tied); mean U_f/n_cell per half {full.mean() / n_cell:.3f}"
    )


if __name__ == "__main__":
    os.environ.setdefault("MUJOCO_GL", "egl")
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    main()
