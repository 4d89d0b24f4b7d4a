"""Seed 003's REINFORCE beyond the authors' basics: their loss (cross-entropy on the
probabilities, a double softmax) and the entropy bonus as target rows, each against
finite differences of a NumPy objective; the linear value baseline; the learning
rate schedule; and bioavoid's recipe type (``bioavoid train car``)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from bioavoid import Lstm
from bioavoid.config import load_config
from bioavoid.errors import ConfigError
from bioavoid.systems.car.reinforce import (
    AUTHORS_LOSS_FACTOR,
    ReinforceConfig,
    _advantages,
    _lr,
    baseline_features,
    double_softmax_row,
    train_reinforce,
)
from bioavoid.systems.car.train import RECIPES, TrainConfig, reinforce_config


def _fd(fn, theta, i, eps=1e-6):
    up, down = theta.copy(), theta.copy()
    up[i] += eps
    down[i] -= eps
    return (fn(up) - fn(down)) / (2 * eps)


def _grad_of_rows(lstm, windows, rows):
    _, grad = lstm.loss_and_grad(windows, rows, loss="cross_entropy", parallel=False)
    return grad * sum(len(w) for w in windows)  # the loss is a mean over the rows


def test_the_authors_loss_row_gives_the_gradient_of_their_double_softmax():
    rng = np.random.default_rng(7)
    lstm = Lstm(23, 6, 2, head_activation="softmax", seed=5)
    windows = [rng.uniform(0, 1, (n, 23)) for n in (2, 5, 5)]
    actions, returns = [1, 0, 1], [1.5, -2.0, 0.4]

    def objective(theta):
        lstm.set_parameters(theta)
        total = 0.0
        for w, c, g in zip(windows, actions, returns, strict=True):
            p = lstm.forward_batch(w[None])[0, -1]
            # torch.nn.CrossEntropyLoss applied to the probabilities p.
            total += g * (np.log(np.exp(p).sum()) - p[c])
        return total

    theta = lstm.parameters()
    rows = []
    for w, c, g in zip(windows, actions, returns, strict=True):
        y = np.zeros((len(w), 2))
        y[-1] = g * double_softmax_row(lstm.forward_batch(w[None])[0, -1], c)
        rows.append(y)
    grad = _grad_of_rows(lstm, windows, rows)
    for i in rng.choice(lstm.n_parameters, 30, replace=False):
        assert grad[i] == pytest.approx(_fd(objective, theta, i), rel=1e-5, abs=1e-10)
    lstm.set_parameters(theta)


def test_the_double_softmax_row_sums_to_zero_and_fades_as_p_saturates():
    for p0 in (0.5, 0.9, 0.999):
        row = double_softmax_row([p0, 1 - p0], 0)
        assert row.sum() == pytest.approx(0.0, abs=1e-15)
    mid = np.abs(double_softmax_row([0.5, 0.5], 0)).max()
    high = np.abs(double_softmax_row([0.999, 0.001], 1)).max()
    assert high < mid / 50  # the compressed gradient the spec describes
    # Raising the sampled class's probability lowers the loss: the row points that way.
    assert double_softmax_row([0.5, 0.5], 0)[0] > 0


def test_the_entropy_row_is_the_gradient_of_the_entropy_bonus():
    rng = np.random.default_rng(3)
    lstm = Lstm(23, 5, 2, head_activation="softmax", seed=1)
    windows = [rng.uniform(0, 1, (n, 23)) for n in (3, 5)]
    beta = 0.7

    def neg_entropy(theta):
        lstm.set_parameters(theta)
        total = 0.0
        for w in windows:
            p = lstm.forward_batch(w[None])[0, -1]
            total += beta * float(p @ np.log(p))
        return total

    theta = lstm.parameters()
    rows = []
    for w in windows:
        p = lstm.forward_batch(w[None])[0, -1]
        logp = np.log(p)
        y = np.zeros((len(w), 2))
        y[-1] -= beta * p * (logp - float(p @ logp))  # train_batched's row
        rows.append(y)
    grad = _grad_of_rows(lstm, windows, rows)
    for i in rng.choice(lstm.n_parameters, 25, replace=False):
        assert grad[i] == pytest.approx(_fd(neg_entropy, theta, i), rel=1e-5, abs=1e-10)
    lstm.set_parameters(theta)


def test_the_linear_baseline_removes_returns_it_can_express():
    rng = np.random.default_rng(0)
    windows = [[rng.uniform(0, 1, (5, 23)) for _ in range(n)] for n in (40, 60)]
    coef = rng.normal(size=23)
    returns = [np.array([w[-1] @ coef for w in ws]) for ws in windows]
    linear = ReinforceConfig(update="batch", advantage="linear", time_limit=100)
    got = _advantages(linear, windows, returns)
    assert [len(a) for a in got] == [40, 60]
    assert np.abs(np.concatenate(got)).max() < 1e-9  # nothing left to normalise: zeros
    plain = _advantages(ReinforceConfig(update="batch"), windows, returns)
    flat = np.concatenate(plain)
    assert flat.mean() == pytest.approx(0.0, abs=1e-12)
    assert flat.std() == pytest.approx(1.0)
    np.testing.assert_allclose(flat, (np.concatenate(returns) - np.concatenate(returns).mean())
                               / np.concatenate(returns).std())  # fmt: skip


def test_baseline_features_are_the_state_its_square_and_time():
    windows = [np.full((5, 23), float(t)) for t in range(4)]
    x = baseline_features(windows, 10)
    assert x.shape == (4, 23 + 23 + 4)
    np.testing.assert_array_equal(x[:, 0], [0, 1, 2, 3])
    np.testing.assert_array_equal(x[:, 23], [0, 1, 4, 9])
    np.testing.assert_allclose(x[:, 46], [0, 0.1, 0.2, 0.3])
    np.testing.assert_allclose(x[:, 48], np.array([0, 0.1, 0.2, 0.3]) ** 3)
    np.testing.assert_array_equal(x[:, 49], 1.0)


def test_the_learning_rate_falls_linearly_to_lr_end():
    config = ReinforceConfig(update="batch", episodes=100, batch=10, lr=1e-3, lr_end=1e-4)
    assert _lr(config, 0) == pytest.approx(1e-3)
    assert _lr(config, 90) == pytest.approx(1e-4)  # the last batch
    assert _lr(config, 45) == pytest.approx(5.5e-4)
    assert _lr(ReinforceConfig(update="batch", lr=2e-3), 50) == 2e-3


def test_the_authors_loss_trains_and_differs_from_the_log_prob():
    kw = {"episodes": 3, "time_limit": 15, "seed": 4}
    a, ha = train_reinforce(ReinforceConfig(loss="authors", **kw))
    b, hb = train_reinforce(ReinforceConfig(**kw))
    fresh = Lstm(23, 36, 2, head_activation="softmax", seed=4).parameters()
    assert not np.array_equal(a.parameters(), fresh)
    assert not np.allclose(a.parameters(), b.parameters())
    again, _ = train_reinforce(ReinforceConfig(loss="authors", **kw))
    np.testing.assert_array_equal(a.parameters(), again.parameters())
    assert AUTHORS_LOSS_FACTOR == 0.0011


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"loss": "hinge"}, "loss"),
        ({"loss": "authors", "update": "batch"}, "loss"),
        ({"update": "batch", "advantage": "gae"}, "advantage"),
        ({"update": "batch", "lr_end": 0.0}, "lr_end"),
        ({"lr_end": 1e-4}, "lr_end"),
        ({"update": "batch", "entropy": -0.1}, "entropy"),
        ({"entropy": 0.1}, "entropy"),
    ],
)
def test_bad_new_settings_raise_naming_them(kwargs, match):
    with pytest.raises(ValueError, match=match):
        ReinforceConfig(**kwargs)


def test_the_recipe_type_maps_onto_the_reinforce_settings_and_names_bad_fields():
    config = TrainConfig()
    rc = reinforce_config(config, 3)
    assert rc.seed == 3 and rc.gamma == config.gamma and rc.update == "per-step"
    for field in dataclasses.fields(rc):
        if field.name != "seed":
            assert hasattr(config, field.name), field.name  # every setting is in a recipe
    bad = [
        ({"gamma": 1.5}, "gamma"),
        ({"seeds": 0}, "seeds"),
        ({"name": "a b"}, "name"),
        ({"update": "batch", "loss": "authors"}, "loss"),
        ({"conditions": ("rain",)}, "conditions"),
    ]
    for kwargs, name in bad:
        with pytest.raises(ConfigError) as info:
            TrainConfig(**kwargs)
        assert info.value.field == name


@pytest.mark.parametrize("name", RECIPES)
def test_the_shipped_recipes_load(name):
    from importlib import resources

    path = resources.files("bioavoid") / "systems" / "car" / "recipes" / f"{name}.toml"
    config = load_config(TrainConfig, str(path), "car")
    assert config.name == name
    reinforce_config(config, 0)


def test_training_returns_the_policy_of_the_best_validation_check(monkeypatch):
    import bioavoid.systems.car.reinforce as reinforce

    kw = {"update": "batch", "conditions": ("open",), "batch": 2, "time_limit": 20,
          "exploration": "gaussian", "seed": 2}  # fmt: skip
    first_half, _ = reinforce.train_batched(ReinforceConfig(episodes=4, **kw))
    last, _ = reinforce.train_batched(ReinforceConfig(episodes=8, **kw))
    goals = iter([5, 3])  # the check after 4 episodes beats the one after 8

    def fake(config, policy, episodes):
        return {"episodes": episodes, "goals": next(goals), "by_condition": {}}

    monkeypatch.setattr(reinforce, "_validate", fake)
    picked, history = reinforce.train_batched(ReinforceConfig(episodes=8, validate_every=4, **kw))
    np.testing.assert_array_equal(picked.parameters(), first_half.parameters())
    assert not np.array_equal(picked.parameters(), last.parameters())
    checks = [r["validation"] for r in history if "validation" in r]
    assert [c["episodes"] for c in checks] == [4, 8]
    assert [c["chosen_so_far"] for c in checks] == [4, 4]
    assert history[3]["validation"]["goals"] == 5 and "validation" not in history[4]


def test_a_validation_check_counts_greedy_goals_on_its_own_scenarios():
    from bioavoid.systems.car.evaluation import VALIDATION_SEED0, evaluate_policy
    from bioavoid.systems.car.reinforce import _validate

    lstm = Lstm(23, 36, 2, head_activation="softmax", seed=1)
    config = ReinforceConfig(update="batch", conditions=("open", "static", "open"),
                             validate_every=10, validate_starts=3, time_limit=30,
                             preset="paper", seed=4)  # fmt: skip
    check = _validate(config, lstm, 10)
    assert list(check["by_condition"]) == ["open", "static"]
    env = {"preset": "paper", "state": None, "reward": "heading", "time_limit": 30}
    expected = evaluate_policy(lstm, "static", n=3, seed=4, env_kwargs=env, seed0=VALIDATION_SEED0)
    assert check["by_condition"]["static"] == expected[0]["goal"]
    assert check["goals"] == sum(check["by_condition"].values())
    with pytest.raises(ValueError, match="validate_every"):
        ReinforceConfig(update="batch", validate_every=5)
