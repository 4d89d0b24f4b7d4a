"""`bioavoid/HexapodArena-v0` groundwork: Gymnasium compliance, determinism, the
steering mapping and its sign end to end (positive steering turns right)."""

from __future__ import annotations

import math

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")
pytest.importorskip("mujoco")

import bioavoid  # noqa: E402,F401  (registers the environment)
from bioavoid.envs.hexapod import (  # noqa: E402
    HexapodArenaEnv,
    steering_to_turn,
    turn_to_steering,
)


def test_steering_maps_one_to_one_onto_turn() -> None:
    assert steering_to_turn(0.0) == 10000.0
    assert steering_to_turn(0.005) == 10000.0  # |turn| ≥ 10000 mm is straight
    assert steering_to_turn(1.0) == pytest.approx(100.0)
    assert steering_to_turn(-0.5) == pytest.approx(-200.0)
    # a = 2e gives seed 000's direct mapping Φ(e) = 100/(2e).
    e = 0.3
    assert steering_to_turn(2 * e) == pytest.approx(100.0 / (2 * e))
    with pytest.raises(ValueError, match="action"):
        steering_to_turn(1.5)
    for a in (-1.0, -0.4, 0.02, 0.7, 1.0):
        assert turn_to_steering(steering_to_turn(a)) == pytest.approx(a)
    assert turn_to_steering(10000.0) == 0.0 and turn_to_steering(-20000.0) == 0.0
    assert turn_to_steering(50.0) == 1.0  # tighter than R_min is clipped to the tightest


def test_check_env_passes() -> None:
    from gymnasium.utils.env_checker import check_env

    env = gym.make("bioavoid/HexapodArena-v0", render_mode="rgb_array")
    check_env(env.unwrapped)
    env.reset(seed=0)
    frame = env.render()
    assert frame is not None and frame.shape == (480, 640, 3)
    env.close()


def test_reset_is_deterministic_and_options_work() -> None:
    env = HexapodArenaEnv(arena_seed=2)
    a, info_a = env.reset(seed=5)
    for _ in range(3):
        env.step(np.array([0.3], np.float32))
    b, info_b = env.reset(seed=5)
    np.testing.assert_array_equal(a, b)
    assert info_a == info_b
    c, info_c = env.reset(options={"arena_seed": 3, "gait_period": 6})
    assert info_c["arena_seed"] == 3 and info_c["gait_period"] == 6
    assert a.shape == (144, 176) and a.dtype == np.uint8
    with pytest.raises(ValueError, match="options"):
        env.reset(options={"speed": 2})
    with pytest.raises(ValueError, match="action"):
        env.step(np.array([np.nan], np.float32))
    env.close()


def _yaw_change(env: HexapodArenaEnv, steering: float, steps: int) -> tuple[float, float]:
    _, info = env.reset(seed=0)
    yaw0 = info["pose"][2]
    total = 0.0
    for _ in range(steps):
        _, _, _, _, info = env.step(np.array([steering], np.float32))
        yaw = info["pose"][2]
        total += math.remainder(yaw - yaw0, 2 * math.pi)
        yaw0 = yaw
    return total, info["distance_walked"]


def test_robot_walks_and_positive_steering_turns_right() -> None:
    from bioavoid import HexapodGait

    env = HexapodArenaEnv(arena_seed=4, family="eval")
    steps = 40  # 2 s of simulated walking at 20 Hz
    seconds = steps * env.frame_dt
    straight, walked = _yaw_change(env, 0.0, steps)
    right, _ = _yaw_change(env, 1.0, steps)
    left, _ = _yaw_change(env, -1.0, steps)
    env.close()
    # Kinematic predictions of the gait (per CPG step of env.cpg_step seconds).
    gait = HexapodGait(period=4, substeps=env.substeps)
    gait.step(10000.0)
    speed = gait.twist[0] / env.cpg_step
    gait.step(100.0)
    yaw_rate = gait.twist[2] / env.cpg_step  # negative: turning right
    assert walked > 0.5 * speed * seconds
    assert abs(straight) < 0.1
    assert right < 0.5 * yaw_rate * seconds < 0
    assert left > -0.5 * yaw_rate * seconds > 0
