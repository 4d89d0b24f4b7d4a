"""``bioavoid/CarArena-v0`` on both engines with the clients users bring: gym.make
with ``engine``, Gymnasium's checker, seeds that draw random scenarios, the time
limit, vector envs (forked and spawned workers), pickling and deep copies."""

from __future__ import annotations

import copy
import pickle

import gymnasium as gym
import numpy as np
import pytest
from bioavoid.systems.car.env import CarEnv, make_car_env
from bioavoid.systems.car.mujoco_env import CarMujocoEnv
from gymnasium.utils.env_checker import check_env

ENV_ID = "bioavoid/CarArena-v0"  # registered by ``import bioavoid``
ENGINES = ("kinematic", "mujoco")


@pytest.mark.parametrize(("engine", "cls"), [("kinematic", CarEnv), ("mujoco", CarMujocoEnv)])
def test_gym_make_builds_each_engine_and_the_checker_passes(engine, cls):
    env = gym.make(ENV_ID, engine=engine, scenario="static", preset="paper")
    assert type(env.unwrapped) is cls
    assert env.spec is not None and env.spec.max_episode_steps is None
    check_env(env.unwrapped, skip_render_check=True)
    env.close()
    with pytest.raises(ValueError, match="engine"):
        make_car_env(engine="webots")


@pytest.mark.parametrize("engine", ENGINES)
def test_a_seed_draws_a_random_scenario_and_one_seed_repeats_it(engine):
    env = make_car_env(engine=engine, scenario="moving", preset="paper")
    a, ia = env.reset(seed=5)
    b, ib = env.reset(seed=6)
    c, ic = env.reset(seed=5)
    assert ia["scenario"].startswith("moving-") and ia["scenario"] != ib["scenario"]
    assert ia["scenario"] == ic["scenario"]
    np.testing.assert_array_equal(a, c)
    assert not np.array_equal(a, b)
    # Unseeded resets continue the seeded sequence.
    first = env.reset(seed=9)[1]["scenario"], env.reset()[1]["scenario"]
    again = env.reset(seed=9)[1]["scenario"], env.reset()[1]["scenario"]
    assert first == again and first[0] != first[1]
    # A fixed scenario ignores the seed.
    fixed = make_car_env(engine=engine, scenario="ex_static_obs_success")
    np.testing.assert_array_equal(fixed.reset(seed=1)[0], fixed.reset(seed=2)[0])
    env.close()
    fixed.close()


@pytest.mark.parametrize("engine", ENGINES)
def test_the_env_truncates_at_its_time_limit_and_a_wrapper_limit_is_the_clients(engine):
    env = make_car_env(engine=engine, scenario="open", preset="paper", time_limit=4)
    env.reset(seed=0)
    flags = [env.step(np.zeros(1, np.float32))[3] for _ in range(4)]
    assert flags == [False, False, False, True]
    wrapped = gym.make(ENV_ID, engine=engine, scenario="open", preset="paper",
                       max_episode_steps=2)  # fmt: skip
    wrapped.reset(seed=0)
    assert [wrapped.step(np.zeros(1, np.float32))[3] for _ in range(2)] == [False, True]
    env.close()
    wrapped.close()


@pytest.mark.parametrize("engine", ENGINES)
def test_deepcopy_and_pickle_continue_as_the_original(engine):
    env = make_car_env(engine=engine, scenario="moving", preset="paper")
    env.reset(seed=11)
    for a in (0.4, -0.2, 1.0):
        env.step(np.array([a], np.float32))
    copies = [copy.deepcopy(env), pickle.loads(pickle.dumps(env))]
    actions = (0.5, -1.0, 0.0, 0.3, 1.0)
    ref = [env.step(np.array([a], np.float32)) for a in actions]
    for other in copies:
        assert other.sim is not env.sim
        got = [other.step(np.array([a], np.float32)) for a in actions]
        for (o1, r1, t1, u1, i1), (o2, r2, t2, u2, i2) in zip(ref, got, strict=True):
            np.testing.assert_array_equal(o1, o2)
            assert (r1, t1, u1) == (r2, t2, u2)
            np.testing.assert_array_equal(i1["pose"], i2["pose"])
            assert i1["scenario"] == i2["scenario"]
        np.testing.assert_array_equal(other.sim.obstacles, env.sim.obstacles)
        # The copy's next reset draws what the original's does.
        assert other.reset()[1]["scenario"] == copy.deepcopy(env).reset()[1]["scenario"]
        other.close()
    fresh = pickle.loads(pickle.dumps(make_car_env(engine=engine)))  # never reset
    with pytest.raises(gym.error.ResetNeeded):
        fresh.step(np.zeros(1, np.float32))
    env.close()


@pytest.mark.slow
@pytest.mark.parametrize("context", ["fork", "spawn"])
def test_async_vector_envs_step_both_engines_as_single_envs(context):
    for engine in ENGINES:
        kwargs = {"engine": engine, "scenario": "static", "preset": "paper"}
        vec = gym.make_vec(ENV_ID, num_envs=2, vectorization_mode="async",
                           vector_kwargs={"context": context}, **kwargs)  # fmt: skip
        obs, _ = vec.reset(seed=[1, 2])
        single = make_car_env(**kwargs)
        np.testing.assert_array_equal(obs[1], single.reset(seed=2)[0])
        step = np.array([[0.3], [0.3]], np.float32)
        obs, *_ = vec.step(step)
        np.testing.assert_array_equal(obs[1], single.step(step[1])[0])
        vec.close()
        single.close()
