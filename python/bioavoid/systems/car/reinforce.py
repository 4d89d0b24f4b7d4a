"""REINFORCE for seed 003's LSTM policy (spec 003 §5), on :class:`bioavoid.Lstm`'s BPTT.

An episode is a rollout of the stochastic policy: at each step the class c ∈ {L, R}
is drawn from (P(L), P(R)) and the steering is sign(c)·|P(L) − P(R)| (the authors'
training-time action, spec 003 §3). The returns are the discounted rewards-to-go
G_t = Σ_j γ^j r_{t+j}. The policy gradient of step t is −G_t·∇log π(c_t | window_t),
which is :meth:`bioavoid.Lstm.loss_and_grad`'s cross-entropy gradient for the
window with the target row G_t·onehot(c_t) on its last step and zero rows before it
(the loss is a mean over the rows, so the gradient is scaled back by their count).

Updates (``update``):

- ``"per-step"`` (the authors' code): one Adam step per time step, each window
  evaluated with the weights the previous step left;
- ``"per-episode"``: the steps' gradients averaged, one Adam step an episode.

``baseline`` subtracts the episode's mean return from G_t and ``normalize`` divides
by its spread: standard variance reductions the authors' code does not have.

``"batch"`` (bioavoid's own preset, :func:`train_batched`): ``batch`` episodes run
side by side, each in its own seeded random scenario of ``conditions``
(:func:`~bioavoid.systems.car.scenario.random_scenario`), the policy evaluated on
all their windows at once; the returns normalised over the batch's steps (mean 0,
spread 1: a baseline and a scale); one Adam step a batch on the mean of the steps'
gradients. The state entries are multiplied by ``input_scale`` before the network
(folded into the input weights of the policy it returns, which therefore reads the
raw state vector).

Deviation from the authors' code, whatever the settings: their loss applies
PyTorch's ``CrossEntropyLoss`` (a log-softmax) to the softmax *probabilities*, a
double softmax whose gradient is compressed and fades as p saturates (spec 003 §5);
here the loss is the proper −log π.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from bioavoid._lstm import Lstm
from bioavoid.learning.bptt import adam_step
from bioavoid.systems.car.env import CarEnv
from bioavoid.systems.car.policy import STATE_SIZE, WINDOW
from bioavoid.systems.car.scenario import CONDITIONS, random_scenario

__all__ = [
    "UPDATES",
    "ReinforceConfig",
    "discounted_returns",
    "fold_input_scale",
    "rollout",
    "train_batched",
    "train_reinforce",
]

#: The update schemes of :class:`ReinforceConfig` (module docstring).
UPDATES = ("per-step", "per-episode", "batch")
#: The losses of :class:`ReinforceConfig` (``loss``).
LOSSES = ("log-prob", "authors")
#: The authors' constant loss factor α (spec 003 §5).
AUTHORS_LOSS_FACTOR = 0.0011
#: How ``"batch"`` turns returns into advantages (:class:`ReinforceConfig`).
ADVANTAGES = ("normalized", "linear")
#: The exploration schemes of :class:`ReinforceConfig`.
EXPLORATIONS = ("class", "gaussian")


@dataclass(frozen=True)
class ReinforceConfig:
    """The training settings; the defaults are the authors' (spec 003 §5)."""

    scenario: str = "ex_static_no_obs_success"
    preset: str = "authors"
    episodes: int = 8000
    time_limit: int = 250
    gamma: float = 0.95
    lr: float = 1e-5
    #: The per-step loss (``"per-step"``, ``"per-episode"``): ``"log-prob"``, the
    #: proper −G_t·log π(c_t), or ``"authors"``, their code's: PyTorch's
    #: cross-entropy applied to the softmax probabilities (a double softmax),
    #: times α/T (α = :data:`AUTHORS_LOSS_FACTOR`, T the episode's length).
    loss: str = "log-prob"
    update: str = "per-step"
    baseline: bool = False
    normalize: bool = False
    hidden: int = 36
    seed: int = 0
    #: The env's state mode and shaping term (None: the preset's state mode).
    state: str | None = None
    reward: str = "heading"
    #: The env's clearance penalty (None: none; :class:`CarEnv`'s Rewards).
    clearance_m: float | None = None
    #: Random scenarios of these conditions, one drawn per episode (``"batch"`` only;
    #: empty: ``scenario`` every episode).
    conditions: tuple[str, ...] = ()
    #: Episodes at the start that draw ``conditions[0]`` only (``"batch"``): a
    #: curriculum, the goal first and the obstacles after.
    warmup: int = 0
    #: Episodes between greedy validation checks (``"batch"``; 0: none): each check
    #: runs the policy on ``validate_starts`` seeded scenarios of each condition
    #: (seeds from :data:`~bioavoid.systems.car.evaluation.VALIDATION_SEED0`, apart
    #: from training and evaluation), and training returns the policy of the check
    #: with the most goals (the last of equals) instead of the last one.
    validate_every: int = 0
    validate_starts: int = 30
    #: Episodes per update (``"batch"``).
    batch: int = 1
    #: Per-entry factors of the state vector (``"batch"``); empty: all ones.
    input_scale: tuple[float, ...] = ()
    #: How a training step explores (``"batch"``): ``"class"`` (the authors': a class
    #: drawn from (P(L), P(R)), steering ±|P(L) − P(R)|) or ``"gaussian"`` (the
    #: steering P(L) − P(R) plus N(0, ``sigma``²) noise, clipped to [−1, 1]).
    exploration: str = "class"
    sigma: float = 0.3
    #: Weight of the entropy bonus β·H(π(·|window)) on the softmax (``"batch"``): keeps
    #: P(L), P(R) off saturation, where the Gaussian's gradient, ∝ P(L)·P(R), vanishes
    #: and a policy stuck at full lock circles for good.
    entropy: float = 0.0
    #: The learning rate at the last update (``"batch"``), reached linearly from
    #: ``lr`` (None: ``lr`` throughout).
    lr_end: float | None = None
    #: How a batch's returns become advantages (``"batch"``): ``"normalized"`` (less
    #: their mean) or ``"linear"`` (less a linear value baseline, fitted per batch).
    advantage: str = "normalized"

    def __post_init__(self) -> None:
        if self.update not in UPDATES:
            raise ValueError(f"update: expected one of {UPDATES}, got {self.update!r}")
        for c in self.conditions:
            if c not in CONDITIONS:
                raise ValueError(f"conditions: expected names from {CONDITIONS}, got {c!r}")
        if self.input_scale and (
            len(self.input_scale) != STATE_SIZE
            or not all(math.isfinite(x) for x in self.input_scale)
        ):
            raise ValueError(
                f"input_scale: expected {STATE_SIZE} finite factors, got {self.input_scale!r}"
            )
        if self.exploration not in EXPLORATIONS:
            raise ValueError(
                f"exploration: expected one of {EXPLORATIONS}, got {self.exploration!r}"
            )
        if not (math.isfinite(self.sigma) and self.sigma > 0):
            raise ValueError(f"sigma: must be > 0, got {self.sigma}")
        if not (math.isfinite(self.entropy) and self.entropy >= 0):
            raise ValueError(f"entropy: must be >= 0, got {self.entropy}")
        if self.update != "batch" and (
            self.conditions
            or self.input_scale
            or self.batch != 1
            or self.entropy
            or self.lr_end is not None
            or self.warmup
            or self.validate_every
        ):
            raise ValueError(
                "conditions, input_scale, batch, entropy, lr_end, warmup and validate_every: "
                "only with update='batch', "
                f"got update={self.update!r}"
            )
        if not 0.0 <= self.gamma <= 1.0:
            raise ValueError(f"gamma: must be in [0, 1], got {self.gamma}")
        if not self.lr > 0:
            raise ValueError(f"lr: must be > 0, got {self.lr}")
        if self.loss not in LOSSES:
            raise ValueError(f"loss: expected one of {LOSSES}, got {self.loss!r}")
        if self.loss == "authors" and self.update == "batch":
            raise ValueError("loss: 'authors' needs update 'per-step' or 'per-episode'")
        if self.advantage not in ADVANTAGES:
            raise ValueError(f"advantage: expected one of {ADVANTAGES}, got {self.advantage!r}")
        if self.lr_end is not None and not (math.isfinite(self.lr_end) and self.lr_end > 0):
            raise ValueError(f"lr_end: must be > 0, got {self.lr_end}")
        if self.clearance_m is not None and not (
            math.isfinite(self.clearance_m) and self.clearance_m > 2.0
        ):
            raise ValueError(f"clearance_m: must be > 2 m, got {self.clearance_m}")
        if self.validate_every and not self.conditions:
            raise ValueError("validate_every: needs conditions to draw validation scenarios of")
        if self.validate_every < 0 or self.validate_starts < 1:
            raise ValueError(
                "validate_every, validate_starts: must be >= 0 and >= 1, got "
                f"{self.validate_every} and {self.validate_starts}"
            )
        if self.warmup < 0:
            raise ValueError(f"warmup: must be >= 0, got {self.warmup}")
        for name in ("episodes", "time_limit", "hidden", "batch"):
            if getattr(self, name) < 1:
                raise ValueError(f"{name}: must be >= 1, got {getattr(self, name)}")


def discounted_returns(rewards: npt.ArrayLike, gamma: float) -> npt.NDArray[np.float64]:
    """G_t = Σ_j γ^j r_{t+j}, to the episode's end."""
    r = np.asarray(rewards, dtype=np.float64)
    out = np.empty_like(r)
    acc = 0.0
    for t in range(len(r) - 1, -1, -1):
        acc = r[t] + gamma * acc
        out[t] = acc
    return out


def double_softmax_row(p: npt.ArrayLike, c: int) -> npt.NDArray[np.float64]:
    """The target row y whose cross-entropy gradient (Σy)·p − y on the logits is the
    gradient of the authors' loss ℓ = −log softmax(p)_c (PyTorch's cross-entropy on
    the probabilities p = softmax(z)): ∂ℓ/∂z = (diag p − p pᵀ)(softmax(p) − e_c),
    which sums to zero, so y = −∂ℓ/∂z."""
    p = np.asarray(p, dtype=np.float64)
    q = np.exp(p - p.max())
    q /= q.sum()
    e = np.zeros_like(p)
    e[c] = 1.0
    jac = np.diag(p) - np.outer(p, p)
    out: npt.NDArray[np.float64] = -(jac @ (q - e))
    return out


def rollout(
    env: CarEnv, lstm: Lstm, rng: np.random.Generator | None
) -> tuple[list[npt.NDArray[np.float64]], list[int], list[float], dict[str, Any]]:
    """One episode: the windows the policy saw, the classes drawn (0 = L, 1 = R; the
    argmax when ``rng`` is None, with the deterministic steering P(L) − P(R)), the
    rewards and the last info."""
    obs, info = env.reset()
    states: deque[npt.NDArray[np.float64]] = deque(maxlen=WINDOW)
    windows, actions, rewards = [], [], []
    while True:
        states.append(np.asarray(obs, dtype=np.float64))
        window = np.array(states).reshape(-1, STATE_SIZE)
        p = lstm.forward_batch(window[None])[0, -1]
        gap = float(p[0] - p[1])
        if rng is None:
            c, steer = (0 if gap >= 0 else 1), gap
        else:
            c = 0 if rng.random() < p[0] else 1
            steer = abs(gap) if c == 0 else -abs(gap)
        obs, r, terminated, truncated, info = env.step(np.array([steer], np.float32))
        windows.append(window)
        actions.append(c)
        rewards.append(float(r))
        if terminated or truncated:
            return windows, actions, rewards, info


def train_reinforce(
    config: ReinforceConfig, *, progress: Callable[[int, dict[str, Any]], None] | None = None
) -> tuple[Lstm, list[dict[str, Any]]]:
    """Train a fresh 23-``hidden``-2 softmax LSTM from ``config.seed``; returns it and
    one record per episode (return, steps, outcome)."""
    rng = np.random.default_rng(config.seed)
    env = CarEnv(scenario=config.scenario, preset=config.preset, state=config.state,
                 time_limit=config.time_limit, reward=config.reward,
                 clearance_m=config.clearance_m)  # fmt: skip
    lstm = Lstm(STATE_SIZE, config.hidden, 2, head_activation="softmax", seed=config.seed)
    theta = lstm.parameters()
    m, v = np.zeros_like(theta), np.zeros_like(theta)
    k = 0
    history = []
    for episode in range(config.episodes):
        windows, actions, rewards, info = rollout(env, lstm, rng)
        g = discounted_returns(rewards, config.gamma)
        if config.baseline:
            g = g - g.mean()
        if config.normalize and g.std() > 0:
            g = g / g.std()
        scale = AUTHORS_LOSS_FACTOR / len(rewards) if config.loss == "authors" else 1.0
        targets = []
        for window, c, gt in zip(windows, actions, g, strict=True):
            y = np.zeros((len(window), 2))
            if config.loss == "authors":
                p = lstm.forward_batch(window[None])[0, -1]
                y[-1] = scale * gt * double_softmax_row(p, c)
            else:
                y[-1, c] = gt
            targets.append(y)
        if config.update == "per-step":
            for window, c, gt, y in zip(windows, actions, g, targets, strict=True):
                if config.loss == "authors":
                    # The row depends on p, which the previous step's update changed.
                    p = lstm.forward_batch(window[None])[0, -1]
                    y[-1] = scale * gt * double_softmax_row(p, c)
                _, grad = lstm.loss_and_grad([window], [y], loss="cross_entropy", parallel=False)
                k += 1
                adam_step(theta, grad * len(window), m, v, k, config.lr)
                lstm.set_parameters(theta)
        else:
            _, grad = lstm.loss_and_grad(windows, targets, loss="cross_entropy", parallel=False)
            rows = sum(len(w) for w in windows)
            k += 1
            adam_step(theta, grad * rows / len(windows), m, v, k, config.lr)
            lstm.set_parameters(theta)
        record = {"episode": episode, "return": float(sum(rewards)), "steps": len(rewards),
                  "outcome": info["outcome"]}  # fmt: skip
        history.append(record)
        if progress is not None:
            progress(episode, record)
    return lstm, history


def fold_input_scale(lstm: Lstm, scale: npt.ArrayLike) -> Lstm:
    """A copy of ``lstm`` that reads the raw state: the input weights' columns times
    ``scale`` (an LSTM's input enters only through W_ih·x)."""
    state = lstm.state_dict()
    state["weight_ih_l0"] = np.asarray(state["weight_ih_l0"]) * np.asarray(scale)[None, :]
    return Lstm.from_state_dict(state, lstm.head_activation)


def _envs(config: ReinforceConfig, first: int) -> list[CarEnv]:
    """The batch's envs: episode ``first + k``'s seeded random scenario, its condition
    cycling through ``conditions`` (``scenario`` every time when there are none)."""
    out = []
    for k in range(config.batch):
        e = first + k
        if config.conditions:
            condition = config.conditions[0 if e < config.warmup else e % len(config.conditions)]
            scenario: Any = random_scenario(condition, config.seed * 1_000_003 + e)
        else:
            scenario = config.scenario
        out.append(CarEnv(scenario=scenario, preset=config.preset, state=config.state,
                          time_limit=config.time_limit, reward=config.reward,
                          clearance_m=config.clearance_m))  # fmt: skip
    return out


_Rollouts = tuple[
    list[list[npt.NDArray[np.float64]]], list[list[int]], list[list[float]], list[dict[str, Any]]
]


def batched_rollout(
    envs: list[CarEnv],
    lstm: Lstm,
    rng: np.random.Generator | None,
    scale: npt.NDArray[np.float64],
    sigma: float | None = None,
) -> _Rollouts:
    """One episode in each env side by side, the policy evaluated on every running
    env's window at once; per env the (scaled) windows, the actions, rewards and last
    info, as :func:`rollout`, the info with ``path``: the (steps + 1, 3) poses x, y, θ
    from the reset on, ``probs``: the (steps, 2) P(L), P(R) of each step, and
    ``obstacles``: the obstacles' rows (:attr:`bioavoid.CarSim.obstacles`) at the end.
    The action of a step is its class (0 = L, 1 = R) or,
    with ``sigma`` (Gaussian exploration), the policy-gradient target row's weight
    for P(L) − P(R): (a − μ)/σ²·2·P(L)·P(R), a the noisy steering, μ = P(L) − P(R)."""
    n = len(envs)
    states: list[deque[npt.NDArray[np.float64]]] = [deque(maxlen=WINDOW) for _ in range(n)]
    windows: list[list[npt.NDArray[np.float64]]] = [[] for _ in range(n)]
    actions: list[list[int]] = [[] for _ in range(n)]
    rewards: list[list[float]] = [[] for _ in range(n)]
    infos: list[dict[str, Any]] = [{} for _ in range(n)]
    obs = []
    paths: list[list[npt.NDArray[np.float64]]] = []
    probs: list[list[npt.NDArray[np.float64]]] = [[] for _ in range(n)]
    for env in envs:
        o, info = env.reset()
        obs.append(o)
        paths.append([info["pose"]])
    running = list(range(n))
    while running:
        for k in running:
            states[k].append(np.asarray(obs[k], dtype=np.float64) * scale)
        batch = np.array([np.array(states[k]) for k in running])  # all one length
        p = lstm.forward_batch(batch)[:, -1]
        still = []
        for j, k in enumerate(running):
            gap = float(p[j, 0] - p[j, 1])
            if rng is None:
                c, steer = (0 if gap >= 0 else 1), gap
            elif sigma is not None:
                noisy = gap + sigma * float(rng.standard_normal())
                steer = min(1.0, max(-1.0, noisy))
                c = (noisy - gap) / sigma**2 * 2.0 * float(p[j, 0] * p[j, 1])  # type: ignore[assignment]
            else:
                c = 0 if rng.random() < p[j, 0] else 1
                steer = abs(gap) if c == 0 else -abs(gap)
            obs[k], r, terminated, truncated, info = envs[k].step(np.array([steer], np.float32))
            windows[k].append(batch[j])
            actions[k].append(c)
            rewards[k].append(float(r))
            paths[k].append(info["pose"])
            probs[k].append(p[j])
            if terminated or truncated:
                infos[k] = {
                    **info,
                    "path": np.array(paths[k]),
                    "probs": np.array(probs[k]),
                    "obstacles": envs[k].sim.obstacles,
                }
            else:
                still.append(k)
        running = still
    return windows, actions, rewards, infos


def baseline_features(
    windows: list[npt.NDArray[np.float64]], time_limit: int
) -> npt.NDArray[np.float64]:
    """The linear value baseline's features of an episode's steps (Duan et al. 2016's
    ``LinearFeatureBaseline``): the newest state s, s², the step's time t/T, (t/T)²,
    (t/T)³ and 1, a row a step."""
    s = np.array([w[-1] for w in windows])
    t = (np.arange(len(windows), dtype=np.float64) / time_limit)[:, None]
    return np.hstack([s, s * s, t, t**2, t**3, np.ones_like(t)])


def _advantages(
    config: ReinforceConfig,
    windows: list[list[npt.NDArray[np.float64]]],
    returns: list[npt.NDArray[np.float64]],
) -> list[npt.NDArray[np.float64]]:
    """The batch's advantages, normalised over its steps (mean 0, spread 1): the
    returns less their mean (``advantage="normalized"``) or less the linear value
    baseline fitted to them by least squares (``"linear"``)."""
    flat = np.concatenate(returns)
    # Residuals below this are round-off of a baseline that explains the returns:
    # normalising them would turn noise into advantages.
    floor = 1e-9 * max(1.0, float(np.abs(flat).max(initial=0.0)))
    if config.advantage == "linear":
        x = np.vstack([baseline_features(w, config.time_limit) for w in windows])
        coef = np.linalg.lstsq(x, flat, rcond=None)[0]  # least squares, min-norm
        flat = flat - x @ coef
    spread = flat.std()
    flat = (flat - flat.mean()) / spread if spread > floor else np.zeros_like(flat)
    out, start = [], 0
    for g in returns:
        out.append(flat[start : start + len(g)])
        start += len(g)
    return out


def _lr(config: ReinforceConfig, first: int) -> float:
    """The learning rate of the update whose batch starts at episode ``first``."""
    if config.lr_end is None:
        return config.lr
    done = first / max(1, config.episodes - config.batch)
    return config.lr + (config.lr_end - config.lr) * min(1.0, done)


def train_batched(
    config: ReinforceConfig, *, progress: Callable[[int, dict[str, Any]], None] | None = None
) -> tuple[Lstm, list[dict[str, Any]]]:
    """REINFORCE with ``update="batch"`` (module docstring) from ``config.seed``;
    returns the policy (reading the raw state) and one record per episode (return,
    steps, outcome, condition)."""
    if config.update != "batch":
        raise ValueError(f"update: train_batched needs 'batch', got {config.update!r}")
    rng = np.random.default_rng(config.seed)
    scale = np.asarray(config.input_scale or np.ones(STATE_SIZE), dtype=np.float64)
    lstm = Lstm(STATE_SIZE, config.hidden, 2, head_activation="softmax", seed=config.seed)
    theta = lstm.parameters()
    m, v = np.zeros_like(theta), np.zeros_like(theta)
    history: list[dict[str, Any]] = []
    best: tuple[int, npt.NDArray[np.float64], int] | None = None
    k = 0
    for first in range(0, config.episodes, config.batch):
        envs = _envs(config, first)
        sigma = config.sigma if config.exploration == "gaussian" else None
        windows, actions, rewards, infos = batched_rollout(envs, lstm, rng, scale, sigma)
        returns = [discounted_returns(r, config.gamma) for r in rewards]
        advantages = _advantages(config, windows, returns)
        inputs, targets = [], []
        for ws, cs, gs, info in zip(windows, actions, advantages, infos, strict=True):
            for w, c, advantage, p in zip(ws, cs, gs, info["probs"], strict=True):
                y = np.zeros((len(w), 2))
                if sigma is None:
                    y[-1, c] = advantage
                else:
                    # −A·∇ log N(a; μ, σ²) through μ = P(L) − P(R): the cross-entropy
                    # gradient (Σy)·p − y with the zero-sum row y = A·c·(1, −1).
                    y[-1] = (advantage * c, -advantage * c)
                if config.entropy:
                    # −β·H has the logit gradient β·p⊙(log p + H), zero-sum like the
                    # rows above: the target row −β·p⊙(log p + H).
                    logp = np.log(np.maximum(p, 1e-300))
                    y[-1] -= config.entropy * p * (logp - float(p @ logp))
                inputs.append(w)
                targets.append(y)
        _, grad = lstm.loss_and_grad(inputs, targets, loss="cross_entropy", parallel=False)
        rows = sum(len(w) for w in inputs)
        k += 1
        adam_step(theta, grad * rows / len(inputs), m, v, k, _lr(config, first))
        lstm.set_parameters(theta)
        done = min(first + config.batch, config.episodes)
        check = None
        if config.validate_every and (
            done // config.validate_every > first // config.validate_every
            or done == config.episodes
        ):
            check = _validate(config, fold_input_scale(lstm, scale), done)
            if best is None or check["goals"] >= best[0]:
                best = (check["goals"], theta.copy(), done)
            check["chosen_so_far"] = best[2]
        for j, (r, info) in enumerate(zip(rewards, infos, strict=True)):
            record = {"episode": first + j, "return": float(sum(r)), "steps": len(r),
                      "outcome": info["outcome"],
                      "condition": envs[j].scenario.name.split("-")[0]}  # fmt: skip
            if check is not None and j == len(rewards) - 1:
                record["validation"] = check
            history.append(record)
            if progress is not None:
                progress(first + j, record)
    if best is not None:
        lstm.set_parameters(best[1])
    return fold_input_scale(lstm, scale), history


def _validate(config: ReinforceConfig, policy: Lstm, episodes: int) -> dict[str, Any]:
    """A greedy validation check after ``episodes`` episodes: the goals on
    ``validate_starts`` validation scenarios of each condition."""
    from bioavoid.systems.car.evaluation import VALIDATION_SEED0, evaluate_policy

    env = {"preset": config.preset, "state": config.state, "reward": config.reward,
           "time_limit": config.time_limit}  # fmt: skip
    goals = {}
    for c in dict.fromkeys(config.conditions):
        counts, _ = evaluate_policy(policy, c, n=config.validate_starts, seed=config.seed,
                                    env_kwargs=env, seed0=VALIDATION_SEED0)  # fmt: skip
        goals[c] = counts["goal"]
    return {"episodes": episodes, "goals": sum(goals.values()), "by_condition": goals}
