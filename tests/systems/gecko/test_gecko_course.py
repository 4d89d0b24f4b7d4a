"""Seed 004's obstacle classes as props, the seeded course, and one trial of the
closed loop against the open loop."""

from __future__ import annotations

import math

import cv2
import mujoco
import numpy as np
import pytest
from bioavoid.perception.detector import labels_from_bodies
from bioavoid.systems.gecko.course import GOAL_X_M, LAYOUTS, build_course
from bioavoid.systems.gecko.loop import TrialConfig, run_trial
from bioavoid.systems.gecko.props import CLASS_SHARES, CLASSES, add_prop


@pytest.mark.parametrize("cls", CLASSES)
def test_every_class_builds_a_prop_that_blocks_a_52_mm_walker(cls):
    spec = mujoco.MjSpec()
    floor = spec.worldbody.add_geom()
    floor.type = mujoco.mjtGeom.mjGEOM_PLANE
    floor.size = [2, 2, 0.1]
    prop = add_prop(spec, cls, 0, 0.0, 0.0, 0.0, np.random.default_rng(1))
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    assert prop.body == f"{cls}_0" and 0.2 <= 2 * prop.half_x <= 0.5 and prop.height >= 0.15
    geoms = list(labels_from_bodies(model, [(prop.body, cls)]))
    assert geoms and all(model.geom_contype[g] for g in geoms)
    # Some geom spans the gecko's trunk height (12–52 mm) near the footprint's middle.
    spans = []
    for g in geoms:
        lo = data.geom_xpos[g][2] - model.geom_rbound[g]
        hi = data.geom_xpos[g][2] + model.geom_rbound[g]
        spans.append((lo, hi))
    assert any(lo <= 0.02 and hi >= 0.04 for lo, hi in spans), (cls, spans)
    with pytest.raises(ValueError, match="cls"):
        add_prop(spec, "sofa", 1, 0, 0, 0, np.random.default_rng(1))


def test_class_shares_are_the_papers_table_2():
    assert sum(CLASS_SHARES.values()) == pytest.approx(1.0)
    assert CLASS_SHARES["chair"] == pytest.approx(579 / 2231)


def test_a_course_is_a_function_of_its_seed_and_layout():
    a, b, c = build_course(5), build_course(5), build_course(6)
    assert a.props == b.props and a.props != c.props
    assert len(build_course(5, "open").props) == 0 and len(build_course(5, "two").props) == 2
    moving = build_course(5, "moving")
    assert 0 < abs(moving.mover_velocity) <= 0.02
    for layout in LAYOUTS[1:]:
        for p in build_course(3, layout).props[:1]:
            assert 0.6 <= p.x <= 1.0 and abs(p.y) <= 0.15
    with pytest.raises(ValueError, match="layout"):
        build_course(1, "maze")
    with pytest.raises(ValueError, match="wall_y"):
        build_course(1, wall_y=0.1)


def test_the_open_loop_collides_and_the_closed_loop_passes():
    seed = 2  # a vehicle at x = 0.9 m
    closed = run_trial(TrialConfig(seed=seed, mode="paper", t_max_s=60.0, record=True))
    assert closed["outcome"] == "goal" and closed["success"] and closed["collisions"] == 0
    assert closed["min_clearance_m"] > 0 and closed["time_to_goal_s"] < 60.0
    s = closed["series"]
    assert max(s["f"]) > 0.2 and min(s["frequency"]) < 0.95  # eq. (9) slowed it near the prop
    f = np.array(s["f"])
    freq = np.array(s["frequency"])
    np.testing.assert_allclose(freq, 1.0 * (1 - 0.5 * f), rtol=1e-9)  # eq. (9) exactly
    open_loop = run_trial(TrialConfig(seed=seed, mode="open", t_max_s=25.0))
    assert open_loop["collisions"] >= 1 and not open_loop["success"]
    assert open_loop["end"][0] < GOAL_X_M and math.isnan(open_loop["perception_ms"])
    with pytest.raises(ValueError, match="mode"):
        run_trial(TrialConfig(seed=seed, mode="swim"))


def test_a_short_run_with_the_loop_writes_its_trials_and_plots(tmp_path):
    from bioavoid.systems.gecko import runner
    from bioavoid.systems.gecko.protocol import RunConfig

    config = RunConfig(crawl_s=3.0, calibration=False, trials=1, variant_trials=1,
                       detector_images=25, video=True)  # fmt: skip
    results = runner.run_experiment(config, tmp_path, workers=2, progress=False)
    assert set(results["loop"]) == {c[0] for c in runner.LOOP_CONDITIONS}
    learned = results["loop"]["paper/learned-single"]
    assert 0.0 <= learned["detector"]["precision"] <= 1.0 and learned["detector"]["true_boxes"] > 0
    d = results["detector"]
    assert d["images"] == 25 and d["model"] == "gecko_detector.onnx"
    assert 0.0 <= d["map50_95"] <= d["map50"] <= 1.0 and 0.0 < d["best_f1_conf"] < 1.0
    assert d["latency_ms"] > 0 and set(d["ap50"]) == set(CLASSES)
    cap = cv2.VideoCapture(str(tmp_path / "gecko_loop_video.mp4"))
    ok, frame = cap.read()
    assert ok and frame.shape == (200, 320, 3)
    assert all(b["n"] == 1 for b in results["loop"].values())
    assert results["loop_setup"]["t_max_s"] == 2 * results["loop_setup"]["nominal_time_s"]
    assert results["loop"]["open/single"]["collisions"] == 1
    for name in ("trials.csv", "gecko_loop_paths.png", "gecko_loop_modulation.png"):
        assert (tmp_path / name).stat().st_size > 0
    assert "loop paper/gt-single" in runner.format_table(results)


def test_one_render_gives_the_segmentation_and_depth_of_two():
    from bioavoid.sim.base import new_renderer, render_segmentation_and_depth
    from bioavoid.systems.gecko.drive import GeckoDrive

    model = build_course(1003, "two").spec.compile()
    data = mujoco.MjData(model)
    drive = GeckoDrive(model)
    drive.pose(data)
    mujoco.mj_forward(model, data)
    renderer = new_renderer(model, 200, 320)
    try:
        for _ in range(3):
            for _ in range(300):
                data.ctrl[:] = drive.step()
                mujoco.mj_step(model, data)
            renderer.enable_segmentation_rendering()
            renderer.update_scene(data, "head")
            seg = renderer.render().copy()
            renderer.enable_depth_rendering()
            renderer.update_scene(data, "head")
            depth = renderer.render().copy()
            renderer.disable_depth_rendering()
            seg1, depth1 = render_segmentation_and_depth(renderer, data, "head")
            assert np.array_equal(seg, seg1) and seg1.dtype == np.int32
            assert np.array_equal(depth, depth1) and depth1.dtype == np.float32
            assert len(np.unique(seg1[..., 0])) > 3  # props, walls and floor in view
        # The renderer's own modes are left as they were.
        rgb = renderer.render()
        assert rgb.shape == (200, 320, 3)
        with pytest.raises(ValueError, match="camera"):
            render_segmentation_and_depth(renderer, data, "no_such_camera")
    finally:
        renderer.close()
