"""Seed 003's outcome counting: circling by its definition on synthetic paths, the
counts and the Wilson interval, and the greedy evaluation on seeded scenarios."""

from __future__ import annotations

import math

import numpy as np
import pytest
from bioavoid import Lstm
from bioavoid.evaluation.stats import wilson_interval
from bioavoid.systems.car.evaluation import count_outcomes, evaluate_policy, is_circling


def _circle(steps, radius, turns, start=(50.0, 25.0)):
    t = np.linspace(0.0, 2 * math.pi * turns, steps + 1)
    x = start[0] + radius * np.sin(t)
    y = start[1] - radius * np.cos(t)
    theta = np.mod(t, 2 * math.pi)
    return np.stack([x, y, theta], axis=1)


def test_a_tight_circle_of_more_than_one_turn_is_circling():
    assert is_circling(_circle(150, 5.0, 1.6))


def test_less_than_a_full_turn_or_a_wide_drift_is_not():
    assert not is_circling(_circle(150, 5.0, 0.9))  # 0.6 of a turn in the last 100 steps
    straight = np.stack([np.linspace(0, 80, 151), np.full(151, 25.0), np.zeros(151)], axis=1)
    assert not is_circling(straight)
    spiral = _circle(150, 5.0, 1.6)
    spiral[:, 0] += np.linspace(0, 60, 151)  # turning while travelling 40 m in the window
    assert not is_circling(spiral)
    assert not is_circling(_circle(80, 2.0, 3.0))  # shorter than the 100-step window


def test_the_turn_is_counted_in_one_sense_only():
    wiggle = _circle(150, 5.0, 1.6)
    wiggle[:, 2] = np.mod(0.5 * np.sin(np.arange(151)), 2 * math.pi)  # back and forth
    assert not is_circling(wiggle)


def test_bad_paths_raise():
    with pytest.raises(ValueError, match="path"):
        is_circling(np.zeros((200, 2)))


def test_counts_and_the_wilson_interval():
    infos = [
        {"outcome": "goal", "path": _circle(50, 5, 0.2)},
        {"outcome": "goal", "path": _circle(50, 5, 0.2)},
        {"outcome": "timeout", "path": _circle(300, 4, 4.0)},
        {"outcome": "collision", "path": _circle(30, 5, 0.1)},
    ]
    c = count_outcomes(infos)
    assert (c["n"], c["goal"], c["collision"], c["timeout"], c["circling"]) == (4, 2, 1, 1, 1)
    assert c["goal_share"] == 0.5
    assert c["goal_ci95"] == pytest.approx(list(wilson_interval(2, 4)))


def test_the_evaluation_is_seeded_and_runs_on_both_engines():
    lstm = Lstm(23, 6, 2, head_activation="softmax", seed=3)
    kw = {"preset": "paper", "state": "steering", "time_limit": 30}
    a, infos = evaluate_policy(lstm, "static", n=3, env_kwargs=kw)
    b, _ = evaluate_policy(lstm, "static", n=3, env_kwargs=kw, batch=2)
    assert a == b and a["n"] == 3 and sum(a[o] for o in ("goal", "collision", "timeout")) == 3
    _, others = evaluate_policy(lstm, "static", n=3, seed=1, env_kwargs=kw)
    starts = [tuple(i["path"][0, :2]) for i in infos]
    assert len(set(starts)) == 3 and starts != [tuple(i["path"][0, :2]) for i in others]
    assert all(len(i["path"]) == i["step"] + 1 for i in infos)
    m, m_infos = evaluate_policy(lstm, "static", n=3, engine="mujoco", env_kwargs=kw)
    assert m == a  # the same kinematics; the rangefinders read the ray cast's ranges
    np.testing.assert_allclose(m_infos[0]["path"], infos[0]["path"], atol=1e-9)
    with pytest.raises(ValueError, match="condition"):
        evaluate_policy(lstm, "maze")
    with pytest.raises(ValueError, match="engine"):
        evaluate_policy(lstm, "open", engine="bullet")
