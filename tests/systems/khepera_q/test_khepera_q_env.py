"""KheperaQEnv (seed 002's Khepera II): Gymnasium's checker, the robot and its sensors
(IR geometry and response, the K213 line), the mazes, the five actions, the reward
tables and the collision rule, and bad arguments."""

from __future__ import annotations

import math
import warnings

import mujoco
import numpy as np
import pytest
from bioavoid.systems.khepera_q import config
from bioavoid.systems.khepera_q.env import (
    OBSERVATIONS,
    REWARDS,
    KheperaQEnv,
    reward,
    segment_means,
)
from bioavoid.systems.khepera_q.mazes import (
    MIN_GAP_M,
    START,
    START_CLEAR_M,
    build_maze,
    maze_layout,
)
from bioavoid.systems.khepera_q.robot import IR_SENSORS, ir_reading, khepera2_spec
from gymnasium.utils.env_checker import check_env


@pytest.mark.parametrize("observation", OBSERVATIONS)
def test_gymnasiums_env_checker_passes(observation):
    env = KheperaQEnv(render_mode="rgb_array", observation=observation)
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=".*symmetric and normalized.*")
        warnings.filterwarnings("ignore", message=".*alternative render modes.*")
        check_env(env)
    env.close()


def test_the_robot_is_a_khepera_ii_with_eight_ir_sensors_and_a_line_camera():
    m = khepera2_spec().compile()
    assert m.geom("body").size[0] == pytest.approx(config.BODY_DIAMETER_M / 2)
    assert m.body_subtreemass[m.body("khepera").id] == pytest.approx(config.MASS_KG)
    left, right = m.body("left_wheel").pos, m.body("right_wheel").pos
    assert left[1] - right[1] == pytest.approx(config.WHEEL_BASE_M)
    d = mujoco.MjData(m)
    mujoco.mj_kinematics(m, d)
    for k, name in enumerate(IR_SENSORS):
        site = m.site(name).id
        pos = d.site_xpos[site]
        assert math.degrees(math.atan2(pos[1], pos[0])) == pytest.approx(
            config.IR_POSITIONS_DEG[k], abs=1e-6
        )
        z = d.site_xmat[site].reshape(3, 3)[:, 2]  # a rangefinder looks along +z
        a = math.radians(config.IR_DIRECTIONS_DEG[k])
        np.testing.assert_allclose(z, [math.cos(a), math.sin(a), 0.0], atol=1e-9)
    # 64 square pixels across 36°: the rendered rows' vertical field of view.
    rows = 4
    half_tan = math.tan(math.radians(config.CAMERA_FOV_DEG / 2))
    fovy = math.degrees(2 * math.atan(half_tan * rows / 64))
    assert m.cam_fovy[m.camera("k213").id] == pytest.approx(fovy)


def test_the_ir_response_is_the_webots_khepera_ii_table():
    d = np.array([-1.0, 0.0, 0.0125, 0.025, 0.0499, 0.05, 0.2])
    assert ir_reading(d, None).tolist() == [0.0, 1023.0, 767.0, 512.0, 2.0, 0.0, 0.0]
    # 600 and 250, the seed's thresholds, at 2.07 and 3.78 cm.
    assert ir_reading(np.array([0.0207, 0.0378]), None).tolist() == [599.0, 250.0]
    rng = np.random.default_rng(0)
    noisy = ir_reading(np.full(20000, 0.025), rng)
    assert noisy.std() == pytest.approx(0.01 * 511.5, rel=0.05)
    assert noisy.mean() == pytest.approx(511.5, abs=0.5)


def test_a_wall_ahead_reads_on_the_front_sensors_by_its_distance():
    env = KheperaQEnv(ir_noise=0.0)
    # Facing the west wall (inner face at x = -0.5) from 2 cm: the front sensors' faces
    # are at 34.5 mm · cos(13°) ahead of the centre and look 10° off the heading.
    gap = 0.02
    x = -0.5 + gap + (0.035 - 0.0005) * math.cos(math.radians(13))
    _, info = env.reset(options={"start_pose": (x, 0.1, math.pi)})
    along = gap / math.cos(math.radians(10))
    expected = 1023 * (1 - along / 0.05)
    assert info["ir"][2] == pytest.approx(expected, abs=2)
    assert info["ir"][3] == pytest.approx(expected, abs=2)
    assert info["ir"][6] == 0 and info["ir"][7] == 0  # the rear ones see nothing
    env.close()


def test_a_collision_is_a_front_reading_above_600_and_ends_the_episode():
    env = KheperaQEnv(ir_noise=0.0)
    # 28 mm from the east wall heading at it: forward until a front sensor passes 600.
    env.reset(options={"start_pose": (0.5 - 0.035 - 0.01, 0.2, 0.0)})
    for _ in range(50):
        _, r, terminated, truncated, info = env.step(0)
        if terminated:
            break
    assert terminated and not truncated and r == -10.0
    assert info["collision"] and info["collisions"] == 1
    assert max(info["ir"][list(config.COLLISION_SENSORS)]) > 600
    assert info["contacts"] == 0  # an IR event, before the body touches
    env.close()


def test_the_actions_drive_the_wheels_as_stated():
    env = KheperaQEnv(ir_noise=0.0)
    for a, (left, right) in enumerate(config.ACTION_WHEELS):
        _, info = env.reset(options={"start_pose": (0.0, -0.1, 0.0)})
        for _ in range(10):
            _, _, terminated, _, info = env.step(a)
            assert not terminated
        x, y, yaw = info["pose"]
        t = info["time"]
        assert t == pytest.approx(10 * config.CONTROL_PERIOD_S)
        v = (left + right) / 2 * config.SPEED_UNIT_M_S
        w = (right - left) * config.SPEED_UNIT_M_S / config.WHEEL_BASE_M
        assert yaw == pytest.approx(w * t, abs=0.03)
        if w == 0:
            assert x == pytest.approx(v * t, rel=0.03)
        else:  # an arc of radius v/w
            assert x == pytest.approx(v / w * math.sin(w * t), abs=0.002)
    env.close()


def test_reward_tables():
    ir = np.zeros(8)
    for table, values in REWARDS.items():
        inputs = np.zeros(8) if table == "D" else None
        got = [reward(table, a, ir, collided=False, inputs=inputs, inputs_next=inputs)
               for a in range(5)]  # fmt: skip
        assert got == list(values)
        assert reward(table, 0, ir, collided=True, inputs=inputs, inputs_next=inputs) == -10.0
    assert REWARDS["A"] == (0.30, 0.15, 0.15, -0.10, -0.10)
    assert REWARDS["B"] == (0.05, 0.00, 0.00, -0.10, -0.10)
    assert REWARDS["D"] == (0.50, 0.15, 0.15, -0.20, -0.20)
    band = np.zeros(8)
    for value, inside in ((249.0, False), (250.0, True), (600.0, True), (601.0, False)):
        band[1] = value
        assert reward("B", 3, band, collided=False) == (1.0 if inside else -0.10)
    band[1], band[6] = 0.0, 400.0  # a rear sensor is not in the band's set
    assert reward("B", 0, band, collided=False) == 0.05
    low, high = np.full(8, 100.0), np.full(8, 100.0)
    high[2] = 300.0  # one more input above 200 in the next state
    assert reward("D", 0, ir, collided=False, inputs=low, inputs_next=high) == 1.0
    assert reward("D", 0, ir, collided=False, inputs=high, inputs_next=low) == 0.5
    assert reward("D", 0, ir, collided=False, inputs=high, inputs_next=low, bonus="inverted") == 1.0


def test_segment_means_are_eight_blocks_of_eight_left_first():
    line = np.arange(64.0)
    assert segment_means(line).tolist() == [3.5 + 8 * k for k in range(8)]
    with pytest.raises(ValueError, match="line"):
        segment_means(np.zeros(63))


def test_the_camera_sees_stripes_by_distance_and_patches_as_dark():
    env = KheperaQEnv(observation="camera", look="striped")
    # Facing the south wall's stripes from 0.3 m and from 0.06 m: fewer, wider stripes near.
    edges = []
    for y in (-0.2, -0.44):
        obs, _ = env.reset(options={"start_pose": (0.0, y, -math.pi / 2)})
        dark = obs < 100
        assert dark.any() and (~dark).any()
        edges.append(int(np.count_nonzero(np.diff(dark.astype(int)))))
    assert edges[0] > edges[1]
    env.close()
    env = KheperaQEnv(observation="segments", look="patches")
    obs, info = env.reset(options={"start_pose": (0.0, -0.35, -math.pi / 2)})  # the patch ahead
    assert obs[3] < 40 and obs[4] < 40  # the middle segments see black
    obs, _ = env.reset(options={"start_pose": (0.25, -0.35, -math.pi / 2)})  # plain wall
    assert obs.min() > 150
    env.close()


def test_mazes_keep_their_gaps_and_the_start_clear():
    for seed in range(20):
        segments, pillars = maze_layout(seed)
        assert 3 <= len(segments) <= 6 and len(pillars) <= 4 and len(segments) + len(pillars) >= 5
        rects = [s.rect() for s in segments] + [(x - h, y - h, x + h, y + h) for x, y, h in pillars]
        for i, a in enumerate(rects):
            cx, cy = START[0], START[1]
            dx = max(a[0] - cx, cx - a[2], 0.0)
            dy = max(a[1] - cy, cy - a[3], 0.0)
            assert math.hypot(dx, dy) >= START_CLEAR_M
            for b in rects[i + 1 :]:
                dx = max(a[0] - b[2], b[0] - a[2], 0.0)
                dy = max(a[1] - b[3], b[1] - a[3], 0.0)
                assert math.hypot(dx, dy) >= MIN_GAP_M
    assert maze_layout(3) == maze_layout(3) and maze_layout(3) != maze_layout(4)
    a = build_maze(5, "plain", robot=khepera2_spec())
    b = build_maze(5, "striped", robot=khepera2_spec())
    assert a.segments == b.segments and a.pillars == b.pillars


def test_same_seed_same_run():
    runs = []
    for _ in range(2):
        env = KheperaQEnv()
        obs, _ = env.reset(seed=3, options={"start_pose": (0.0, 0.43, math.pi / 2)})
        trace = [obs]
        for a in (0, 0, 1, 0, 4, 0):
            trace.append(env.step(a)[0])
        runs.append(np.stack(trace))
        env.close()
    np.testing.assert_array_equal(runs[0], runs[1])
    assert runs[0].max() > 0  # the north wall is within the sensors' 5 cm


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        ({"observation": "lidar"}, ValueError, "observation"),
        ({"reward": "E"}, ValueError, "reward"),
        ({"look": "red"}, ValueError, "look"),
        ({"d_bonus": "up"}, ValueError, "d_bonus"),
        ({"collision_sensors": (0, 9)}, ValueError, "collision_sensors"),
        ({"collision_sensors": ()}, ValueError, "collision_sensors"),
        ({"band_sensors": "x"}, TypeError, "band_sensors"),
        ({"ir_noise": -0.1}, ValueError, "ir_noise"),
        ({"ir_noise": "0"}, TypeError, "ir_noise"),
        ({"maze_seed": -1}, ValueError, "maze_seed"),
        ({"render_mode": "human"}, ValueError, "render_mode"),
    ],
)
def test_bad_arguments_raise_naming_themselves(kwargs, error, match):
    with pytest.raises(error, match=match):
        KheperaQEnv(**kwargs)


def test_bad_actions_and_options_raise():
    env = KheperaQEnv()
    env.reset(seed=0)
    for action, error in ((5, ValueError), (-1, ValueError), (1.0, TypeError), ("0", TypeError)):
        with pytest.raises(error, match="action"):
            env.step(action)
    with pytest.raises(ValueError, match="options"):
        env.reset(options={"maze": 1})
    with pytest.raises(ValueError, match="start_pose"):
        env.reset(options={"start_pose": (0.6, 0.0, 0.0)})
    env.step(0)  # still usable
    env.close()


def test_the_shipped_mjcf_is_the_built_model():
    from importlib import resources

    from bioavoid.systems.khepera_q.robot import khepera2_spec

    path = resources.files("bioavoid") / "systems" / "khepera_q" / "assets" / "khepera2.xml"
    assert path.read_text() == khepera2_spec().to_xml(), (
        "assets/khepera2.xml is stale: write khepera2_spec().to_xml() to it"
    )
