"""Seed 002's learning loop (§IV steps (i)–(x)) and the greedy evaluation, for the four
controllers on :class:`~bioavoid.systems.khepera_q.env.KheperaQEnv` with a
:class:`bioavoid.QNetwork`.

One control step: read the state, draw the action by Boltzmann (eqs. (3)–(4)) at the
temperature of eq. (5), act, read the next state and the reward, update the network
on the taken action towards r + γ·max Q(s′) (eq. (2), step (ix)), and on a collision
reset the robot to the fixed start (step (vii); the transition is terminal). γ rises
from a low start (§V.E). The network's inputs are the env's observation scaled to
[0, 1] (IR by 1/1023, grey by 1/255; spec 002 Pitfall 10).

"Repeat (iii)–(ix) until the robot is able to demonstrate the expected behavior"
(step (x)): every ``check_every`` steps the greedy policy drives ``check_steps``
steps from the start in the training maze, and learning stops at the first check
that passes (:func:`passes`); the steps learned so far are the seed's "steps to
learn".
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from bioavoid import QNetwork
from bioavoid.learning import BoltzmannTemperature, RisingDiscount
from bioavoid.systems.khepera_q.config import ACTIONS, COLLISION_SENSORS, IR_MAX
from bioavoid.systems.khepera_q.env import BAND, KheperaQEnv

__all__ = [
    "CONTROLLERS",
    "NEAR_M",
    "Controller",
    "LearnConfig",
    "LearnResult",
    "evaluate",
    "learn",
    "passes",
]


#: Distance (m) from the robot's centre to a wall within which a step counts as
#: passing it, for the patch and plain-wall distances of :func:`evaluate`.
NEAR_M = 0.12


@dataclass(frozen=True)
class Controller:
    """One of seed 002's controllers: the env's observation, reward table and maze
    look, the hidden layer's size and the input scale."""

    observation: str
    reward: str
    look: str
    hidden: int
    scale: float


#: Seed 002 §IV: A (IR avoidance), B (IR wall following), C (camera, 8 segments),
#: C64 (the 64 raw pixels the seed says fail), D (IR + camera through the fusion).
CONTROLLERS: dict[str, Controller] = {
    "A": Controller("ir", "A", "plain", 16, IR_MAX),
    "B": Controller("ir", "B", "plain", 16, IR_MAX),
    "C": Controller("segments", "C", "striped", 16, 255.0),
    "C64": Controller("camera", "C", "striped", 16, 255.0),
    "D": Controller("fused", "D", "patches", 32, IR_MAX),
}


@dataclass(frozen=True)
class LearnConfig:
    """The learning settings. The seed states none of the constants ("found by
    experience", §V.E); these defaults are choices, those of
    :class:`~bioavoid.systems.khepera_q.train.TrainConfig` and the shipped recipe."""

    controller: str = "A"
    steps: int = 150_000
    t0: float = 2.0
    t_min: float = 0.3
    beta: float = 0.9999
    gamma0: float = 0.1
    gamma_max: float = 0.95
    tau: float = 10_000.0
    lr: float = 0.02
    momentum: float = 0.0
    adaptive_lr: bool = False
    check_every: int = 2_500
    check_steps: int = 3_000
    min_forward_share: float = 0.5
    min_band_fraction: float = 0.6
    min_distance_m: float = 1.0
    maze_seed: int = 0
    seed: int = 0
    env_kwargs: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.controller not in CONTROLLERS:
            raise ValueError(
                f"controller: expected one of {tuple(CONTROLLERS)}, got {self.controller!r}"
            )
        for name in ("steps", "check_every", "check_steps"):
            if getattr(self, name) < 1:
                raise ValueError(f"{name}: must be >= 1, got {getattr(self, name)}")
        for name in ("min_forward_share", "min_band_fraction"):
            if not 0.0 <= getattr(self, name) <= 1.0:
                raise ValueError(f"{name}: must be in [0, 1], got {getattr(self, name)}")
        if not self.min_distance_m >= 0.0:
            raise ValueError(f"min_distance_m: must be ≥ 0, got {self.min_distance_m}")


@dataclass
class LearnResult:
    """The network, the step at which it first passed a check (None: never), the
    learning steps run, every check's evaluation, and the collisions per
    ``check_every`` learning steps."""

    network: QNetwork
    steps_to_learn: int | None
    steps_run: int
    checks: list[dict[str, Any]]
    collisions: list[int]


def _env(controller: Controller, maze_seed: int, extra: dict[str, Any]) -> KheperaQEnv:
    # ``extra`` may override the controller's look or reward table (the ablations).
    kwargs = {"look": controller.look, "reward": controller.reward, **extra}
    return KheperaQEnv(maze_seed=maze_seed, observation=controller.observation, **kwargs)


def evaluate(
    network: QNetwork,
    controller: str,
    *,
    maze_seed: int = 0,
    steps: int = 3000,
    seed: int = 0,
    look: str | None = None,
    record: bool = False,
    give_up: tuple[str, float] | None = None,
    env_kwargs: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """``steps`` greedy control steps from the start (a collision resets the robot
    there), and what they did: collisions, the share of each action, path length,
    the 10 cm cells of the arena visited, the share of steps with a front reading in
    B's 250–600 band, and of the collisions the share first seen on a lateral sensor
    (ds0 or ds5) rather than a front one.

    Near walls (the robot's centre within :data:`NEAR_M` of a wall or pillar), the
    mean distance at steps where the nearest wall point is on a black patch and at
    steps where it is not (the ``"patches"`` looks only; None where there were none).
    ``look`` paints the maze otherwise than the controller's own look (the IR
    controllers cannot see it). With ``record``, also the path (x, y a step), its
    pieces between resets and the collisions' positions.

    ``give_up = (criterion, share)`` (a learning check, :func:`passes`) ends the run
    as soon as it cannot pass: at the first collision, or once the steps left could
    no longer bring the forward share (``"forward"``) or the band fraction
    (``"band"``) to ``share``; ``steps`` is then the steps run and ``gave_up`` true.
    The shares are of the steps run."""
    c = CONTROLLERS[controller]
    extra = dict(env_kwargs or {})
    if look is not None:
        extra["look"] = look
    env = _env(c, maze_seed, extra)
    obs, info = env.reset(seed=seed)
    counts = np.zeros(len(ACTIONS), np.int64)
    collisions = side = band = 0
    distance = 0.0
    cells: set[tuple[int, int]] = set()
    sensors = list(COLLISION_SENSORS)
    near: dict[str, list[float]] = {"patch": [], "plain": []}
    path: list[tuple[float, float]] = [tuple(info["pose"][:2])]
    pieces: list[tuple[int, int]] = []
    piece_start = 0
    hits: list[tuple[float, float]] = []
    if give_up is not None and give_up[0] not in ("forward", "band"):
        raise ValueError(f"give_up: expected ('forward' or 'band', share), got {give_up!r}")
    need = 0 if give_up is None else math.ceil(give_up[1] * steps - 1e-9)
    gave_up = False
    run = 0
    for k in range(steps):
        if give_up is not None:
            have = counts[0] if give_up[0] == "forward" else band
            if collisions or have + (steps - k) < need:
                gave_up = True
                break
        run += 1
        a = network.greedy(obs / c.scale)
        counts[a] += 1
        obs, _, terminated, _, info = env.step(a)
        ir = info["ir"]
        band += bool(np.any((ir[sensors] >= BAND[0]) & (ir[sensors] <= BAND[1])))
        x, y, _ = info["pose"]
        path.append((float(x), float(y)))
        cells.add((int(np.floor(x * 10)), int(np.floor(y * 10))))
        wall = info["nearest_obstacle"]
        if wall < NEAR_M:
            # A patch lies 4 mm proud of its wall: the nearest wall point is on it
            # when the patch is (nearly) as near as the wall.
            near["patch" if info["nearest_patch"] <= wall + 0.005 else "plain"].append(wall)
        if terminated:
            collisions += 1
            hot = [k for k in sensors if ir[k] > 600]
            side += all(k in (0, 5) for k in hot)
            distance += info["distance"]
            hits.append((float(x), float(y)))
            obs, info = env.reset()
            pieces.append((piece_start, len(path)))
            path.append(tuple(info["pose"][:2]))
            piece_start = len(path) - 1
    pieces.append((piece_start, len(path)))
    distance += info["distance"]
    patches = env.look.startswith("patches")
    env.close()
    run = max(run, 1)
    out: dict[str, Any] = {
        "steps": run,
        "gave_up": gave_up,
        "collisions": collisions,
        "side_collision_share": side / collisions if collisions else None,
        "action_share": dict(zip(ACTIONS, (counts / run).round(4).tolist(), strict=True)),
        "distance_m": round(distance, 3),
        "cells_visited": len(cells),
        "band_fraction": round(band / run, 4),
        "near_patch_m": _mean(near["patch"]) if patches else None,
        "near_plain_m": _mean(near["plain"]) if patches else None,
        "near_patch_steps": len(near["patch"]),
        "near_plain_steps": len(near["plain"]),
    }
    if record:
        out["path"] = np.round(path, 4).tolist()
        out["segments"] = pieces
        out["collision_xy"] = hits
    return out


def _mean(values: list[float]) -> float | None:
    return round(float(np.mean(values)), 4) if values else None


def passes(
    evaluation: dict[str, Any],
    min_forward_share: float,
    min_band_fraction: float | None = None,
    min_distance_m: float = 0.0,
) -> bool:
    """The expected behaviour (step (x)): a whole run with no collision, and

    - moving: forward the greedy policy's choice on at least ``min_forward_share``
      of the steps (a robot that spins on the spot or circles in the open avoids
      everything); or, with ``min_band_fraction`` (wall following, controller B),
    - a front reading in B's 250–600 band on at least that share of the steps, with
      a path of at least ``min_distance_m`` (a robot spinning beside a wall keeps a
      reading in the band without following anything)."""
    if evaluation.get("gave_up") or evaluation["collisions"]:
        return False
    if min_band_fraction is not None:
        return bool(
            evaluation["band_fraction"] >= min_band_fraction
            and evaluation["distance_m"] >= min_distance_m
        )
    return bool(evaluation["action_share"]["forward"] >= min_forward_share)


def learn(config: LearnConfig, *, progress: Callable[[int], None] | None = None) -> LearnResult:
    """Seed 002 §IV's learning loop with ``config`` (module docstring)."""
    c = CONTROLLERS[config.controller]
    env = _env(c, config.maze_seed, config.env_kwargs)
    shape = env.observation_space.shape
    assert shape is not None  # a Box
    n_inputs = int(shape[0])
    net = QNetwork(n_inputs, c.hidden, len(ACTIONS), lr=config.lr, momentum=config.momentum,
                   adaptive_lr=config.adaptive_lr, seed=config.seed)  # fmt: skip
    temperature = BoltzmannTemperature(config.t0, config.t_min, config.beta)
    gamma = RisingDiscount(config.gamma0, config.gamma_max, config.tau)
    band = config.min_band_fraction if config.controller == "B" else None
    criterion = ("forward", config.min_forward_share) if band is None else ("band", band)
    obs, _ = env.reset(seed=config.seed)
    state = obs / c.scale
    action = net.select(state, temperature(0))
    checks: list[dict[str, Any]] = []
    collisions: list[int] = []
    count = 0
    learned: int | None = None
    t = -1
    for t in range(config.steps):
        obs, r, terminated, _, _ = env.step(action)
        nxt = np.asarray(obs, dtype=np.float64) / c.scale
        select_from = nxt
        if terminated:
            count += 1
            obs, _ = env.reset()
            select_from = np.asarray(obs, dtype=np.float64) / c.scale
        _, action = net.update_and_select(
            state, action, r, nxt, gamma(t), temperature(t + 1), terminal=terminated,
            select_state=select_from,
        )  # fmt: skip
        state = select_from
        if (t + 1) % config.check_every == 0:
            collisions.append(count)
            count = 0
            ev = evaluate(net, config.controller, maze_seed=config.maze_seed,
                          steps=config.check_steps, seed=config.seed + 1, give_up=criterion,
                          env_kwargs=config.env_kwargs)  # fmt: skip
            checks.append({"step": t + 1, **ev})
            if passes(ev, config.min_forward_share, band, config.min_distance_m):
                learned = t + 1
                break
        if progress is not None:
            progress(t)
    env.close()
    return LearnResult(net, learned, t + 1, checks, collisions)
