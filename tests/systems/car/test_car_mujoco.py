"""Seed 003's car on the MuJoCo engine: the same episodes as the kinematic engine
(the authors' policies replayed on both), the rangefinder LIDAR against the exact ray
cast, "no hit" read as 15 m, Ackermann geometry, moving obstacles, contacts, the
Gymnasium checker, and bad arguments."""

from __future__ import annotations

import copy
import math
import warnings

import mujoco
import numpy as np
import pytest
from bioavoid.systems.car.env import CarEnv
from bioavoid.systems.car.model import BEAMS, TRACK_M, WHEELBASE_M, ackermann_angles
from bioavoid.systems.car.mujoco_env import CarMujocoEnv
from bioavoid.systems.car.policy import WindowPolicy, authors_policy
from bioavoid.systems.car.scenario import Area, Rect, RobotStart, Scenario
from gymnasium.utils.env_checker import check_env

FIGURES = [
    ("ex_static_no_obs_success", "static_starting"),
    ("ex_static_obs_success", "static_starting"),
    ("ex_static_obs_fail", "static_starting"),
    ("ex_dynamic_obstacle_success", "dynamic_obs"),
    ("ex_dynamic_obstacle_fail", "dynamic_obs"),
]


def _episode(env, weights):
    policy = WindowPolicy(authors_policy(weights))
    obs, _ = env.reset()
    observations, rewards = [obs], []
    while True:
        p_left, p_right = policy.step(obs)
        obs, reward, terminated, truncated, info = env.step(
            np.array([p_left - p_right], np.float32)
        )
        observations.append(obs)
        rewards.append(reward)
        if terminated or truncated:
            return np.array(observations), np.array(rewards), info


@pytest.mark.parametrize(("scenario", "weights"), FIGURES)
def test_the_authors_policies_drive_the_same_episode_on_both_engines(scenario, weights):
    obs_k, rew_k, info_k = _episode(CarEnv(scenario=scenario, time_limit=1000), weights)
    env = CarMujocoEnv(scenario=scenario, time_limit=1000)
    obs_m, rew_m, info_m = _episode(env, weights)
    assert (info_m["outcome"], info_m["step"]) == (info_k["outcome"], info_k["step"])
    # Same poses; the rangefinders agree with the exact ray cast to float32 rounding
    # of the observation (the boxes' faces are where the segments are).
    np.testing.assert_allclose(obs_m, obs_k, rtol=0, atol=2e-5)
    np.testing.assert_allclose(rew_m, rew_k, rtol=0, atol=1e-5)
    env.close()


def _open_scenario(obstacles=(), start=(50.0, 25.0, 0.0, 5.0)) -> Scenario:
    return Scenario(
        area=Area(0.0, 100.0, 0.0, 50.0),
        goal=(90.0, 45.0),
        obstacles=tuple(obstacles),
        robot=RobotStart(*start),
        name="test",
    )


def test_nothing_hit_reads_15_m_where_a_rangefinder_reads_minus_one():
    env = CarMujocoEnv(scenario=_open_scenario())  # no walls at all
    obs, _ = env.reset()
    raw = env.data.sensordata[env._lidar]
    assert np.all(raw == -1.0)
    np.testing.assert_array_equal(obs[:BEAMS], np.ones(BEAMS, np.float32))
    walled = CarMujocoEnv(scenario="ex_static_no_obs_success")
    obs, _ = walled.reset()
    raw = walled.data.sensordata[walled._lidar]
    far = raw > 15.0
    assert far.any() and np.all(obs[:BEAMS][far] == 1.0)


def test_a_box_seen_by_one_beam_reads_its_distance_and_beam_17_repeats_beam_0():
    box = Rect(centroid_x=60.0, centroid_y=25.0, dx=2.0, dy=4.0)
    env = CarMujocoEnv(scenario=_open_scenario([box], start=(50.0, 25.0, 0.0, 0.0)))
    obs, info = env.reset()
    ranges = obs[:BEAMS] * 15.0
    assert ranges[0] == pytest.approx(60.0 - 1.0 - 50.0, abs=1e-5)
    assert ranges[17] == ranges[0]
    assert np.all(ranges[1:17] == 15.0)
    assert info["min_range"] == pytest.approx(9.0, abs=1e-6)


@pytest.mark.parametrize("phi", [-0.7, -0.2, 0.05, 0.4, math.pi / 4])
def test_ackermann_wheels_turn_about_the_rear_axles_centre_of_rotation(phi):
    left, right = ackermann_angles(phi)
    radius = WHEELBASE_M / math.tan(phi)  # centre of rotation at (0, R) in the car frame
    for delta, y in ((left, TRACK_M / 2), (right, -TRACK_M / 2)):
        # The wheel's axle, through (L, y) along (−sin δ, cos δ), passes through (0, R).
        t = (0.0 - WHEELBASE_M) / -math.sin(delta)
        assert y + t * math.cos(delta) == pytest.approx(radius, rel=1e-12)
    inner, outer = (left, right) if phi > 0 else (right, left)
    assert abs(inner) > abs(phi) > abs(outer) and np.sign(inner) == np.sign(phi)
    assert ackermann_angles(0.0) == (0.0, 0.0)


def test_the_model_shows_the_steering_and_follows_the_pose():
    env = CarMujocoEnv(scenario="static_obstacle")
    env.reset()
    for _ in range(30):
        *_, info = env.step(np.array([1.0], np.float32))
    x, y, theta, phi, _ = env.sim.state
    car = env.data.body("car")
    np.testing.assert_allclose(car.xpos[:2], (x, y), atol=1e-12)
    yaw = math.atan2(car.xmat[3], car.xmat[0])
    assert math.cos(yaw - theta) == pytest.approx(1.0, abs=1e-12)
    left, right = ackermann_angles(float(phi))
    assert phi > 0 and env.data.joint("steer_fl").qpos[0] == pytest.approx(left)
    assert env.data.joint("steer_fr").qpos[0] == pytest.approx(right)
    env.close()


def test_a_moving_obstacle_is_where_the_kinematics_put_it():
    env = CarMujocoEnv(scenario="ex_dynamic_obstacle_success")
    env.reset()
    for _ in range(25):
        env.step(np.array([0.0], np.float32))
    k = next(k for k, o in enumerate(env.scenario.obstacles) if o.moving)
    now = env.sim.obstacles[k]
    np.testing.assert_allclose(env.data.geom(f"mover{k}_box").xpos[:2], now[:2], atol=1e-12)
    assert now[1] != env.scenario.obstacles[k].centroid_y  # it has moved
    env.close()


def test_contacts_are_counted_beside_the_lidar_criterion():
    # The chassis (x −1…3 m from the rear axle) overlaps a box 2 m ahead.
    box = Rect(centroid_x=52.5, centroid_y=25.0, dx=1.0, dy=1.0)
    env = CarMujocoEnv(scenario=_open_scenario([box], start=(50.0, 25.0, 0.0, 0.0)))
    _, info = env.reset()
    assert info["contact"] and info["contacts"] == 1
    clear = CarMujocoEnv(scenario=_open_scenario([box], start=(40.0, 25.0, 0.0, 0.0)))
    _, info = clear.reset()
    assert not info["contact"] and info["contacts"] == 0


def test_gymnasiums_env_checker_passes_with_rendering():
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=".*is out of the observation space.*")
        check_env(CarMujocoEnv(render_mode="rgb_array"))


def test_render_shows_the_arena_from_above():
    env = CarMujocoEnv(render_mode="rgb_array")
    env.reset()
    frame = env.render()
    assert frame.shape == (480, 640, 3) and frame.dtype == np.uint8
    assert frame.std() > 5  # not a blank frame
    assert CarMujocoEnv().render() is None
    env.close()


def test_a_deep_copy_continues_as_the_original():
    env = CarMujocoEnv(scenario="ex_dynamic_obstacle_success")
    env.reset()
    for _ in range(5):
        env.step(np.array([0.3], np.float32))
    other = copy.deepcopy(env)
    for a in (0.5, -1.0, 0.0, 1.0):
        o1, r1, *_ = env.step(np.array([a], np.float32))
        o2, r2, *_ = other.step(np.array([a], np.float32))
        np.testing.assert_array_equal(o1, o2)
        assert r1 == r2
    assert other.data is not env.data


def test_bad_arguments_raise_naming_them():
    with pytest.raises(ValueError, match="render_mode"):
        CarMujocoEnv(render_mode="human")
    with pytest.raises(ValueError, match="preset"):
        CarMujocoEnv(preset="fast")
    env = CarMujocoEnv()
    env.reset()
    for bad in (np.array([1.5], np.float32), np.array([np.nan], np.float32), [0.0, 0.0]):
        with pytest.raises(ValueError, match="action"):
            env.step(bad)


def test_the_model_compiles_with_mujocos_own_checks():
    env = CarMujocoEnv(scenario="ex_static_obs_success")
    m = env.model
    assert m.nsensor == BEAMS and m.nmocap == 0
    assert mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_CAMERA, "overview") >= 0
    moving = CarMujocoEnv(scenario="ex_dynamic_obstacle_success")
    assert moving.model.nmocap == 1


def test_the_shipped_car_xml_is_the_car_the_envs_build():
    from bioavoid.systems.car.model import CAR_XML, car_spec

    shipped = mujoco.MjModel.from_xml_path(str(CAR_XML))
    built = car_spec().compile()
    for field in ("nbody", "njnt", "ngeom", "nsensor", "nsite", "ncam"):
        assert getattr(shipped, field) == getattr(built, field), field
    for field in ("geom_size", "geom_pos", "body_pos", "jnt_axis", "site_pos", "body_mass"):
        np.testing.assert_allclose(getattr(shipped, field), getattr(built, field), atol=1e-6)
    names = [shipped.body(i).name for i in range(shipped.nbody)]
    assert "car" in names and "wheel_fl" in names
