"""Seed 003's car on the kinematic engine: the authors' policies replayed on their
figure scenarios give the outcomes spec 003 §6 lists, Gymnasium's checker passes,
the state vector's layout, and bad arguments."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from bioavoid._core import CarSim
from bioavoid.systems.car.env import CarEnv
from bioavoid.systems.car.policy import WindowPolicy, authors_policy
from gymnasium.utils.env_checker import check_env

#: Spec 003 §6: scenario, weights, outcome, steps (the report's Figs. 4–7 and more).
REPLAYS = [
    ("ex_static_no_obs_success", "static_starting", "goal", 43, 2),
    ("ex_static_obs_success", "static_starting", "goal", 72, 3),
    ("ex_static_obs_fail", "static_starting", "collision", None, 0),
    ("ex_dynamic_obstacle_success", "dynamic_obs", "goal", 43, 2),
    ("ex_dynamic_obstacle_fail", "dynamic_obs", "collision", None, 0),
    ("static_180_goal_right", "static_starting", "timeout", 1000, 0),
]


def _replay(scenario, weights, time_limit=1000):
    env = CarEnv(scenario=scenario, time_limit=time_limit)
    policy = WindowPolicy(authors_policy(weights))
    obs, _ = env.reset()
    path = []
    while True:
        p_left, p_right = policy.step(obs)
        obs, _, terminated, truncated, info = env.step(np.array([p_left - p_right], np.float32))
        path.append(info["pose"][:2])
        if terminated or truncated:
            return info, np.array(path)


@pytest.mark.parametrize(("scenario", "weights", "outcome", "steps", "tol"), REPLAYS)
def test_the_authors_policies_replay_as_the_spec_lists(scenario, weights, outcome, steps, tol):
    info, path = _replay(scenario, weights)
    assert info["outcome"] == outcome
    if steps is not None:
        assert abs(info["step"] - steps) <= tol
    if outcome == "timeout":  # the "local minimum": circling in x 63-80, y 10-30
        late = path[-500:]
        assert late[:, 0].min() > 60 and late[:, 0].max() < 82
        assert late[:, 1].min() > 8 and late[:, 1].max() < 32


def test_gymnasiums_env_checker_passes():
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=".*render.*")
        check_env(CarEnv(), skip_render_check=True)


def test_the_state_vector_and_its_one_step_lag():
    env = CarEnv(scenario="static_obstacle")  # starts at (10, 20) heading east at 5 m/s
    obs, _ = env.reset()
    assert obs.shape == (23,) and obs.dtype == np.float32
    ranges = env.sim.ranges
    np.testing.assert_allclose(obs[:18], ranges / 15, rtol=1e-6)
    assert obs[0] == obs[17]  # beam 17 repeats beam 0
    # Goal terms from the start pose (the reset's update moved the car 0.5 m).
    assert obs[18] == pytest.approx(math.hypot(80 - 10, 30 - 20), rel=1e-6)
    assert obs[19] == pytest.approx(math.degrees(math.atan2(10, 70)), rel=1e-5)
    assert obs[20] == pytest.approx(10.5) and obs[21] == pytest.approx(20.0)
    before = env.sim.state.copy()
    obs, *_ = env.step(np.array([0.0], np.float32))
    assert obs[18] == pytest.approx(math.hypot(80 - before[0], 30 - before[1]), rel=1e-6)
    clean = CarEnv(scenario="static_obstacle", state="clean")
    cobs, _ = clean.reset()
    now = clean.sim.state
    assert cobs[18] == pytest.approx(math.hypot(80 - now[0], 30 - now[1]), rel=1e-6)


def test_clean_angles_are_wrapped_and_authors_angles_are_not():
    env = CarEnv(scenario="static_obstacle", state="clean")
    env.reset()
    env.sim.set_state(np.array([50.0, 10.0, math.radians(350.0), 0.0, 5.0]))
    # Goal bearing 10° from (50, 10) to (80, 30)? No: atan2(20, 30) = 33.7°.
    assert env._goal_terms(env.sim.state)[1] == pytest.approx(33.69 + 10.0, abs=0.01)
    authors = CarSim.goal_bearing(50.0, 10.0, math.radians(350.0), (80.0, 30.0))
    assert authors == pytest.approx(33.69 - 350.0, abs=0.01)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"preset": "fast"}, "preset"),
        ({"state": "raw"}, "state"),
        ({"time_limit": 0}, "time_limit"),
        ({"scenario": "nowhere"}, "name"),
        ({"render_mode": "rgb_array"}, "render_mode"),
        ({"paper_speed": -1.0}, "paper_speed"),
        ({"reward": "progress"}, "reward"),
    ],
)
def test_bad_arguments_raise(kwargs, match):
    with pytest.raises(ValueError, match=match):
        CarEnv(**kwargs)


def test_bad_actions_raise_and_the_paper_preset_moves_at_constant_speed():
    env = CarEnv(preset="paper")
    env.reset()
    for bad in (np.array([1.5], np.float32), np.array([np.nan], np.float32), np.zeros(2)):
        with pytest.raises(ValueError, match="action"):
            env.step(bad)
    speeds = [env.step(np.array([0.3], np.float32))[4]["speed"] for _ in range(20)]
    assert speeds == [5.0] * 20


def test_the_distance_reward_pays_the_approach_and_the_heading_reward_does_not():
    # Heading east at 5 m/s from (10, 20) towards the goal (80, 30): 0.5 m a step.
    env = CarEnv(scenario="static_obstacle", preset="paper", reward="distance")
    ref = CarEnv(scenario="static_obstacle", preset="paper")
    env.reset()
    ref.reset()
    before = env.sim.state.copy()
    _, reward, *_ = env.step(np.array([0.0], np.float32))
    _, ref_reward, *_ = ref.step(np.array([0.0], np.float32))
    after = env.sim.state
    approach = math.hypot(80 - before[0], 30 - before[1]) - math.hypot(80 - after[0], 30 - after[1])
    obstacle = ref_reward - CarSim.heading_term(ref._goal_terms(before)[1], 0.0)
    assert reward == pytest.approx(0.2 * approach + obstacle, abs=1e-12)
    assert approach > 0.45 and abs(ref_reward) < 0.01


def test_the_steering_state_replaces_the_pose_with_phi_and_the_goal_angles_sine_and_cosine():
    env = CarEnv(scenario="static_obstacle", preset="paper", state="steering")
    env.reset()
    for _ in range(4):
        obs, *_ = env.step(np.array([1.0], np.float32))  # 5° of steering a step
    x, y, theta, phi, _ = env.sim.state
    assert phi == pytest.approx(math.radians(20.0))
    assert obs[20] == pytest.approx(20.0 / 45.0, rel=1e-6)
    angle = math.radians(obs[19])
    assert -math.pi < angle <= math.pi
    assert (obs[21], obs[22]) == pytest.approx((math.sin(angle), math.cos(angle)), abs=1e-6)
    clean = CarEnv(scenario="static_obstacle", preset="paper", state="clean")
    clean.reset()
    for _ in range(4):
        cobs, *_ = clean.step(np.array([1.0], np.float32))
    np.testing.assert_array_equal(cobs[:20], obs[:20])
    assert (cobs[20], cobs[21]) == pytest.approx((x, y))


def test_the_clearance_penalty_grows_inside_the_clearance_and_never_changes_the_outcome():
    from bioavoid.systems.car.env import CLEARANCE_PENALTY, clearance_shortfall

    assert clearance_shortfall(6.0, 5.0) == 0.0
    assert clearance_shortfall(5.0, 5.0) == 0.0
    assert clearance_shortfall(3.5, 5.0) == pytest.approx(0.5)
    assert clearance_shortfall(2.0, 5.0) == 1.0
    assert clearance_shortfall(1.0, 5.0) == 1.0
    # Towards the south wall (y = 0) from y = 10: the nearest range falls every step.
    kw = {"scenario": "static_90", "preset": "paper", "reward": "distance"}
    near = CarEnv(clearance_m=9.0, **kw)
    plain = CarEnv(**kw)
    near.reset()
    plain.reset()
    near.sim.set_state([80.0, 10.0, 1.5 * math.pi, 0.0, 5.0])
    plain.sim.set_state([80.0, 10.0, 1.5 * math.pi, 0.0, 5.0])
    penalties = []
    while True:
        _, r1, t1, _, i1 = near.step(np.zeros(1, np.float32))
        _, r2, t2, _, i2 = plain.step(np.zeros(1, np.float32))
        assert (t1, i1["outcome"]) == (t2, i2["outcome"])
        if t1:
            break
        expected = CLEARANCE_PENALTY * clearance_shortfall(i1["min_range"], 9.0)
        assert r2 - r1 == pytest.approx(expected, abs=1e-12)
        penalties.append(r2 - r1)
    assert penalties[0] == 0.0 and penalties[-1] > 0.08 and i1["outcome"] == "collision"
    assert all(b >= a for a, b in zip(penalties, penalties[1:], strict=False))
    with pytest.raises(ValueError, match="clearance_m"):
        CarEnv(clearance_m=1.5)
