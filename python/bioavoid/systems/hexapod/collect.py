"""Expert-guided training data for the seed 000 LSTM (§4.1).

Seed 000 guided the robot by hand along 10 trajectories (22530 samples in all) and
recorded the two LGMD outputs with the error e of the turn it was given. Here
:class:`~bioavoid.systems.hexapod.expert.Expert` does the guiding on *training*
arenas (``family="train"``; the evaluation family is disjoint), and every camera
frame (:data:`~bioavoid.systems.hexapod.config.CAMERA_HZ`, 5 Hz) gives one sample:
u_left, u_right from a fresh
``BinocularLgmd(144, 176, LgmdParams.cizek2017(), overlap=0.10)`` (§3.2, §4), the
expert's e for the same instant, the trunk pose and the collision record. With
``perception="nearness"`` the LGMD is the derotated one on the nearness image,
with ``"grey-derotated"`` the derotated one on the grey frame
(:mod:`bioavoid.systems.hexapod.perception`); with ``teacher="reactive"``
:class:`~bioavoid.systems.hexapod.expert.ReactiveGuide` guides instead of the expert.

Trajectory k of seed s walks training arena ``s·1000 + k`` from its start for its
share of the samples (``samples // trajectories``, the remainder to the first
ones). Collisions: the trajectory is *not* cut; the expert recovers by itself
(anything inside its radius makes it turn away on the spot, the env has no
reverse), and the frames stay in the data with their ``collision`` flag, so the
count is honest. Everything is deterministic for a seed (MuJoCo, the LGMD and the
expert have no randomness) and independent of ``workers``.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

__all__ = [
    "FIELDS",
    "Trajectory",
    "arena_seeds",
    "collect",
    "load_trajectories",
    "run_expert",
    "save_trajectories",
    "split_samples",
]

#: Per-frame arrays of a :class:`Trajectory` (all of length T).
FIELDS = ("u_left", "u_right", "e", "x", "y", "yaw", "collision", "nearest", "distance")
ARENAS_PER_SEED = 1000


@dataclass
class Trajectory:
    """One expert-guided walk: per-frame arrays (see :data:`FIELDS`) and totals."""

    arena_seed: int
    family: str
    arrays: dict[str, npt.NDArray[Any]]
    collisions: int
    distance_m: float

    def __len__(self) -> int:
        return len(self.arrays["e"])

    @property
    def inputs(self) -> npt.NDArray[np.float64]:
        """(T, 2) LSTM inputs (u_left, u_right)."""
        return np.stack([self.arrays["u_left"], self.arrays["u_right"]], axis=1)

    @property
    def targets(self) -> npt.NDArray[np.float64]:
        """(T, 1) LSTM targets e + 0.5 (seed 000 §4.1)."""
        return (self.arrays["e"] + 0.5)[:, None]


def arena_seeds(seed: int, trajectories: int) -> list[int]:
    """The distinct training-arena seeds of a collection: s·1000 + k."""
    if seed < 0 or seed * ARENAS_PER_SEED + trajectories > 1_000_000:
        raise ValueError(f"seed: expected 0 ≤ seed < 1000, got {seed}")
    if not 1 <= trajectories <= ARENAS_PER_SEED:
        raise ValueError(f"trajectories: expected 1 … {ARENAS_PER_SEED}, got {trajectories}")
    return [seed * ARENAS_PER_SEED + k for k in range(trajectories)]


def split_samples(samples: int, trajectories: int) -> list[int]:
    """Samples per trajectory: equal shares, the remainder to the first ones."""
    if trajectories < 1:
        raise ValueError(f"trajectories: must be ≥ 1, got {trajectories}")
    if samples < trajectories * 2:
        raise ValueError(f"samples: need at least 2 per trajectory, got {samples}")
    base, extra = divmod(samples, trajectories)
    return [base + (1 if k < extra else 0) for k in range(trajectories)]


def run_expert(
    arena_seed: int,
    n_samples: int,
    *,
    family: str = "train",
    seed: int = 0,
    lgmd: bool = True,
    expert_kwargs: dict[str, Any] | None = None,
    learner: str | os.PathLike[str] | None = None,
    beta: float = 0.5,
    camera_rate: float | None = None,
    perturb_every_s: float = 0.0,
    perturb_s: float = 1.5,
    perception: str = "grey",
    teacher: str = "expert",
    lighting: str = "headlight",
) -> Trajectory:
    """Walk ``n_samples`` camera frames of one arena under the expert.

    ``lgmd=False`` skips the LGMD (u_left = u_right = NaN), for measuring the
    expert alone. ``seed`` goes to ``env.reset`` (the env itself is deterministic)
    and, with ``learner``, to the mixing draws.

    ``learner`` (an LSTM weights file) collects DAgger-style data (Ross et al.
    2011): on each frame the expert steers with probability ``beta``, the LSTM
    controller otherwise, and the expert's e is recorded either way.

    ``perturb_every_s`` > 0 injects disturbances into the executed steering (DART,
    Laskey et al. 2017): on average once per that many seconds (a Poisson process
    seeded by ``seed`` and the arena) the robot is made to turn at the tightest
    turn to a random side for ``perturb_s`` seconds, while the expert's own e is
    recorded as usual. The LGMD saturates while the robot turns, so in unperturbed
    expert data "LGMD saturated" and "expert turning" always come together and a
    network can learn to turn *because* it is turning; perturbations in free space
    show it saturation with e = 0.

    ``camera_rate`` (Hz): frames per second, default the experiment's
    :data:`bioavoid.systems.hexapod.config.CAMERA_HZ` (train at the rate you run at).

    ``perception`` (:data:`~bioavoid.systems.hexapod.perception.PERCEPTIONS`)
    sets the camera mode and the LGMD that gives u_left, u_right; ``teacher``
    (``expert`` or ``reactive``, :func:`bioavoid.systems.hexapod.expert.make_teacher`)
    who guides, with ``expert_kwargs`` as its options; ``lighting`` how the rooms
    are lit (:func:`bioavoid.systems.hexapod.arena.build_arena`).
    """
    from bioavoid.systems.hexapod.env import HexapodArenaEnv
    from bioavoid.systems.hexapod.expert import make_teacher
    from bioavoid.systems.hexapod.perception import CAMERA_MODE, BinocularEye, check_perception

    if n_samples < 1:
        raise ValueError(f"n_samples: must be ≥ 1, got {n_samples}")
    from bioavoid.systems.hexapod.config import camera_rate_or_default

    env = HexapodArenaEnv(
        family=family,
        arena_seed=arena_seed,
        camera_rate=camera_rate_or_default(camera_rate),
        start_jitter_m=0.0,
        start_jitter_deg=0.0,
        camera=CAMERA_MODE[check_perception(perception)],
        lighting=lighting,
    )
    try:
        obs, info = env.reset(seed=seed)
        expert = make_teacher(teacher, **(expert_kwargs or {}))
        expert.reset()
        det = BinocularEye(perception, fovy_deg=env.camera_fovy_deg) if lgmd else None
        ctl = None
        if learner is not None:
            from bioavoid.control import LstmController
            from bioavoid.systems.hexapod.env import turn_to_steering

            if not 0.0 <= beta <= 1.0:
                raise ValueError(f"beta: expected a probability in [0, 1], got {beta}")
            if det is None:
                raise ValueError("learner: needs the LGMD (lgmd=True)")
            ctl = LstmController.load(learner)
            rng = np.random.default_rng([seed, arena_seed])
        if not (math.isfinite(perturb_every_s) and perturb_every_s >= 0):
            raise ValueError(f"perturb_every_s: must be ≥ 0, got {perturb_every_s}")
        if not (math.isfinite(perturb_s) and perturb_s > 0):
            raise ValueError(f"perturb_s: must be > 0, got {perturb_s}")
        kick_rng = np.random.default_rng([seed, arena_seed, 0xDA27])
        kick_frames, kick_side = 0, 0.0
        rec = {f: np.zeros(n_samples) for f in FIELDS}
        rec["collision"] = np.zeros(n_samples, bool)
        action = np.zeros(1, np.float32)
        for t in range(n_samples):
            if det is not None:
                ul, ur = det.step(obs, info)
            else:
                ul = ur = math.nan
            e = expert.step(env)
            x, y, yaw = info["pose"]
            for f, v in (
                ("u_left", ul),
                ("u_right", ur),
                ("e", e),
                ("x", x),
                ("y", y),
                ("yaw", yaw),
                ("nearest", info["nearest_obstacle"]),
                ("distance", info["distance_walked"]),
            ):
                rec[f][t] = v
            action[0] = expert.steering(e)
            if perturb_every_s > 0:
                if kick_frames == 0 and kick_rng.random() < 1 - math.exp(
                    -env.frame_dt / perturb_every_s
                ):
                    kick_frames = max(1, round(perturb_s / env.frame_dt))
                    kick_side = 1.0 if kick_rng.random() < 0.5 else -1.0
                if kick_frames > 0:
                    action[0] = kick_side
                    kick_frames -= 1
            if ctl is not None:
                learner_a = turn_to_steering(ctl.step(ul, ur))
                if rng.random() >= beta:
                    action[0] = learner_a
            obs, _, terminated, _, info = env.step(action)
            rec["collision"][t] = bool(info["collision"])
            if terminated:  # on its back: keep what was walked
                rec = {f: a[: t + 1] for f, a in rec.items()}
                break
        return Trajectory(
            arena_seed, family, rec, int(info["collisions"]), float(info["distance_walked"])
        )
    finally:
        env.close()


def _job(
    args: tuple[
        int, int, str, int, bool, float | None, dict[str, Any] | None, float, str, str, str
    ],
) -> tuple[int, Trajectory]:
    (k, arena, family, n, lgmd, rate, expert_kwargs, perturb_every_s, perception, teacher,
     lighting) = args  # fmt: skip
    os.environ.setdefault("MUJOCO_GL", "egl")
    return k, run_expert(
        arena,
        n,
        family=family,
        lgmd=lgmd,
        camera_rate=rate,
        expert_kwargs=expert_kwargs,
        perturb_every_s=perturb_every_s,
        perception=perception,
        teacher=teacher,
        lighting=lighting,
    )


def collect(
    trajectories: int = 10,
    samples: int = 22530,
    *,
    seed: int = 0,
    workers: int | None = None,
    family: str = "train",
    arenas: Sequence[int] | None = None,
    lgmd: bool = True,
    progress: bool = True,
    camera_rate: float | None = None,
    expert_kwargs: dict[str, Any] | None = None,
    perturb_every_s: float = 0.0,
    perception: str = "grey",
    teacher: str = "expert",
    lighting: str = "headlight",
) -> list[Trajectory]:
    """Collect ``trajectories`` expert-guided walks with ``samples`` frames in all
    (seed 000 §4.1: 10 and 22530), one per arena of :func:`arena_seeds` (or the
    given ``arenas``), in parallel over ``workers`` processes (default: all cores)
    with a tqdm bar. Returns them in arena order; deterministic for a seed.
    ``camera_rate``, ``expert_kwargs``, ``perturb_every_s``, ``perception``,
    ``teacher`` and ``lighting`` go to :func:`run_expert`."""
    from tqdm.auto import tqdm

    from bioavoid.systems.hexapod.expert import TEACHERS
    from bioavoid.systems.hexapod.perception import check_perception

    if family not in ("train", "eval"):
        raise ValueError(f"family: expected 'train' or 'eval', got {family!r}")
    from bioavoid.systems.hexapod.arena import check_lighting

    check_perception(perception)
    check_lighting(lighting)
    if teacher not in TEACHERS:
        raise ValueError(f"teacher: expected one of {TEACHERS}, got {teacher!r}")
    seeds = list(arenas) if arenas is not None else arena_seeds(seed, trajectories)
    if len(seeds) != trajectories or len(set(seeds)) != len(seeds):
        raise ValueError(f"arenas: expected {trajectories} distinct seeds, got {seeds}")
    lengths = split_samples(samples, trajectories)
    if workers is None:
        workers = os.cpu_count() or 1
    if workers < 1:
        raise ValueError(f"workers: must be ≥ 1, got {workers}")
    jobs = [
        (
            k,
            a,
            family,
            n,
            lgmd,
            camera_rate,
            expert_kwargs,
            perturb_every_s,
            perception,
            teacher,
            lighting,
        )
        for k, (a, n) in enumerate(zip(seeds, lengths, strict=True))
    ]
    out: dict[int, Trajectory] = {}
    bar = tqdm(total=samples, unit="frame", desc="collect", disable=not progress)
    try:
        from bioavoid.evaluation.parallel import runs_here

        if runs_here(workers, len(jobs)):
            for job in jobs:
                k, tr = _job(job)
                out[k] = tr
                bar.update(len(tr))
        else:
            from bioavoid.evaluation.parallel import imap_unordered

            for k, tr in imap_unordered(_job, jobs, workers, warn=bar.write):
                out[k] = tr
                bar.update(len(tr))
    finally:
        bar.close()
    return [out[k] for k in range(len(jobs))]


def save_trajectories(path: str | os.PathLike[str], trajs: Sequence[Trajectory]) -> None:
    """Write ``{field}_{k}`` arrays plus ``arena_seed_k``, ``family_k``,
    ``collisions_k`` and ``distance_m_k`` to an .npz (one k per trajectory); read
    back with :func:`load_trajectories`."""
    arrays: dict[str, npt.NDArray[Any]] = {}
    for k, tr in enumerate(trajs):
        for f, a in tr.arrays.items():
            arrays[f"{f}_{k}"] = a
        arrays[f"arena_seed_{k}"] = np.array(tr.arena_seed)
        arrays[f"family_{k}"] = np.array(tr.family)
        arrays[f"collisions_{k}"] = np.array(tr.collisions)
        arrays[f"distance_m_{k}"] = np.array(tr.distance_m)
    with open(path, "wb") as fh:
        # mypy matches **arrays against numpy's allow_pickle: bool; the keys are array names.
        np.savez_compressed(fh, **arrays)  # type: ignore[arg-type]


def load_trajectories(path: str | os.PathLike[str]) -> list[Trajectory]:
    """The trajectories of a :func:`save_trajectories` file, in order. Files written
    before ``family_k`` and ``distance_m_k`` were saved read as the training family
    with the last frame's ``distance`` (a step short of the walk's total)."""
    try:
        data = np.load(path)
    except (OSError, ValueError) as exc:
        raise ValueError(f"path: cannot read trajectories from {path} ({exc})") from None
    with data:
        ks = sorted(int(n[2:]) for n in data.files if n.startswith("e_"))
        missing = [f"{f}_{k}" for k in ks for f in FIELDS if f"{f}_{k}" not in data.files]
        if not ks or missing:
            raise ValueError(f"path: {path} is not a trajectories file (missing {missing[:3]})")
        out = []
        for k in ks:
            arrays = {f: data[f"{f}_{k}"] for f in FIELDS}
            family = str(data[f"family_{k}"]) if f"family_{k}" in data.files else "train"
            distance = (
                float(data[f"distance_m_{k}"])
                if f"distance_m_{k}" in data.files
                else float(arrays["distance"][-1])
            )
            out.append(
                Trajectory(
                    arena_seed=int(data[f"arena_seed_{k}"]),
                    family=family,
                    arrays=arrays,
                    collisions=int(data[f"collisions_{k}"]),
                    distance_m=distance,
                )
            )
    return out
