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


def _texture_luminance(model, material: str) -> np.ndarray:
    tex = int(model.mat_texid[model.material(material).id][mujoco.mjtTextureRole.mjTEXROLE_RGB])
    h, w, c = model.tex_height[tex], model.tex_width[tex], model.tex_nchannel[tex]
    adr = model.tex_adr[tex]
    rgb = model.tex_data[adr : adr + h * w * c].reshape(h, w, c).astype(np.float64)
    return rgb[..., :3] @ np.array([0.299, 0.587, 0.114])


@pytest.mark.parametrize("seed", range(3))
def test_furniture_is_textured_at_natural_contrast(seed: int) -> None:
    from bioavoid.envs.arena import SURFACE_RMS_CONTRAST

    arena = build_arena(seed, "eval")
    model = arena.compile()
    furniture = {
        model.material(int(model.geom(g).matid[0])).name
        for o in arena.obstacles
        if o.kind in ("table", "chair", "box")
        for g in o.geoms
    }
    assert furniture
    for name in sorted(furniture):
        lum = _texture_luminance(model, name)
        # Measured 0.30-0.40 on eval arenas 0-2 (printed cartons' blocks add some);
        # before 2026-12-12 the 1/f textures had 0.02-0.08 and the checkers, in
        # 0.25 m squares, 0.12-0.23.
        assert lum.std() / lum.mean() >= 0.6 * SURFACE_RMS_CONTRAST, name
    if any(o.kind == "barrier" for o in arena.obstacles):
        lum = _texture_luminance(model, "barrier_mat")  # seed 000's low-textured barrier
        assert lum.std() / max(lum.mean(), 1e-9) < 0.05


def test_room_has_a_ceiling_the_camera_sees() -> None:
    from bioavoid.envs.arena import WALL_HEIGHT

    model = build_arena(0, "eval").compile()
    ceiling = model.geom("ceiling")
    assert ceiling.contype[0] == 0 and ceiling.conaffinity[0] == 0
    assert ceiling.pos[2] - ceiling.size[2] >= WALL_HEIGHT - 1e-9
    assert model.geom("wall_n").size[2] * 2 == pytest.approx(WALL_HEIGHT)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    mujoco.mj_forward(model, data)
    with mujoco.Renderer(model, 144, 176) as renderer:
        renderer.update_scene(data, "forward")
        img = renderer.render()
    # No black void above the walls: the top rows show wall or ceiling.
    assert img[:10].mean() > 40
