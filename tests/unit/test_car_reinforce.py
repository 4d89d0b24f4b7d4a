"""Seed 003's REINFORCE: discounted returns, the policy gradient built from
Lstm.loss_and_grad's target rows against finite differences of −Σ G_t log π(c_t),
seeded rollouts, and bad settings."""

from __future__ import annotations

import numpy as np
import pytest
from bioavoid import Lstm
from bioavoid.systems.car.env import CarEnv
from bioavoid.systems.car.reinforce import (
    ReinforceConfig,
    batched_rollout,
    discounted_returns,
    fold_input_scale,
    rollout,
    train_batched,
    train_reinforce,
)
from bioavoid.systems.car.scenario import random_scenario


def test_discounted_returns_by_hand():
    np.testing.assert_allclose(discounted_returns([1, 0, 0, 10], 0.5), [2.25, 2.5, 5.0, 10.0])
    np.testing.assert_allclose(discounted_returns([3.0], 0.95), [3.0])
    np.testing.assert_allclose(discounted_returns([1, 1, 1], 1.0), [3, 2, 1])


def _objective(lstm, theta, windows, actions, returns):
    lstm.set_parameters(theta)
    total = 0.0
    for w, c, g in zip(windows, actions, returns, strict=True):
        p = lstm.forward_batch(w[None])[0, -1]
        total -= g * np.log(p[c])
    return total


def test_the_target_rows_give_the_policy_gradient():
    rng = np.random.default_rng(1)
    lstm = Lstm(23, 6, 2, head_activation="softmax", seed=3)
    windows = [rng.uniform(0, 1, (n, 23)) for n in (1, 3, 5, 5)]
    actions = [0, 1, 1, 0]
    returns = np.array([2.0, -1.5, 0.7, -3.0])
    grad = np.zeros(lstm.n_parameters)
    for w, c, g in zip(windows, actions, returns, strict=True):
        y = np.zeros((len(w), 2))
        y[-1, c] = g
        _, gr = lstm.loss_and_grad([w], [y], loss="cross_entropy", parallel=False)
        grad += gr * len(w)  # the loss is a mean over the window's rows
    theta = lstm.parameters()
    eps = 1e-6
    idx = rng.choice(lstm.n_parameters, 40, replace=False)
    for i in idx:
        up, down = theta.copy(), theta.copy()
        up[i] += eps
        down[i] -= eps
        fd = (_objective(lstm, up, windows, actions, returns)
              - _objective(lstm, down, windows, actions, returns)) / (2 * eps)  # fmt: skip
        assert grad[i] == pytest.approx(fd, rel=1e-5, abs=1e-8)


def test_rollouts_are_seeded_and_the_greedy_one_is_deterministic():
    env = CarEnv(time_limit=30)
    lstm = Lstm(23, 8, 2, head_activation="softmax", seed=0)
    a = rollout(env, lstm, np.random.default_rng(5))
    b = rollout(env, lstm, np.random.default_rng(5))
    assert a[1] == b[1] and a[2] == b[2]
    g1, g2 = rollout(env, lstm, None), rollout(env, lstm, None)
    assert g1[1] == g2[1] and len(g1[0]) == len(g1[1]) == len(g1[2])
    assert all(len(w) == min(t + 1, 5) for t, w in enumerate(a[0]))


def test_training_is_seeded_and_moves_the_weights():
    cfg = ReinforceConfig(episodes=3, time_limit=20, hidden=8, lr=1e-3)
    net1, h1 = train_reinforce(cfg)
    net2, h2 = train_reinforce(cfg)
    np.testing.assert_array_equal(net1.parameters(), net2.parameters())
    assert h1 == h2 and len(h1) == 3
    fresh = Lstm(23, 8, 2, head_activation="softmax", seed=0)
    assert not np.array_equal(fresh.parameters(), net1.parameters())
    per_episode, _ = train_reinforce(
        ReinforceConfig(episodes=3, time_limit=20, hidden=8, lr=1e-3, update="per-episode")
    )
    assert not np.array_equal(per_episode.parameters(), net1.parameters())


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"update": "minibatch"}, "update"),
        ({"gamma": 1.5}, "gamma"),
        ({"conditions": ("open",)}, "update='batch'"),
        ({"update": "batch", "conditions": ("maze",)}, "conditions"),
        ({"update": "batch", "input_scale": (1.0,) * 22}, "input_scale"),
        ({"update": "batch", "exploration": "epsilon"}, "exploration"),
        ({"update": "batch", "sigma": 0.0}, "sigma"),
        ({"update": "batch", "batch": 0}, "batch"),
        ({"lr": 0.0}, "lr"),
        ({"episodes": 0}, "episodes"),
    ],  # fmt: skip
)
def test_bad_settings_raise(kwargs, match):
    with pytest.raises(ValueError, match=match):
        ReinforceConfig(**kwargs)


def _gaussian_objective(lstm, theta, windows, steers, advantages, sigma):
    lstm.set_parameters(theta)
    total = 0.0
    for w, a, g in zip(windows, steers, advantages, strict=True):
        p = lstm.forward_batch(w[None])[0, -1]
        total += g * -((a - (p[0] - p[1])) ** 2) / (2 * sigma**2)
    return total


def test_the_gaussian_target_rows_give_its_policy_gradient():
    rng = np.random.default_rng(4)
    lstm = Lstm(23, 6, 2, head_activation="softmax", seed=2)
    sigma = 0.3
    windows = [rng.uniform(0, 1, (n, 23)) for n in (1, 4, 5)]
    advantages = np.array([1.2, -0.8, 2.1])
    steers, rows = [], []
    for w, g in zip(windows, advantages, strict=True):
        p = lstm.forward_batch(w[None])[0, -1]
        mu = p[0] - p[1]
        a = mu + sigma * rng.standard_normal()
        c = (a - mu) / sigma**2 * 2 * p[0] * p[1]  # batched_rollout's action weight
        y = np.zeros((len(w), 2))
        y[-1] = (g * c, -g * c)
        steers.append(a)
        rows.append(y)
    _, grad = lstm.loss_and_grad(windows, rows, loss="cross_entropy", parallel=False)
    grad *= sum(len(w) for w in windows)
    theta = lstm.parameters()
    eps = 1e-6
    for i in rng.choice(lstm.n_parameters, 30, replace=False):
        up, down = theta.copy(), theta.copy()
        up[i] += eps
        down[i] -= eps
        args = (windows, steers, advantages, sigma)
        fd = (_gaussian_objective(lstm, up, *args)
              - _gaussian_objective(lstm, down, *args)) / (2 * eps)  # fmt: skip
        assert -grad[i] == pytest.approx(fd, rel=1e-5, abs=1e-9)


def test_a_folded_input_scale_reads_the_raw_state_as_the_scaled_net_did():
    rng = np.random.default_rng(0)
    lstm = Lstm(23, 7, 2, head_activation="softmax", seed=1)
    scale = rng.uniform(-2, 2, 23)
    scale[20:] = 0.0
    x = rng.uniform(-50, 50, (3, 5, 23))
    folded = fold_input_scale(lstm, scale)
    np.testing.assert_allclose(folded.forward_batch(x), lstm.forward_batch(x * scale), atol=1e-12)
    assert folded.head_activation == "softmax"


def test_batched_rollouts_run_each_env_as_alone():
    lstm = Lstm(23, 8, 2, head_activation="softmax", seed=0)
    scenarios = [random_scenario(c, 7) for c in ("open", "static", "moving")]
    envs = [CarEnv(scenario=s, preset="paper", time_limit=40) for s in scenarios]
    windows, actions, rewards, infos = batched_rollout(envs, lstm, None, np.ones(23))
    for k, s in enumerate(scenarios):
        alone = rollout(CarEnv(scenario=s, preset="paper", time_limit=40), lstm, None)
        assert actions[k] == alone[1] and rewards[k] == alone[2]
        assert infos[k]["outcome"] == alone[3]["outcome"]
        np.testing.assert_array_equal(windows[k][-1], alone[0][-1])


def test_batched_training_is_seeded_and_records_each_episodes_condition():
    cfg = ReinforceConfig(update="batch", preset="paper", state="steering", reward="distance",
                          conditions=("open", "moving"), batch=3, episodes=6, time_limit=15,
                          hidden=8, lr=1e-3, exploration="gaussian")  # fmt: skip
    net1, h1 = train_batched(cfg)
    net2, h2 = train_batched(cfg)
    np.testing.assert_array_equal(net1.parameters(), net2.parameters())
    assert h1 == h2 and [r["condition"] for r in h1] == ["open", "moving"] * 3
    fresh = Lstm(23, 8, 2, head_activation="softmax", seed=0)
    assert not np.array_equal(fresh.parameters(), net1.parameters())
    other, _ = train_batched(ReinforceConfig(**{**cfg.__dict__, "seed": 1}))
    assert not np.array_equal(other.parameters(), net1.parameters())
    with pytest.raises(ValueError, match="update"):
        train_batched(ReinforceConfig())
