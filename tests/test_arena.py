"""Hexapod model and arena groundwork (seed 000 closed-loop issue): the robot
stands on its keyframe, arenas are deterministic, and train/eval layouts differ."""

from __future__ import annotations

import math

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")

from bioavoid.envs.arena import EVAL_OFFSET, START_CLEARANCE, build_arena  # noqa: E402


def fingerprint(model) -> list[np.ndarray]:
    return [model.geom_pos, model.geom_size, model.geom_quat, model.mat_rgba, model.tex_data]


def test_arena_is_deterministic_and_families_differ() -> None:
    a, b = build_arena(7).compile(), build_arena(7).compile()
    for x, y in zip(fingerprint(a), fingerprint(b), strict=True):
        np.testing.assert_array_equal(x, y)
    e = build_arena(7, "eval").compile()
    assert a.ngeom != e.ngeom or not np.array_equal(a.geom_pos, e.geom_pos)
    with pytest.raises(ValueError, match="family"):
        build_arena(0, "test")
    with pytest.raises(ValueError, match="seed"):
        build_arena(EVAL_OFFSET)


@pytest.mark.parametrize("seed", range(5))
def test_start_area_is_clear_and_obstacles_exist(seed: int) -> None:
    arena = build_arena(seed, "eval")
    kinds = {o.kind for o in arena.obstacles}
    assert len(arena.obstacles) >= 3 and "box" in kinds
    for o in arena.obstacles:
        assert math.hypot(o.x, o.y) >= START_CLEARANCE + o.radius - 1e-9
    model = arena.compile()
    names = {model.geom(i).name for i in range(model.ngeom)}
    assert all(g in names for o in arena.obstacles for g in o.geoms)


def test_robot_stands_on_its_keyframe() -> None:
    model = build_arena(1).compile()
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("stand").id)
    assert abs(model.body_subtreemass[model.body("trunk").id] - 2.2) < 0.3
    for _ in range(int(1.0 / model.opt.timestep)):
        mujoco.mj_step(model, data)
    z = data.body("trunk").xpos[2]
    up = data.body("trunk").xmat.reshape(3, 3)[:, 2]
    assert 0.09 < z < 0.11
    assert up[2] > 0.999


def test_forward_camera_renders_the_seed_resolution() -> None:
    model = build_arena(2).compile()
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    mujoco.mj_forward(model, data)
    cam = model.camera("forward")
    # 78° horizontal at 176×144 (seed 000 §4) is 67.0° vertical.
    assert cam.fovy[0] == pytest.approx(67.0)
    with mujoco.Renderer(model, 144, 176) as renderer:
        renderer.update_scene(data, "forward")
        img = renderer.render()
    assert img.shape == (144, 176, 3) and img.dtype == np.uint8
    assert img.std() > 5
