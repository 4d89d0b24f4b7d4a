"""``bioavoid run gecko``'s measurements: the signal analysis against sinusoids of
known frequency, phase and amplitude, the speed-against-frequency fit, and a short
run writing every file with the results' fields."""

from __future__ import annotations

import csv
import json
import math

import numpy as np
import pytest
from bioavoid.errors import ConfigError
from bioavoid.systems.gecko import runner
from bioavoid.systems.gecko.protocol import RunConfig, figures

DT = 0.01


def _sine(hz, phase, amp_deg, seconds=20.0, offset=0.0):
    t = np.arange(int(seconds / DT) + 1) * DT
    return offset + math.radians(amp_deg) * np.cos(2 * math.pi * hz * t + phase)


@pytest.mark.parametrize("hz", [0.5, 1.0, 1.3])
def test_period_phase_and_half_range_of_a_sinusoid(hz):
    x = _sine(hz, 0.7, 12.0, offset=0.3)
    assert 1.0 / runner._period(x, DT) == pytest.approx(hz, rel=1e-4)
    assert runner._phase(x, hz, DT) == pytest.approx(0.7, abs=2e-3)
    assert runner._half_range(x, hz, DT) == pytest.approx(12.0, rel=2e-3)
    assert math.isnan(runner._period(np.ones(50), DT))


def test_signal_block_reads_the_gait_off_named_columns():
    names = ("LF_shoulder", "LF_knee", "RF_shoulder", "RF_knee", "LH_shoulder", "LH_knee",
             "RH_shoulder", "RH_knee", "spine_yaw1", "spine_yaw2", "spine_yaw3")  # fmt: skip
    leg = {"LF": 0.0, "RH": 0.02, "RF": math.pi, "LH": math.pi}
    cols = []
    for n in names[:8]:
        cols.append(_sine(1.0, leg[n[:2]], 30.0))
    cols += [_sine(1.0, -k * math.pi / 2, a) for k, a in enumerate((15.0, 10.0, 8.0))]
    block = runner._signal_block(np.column_stack(cols), names, DT)
    assert block["frequency_error_max"] < 1e-3
    p = block["knee_phase_difference_rad"]
    assert p["LF_RH"] == pytest.approx(-0.02, abs=2e-3) and p["RF_LH"] == pytest.approx(0, abs=2e-3)
    assert abs(p["LF_RF"]) == pytest.approx(math.pi, abs=2e-3)
    assert block["spine_amplitude_deg"] == pytest.approx([15.0, 10.0, 8.0], rel=2e-3)
    assert block["spine_lag_rad"] == pytest.approx([math.pi / 2] * 2, abs=2e-3)


def test_speed_fit_is_the_line_through_the_origin():
    rows = [{"frequency_hz": 0.5, "speed_m_s": 0.02}, {"frequency_hz": 1.0, "speed_m_s": 0.05}]
    fit = runner.speed_vs_frequency(rows)
    slope = (0.5 * 0.02 + 1.0 * 0.05) / (0.25 + 1.0)
    assert fit["stride_m"] == pytest.approx(slope)
    assert fit["rows"][0]["deviation"] == pytest.approx(0.02 / (0.5 * slope) - 1)
    assert fit["max_deviation"] == pytest.approx(abs(0.02 / (0.5 * slope) - 1))


def test_calibration_jobs_cover_each_input_alone_or_the_full_grid():
    alone = runner.calibration_jobs(20.0, full_grid=False)
    grid = runner.calibration_jobs(20.0, full_grid=True)
    assert len(alone) == 7 + 2 + 4 + 5 and len(grid) == 7 * 3 * 5 + 5
    for j in alone:
        assert sum(bool(v) for v in (j.delta_phi, j.knee_asym, j.spine_bias_deg,
                                     j.frequency_hz != 1.0)) <= 1  # fmt: skip


def test_bad_run_options_are_named():
    for name in ("crawl_s", "calibration_s"):
        with pytest.raises(ConfigError, match=name):
            RunConfig(**{name: 1.0})
    for name in ("trials", "variant_trials"):
        with pytest.raises(ConfigError, match=name):
            RunConfig(**{name: 0})
    with pytest.raises(ConfigError, match="detector_images"):
        RunConfig(detector_images=-1)


def test_a_missing_detector_model_is_named(tmp_path):
    config = RunConfig(crawl_s=2.0, calibration=False, loop=False,
                       detector_model=str(tmp_path / "none.onnx"))  # fmt: skip
    with pytest.raises(FileNotFoundError, match="detector_model"):
        runner.run_experiment(config, tmp_path, workers=1, progress=False)


def test_the_loop_conditions_their_trials_and_blocks():
    jobs = runner.loop_jobs(3, 2, 60.0, model="m.onnx", video="v.mp4")
    labels = [j.label for j in jobs]
    assert labels.count("open/single") == 3 and labels.count("paper/gt-single") == 3
    assert labels.count("paper/learned-single") == 3
    assert labels.count("paper/gt-moving") == 2 and len(jobs) == 3 * 3 + 5 * 2
    learned = [j.trial for j in jobs if j.label == "paper/learned-single"]
    assert all(t.detector == "onnx" and t.model == "m.onnx" for t in learned)
    assert [t.video for t in learned] == ["v.mp4", None, None]
    assert all(j.trial.detector == "ground_truth" and j.trial.video is None
               for j in jobs if "learned" not in j.label)  # fmt: skip
    noisy = [j.trial for j in jobs if j.label == "paper/noisy-gt-single"]
    assert noisy and all(t.noise is not None for t in noisy)
    assert all(j.trial.noise is None for j in jobs if "noisy" not in j.label)
    open_loop = [j.trial for j in jobs if j.label == "open/single"]
    assert all(t.stop_at_collision and t.mode == "open" for t in open_loop)
    assert [t.seed for t in open_loop] == [runner.EVAL_SEED0 + k for k in range(3)]
    trials = [
        {"success": True, "collisions": 0, "outcome": "goal", "time_to_goal_s": 40.0,
         "min_clearance_m": 0.1, "perception_ms": 5.0, "wall_contact_steps": 3},
        {"success": False, "collisions": 2, "outcome": "goal", "time_to_goal_s": 50.0,
         "min_clearance_m": -0.01, "perception_ms": 6.0, "wall_contact_steps": 0},
        {"success": False, "collisions": 1, "outcome": "fell", "time_to_goal_s": math.nan,
         "min_clearance_m": 0.0, "perception_ms": math.nan, "wall_contact_steps": 0},
    ]  # fmt: skip
    b = runner.loop_block(trials)
    assert (b["n"], b["successes"], b["collisions"], b["falls"]) == (3, 1, 2, 1)
    assert b["wall_contact_trials"] == 1
    assert b["time_to_goal_s_median"] == 45.0 and b["contacts_per_trial"] == 1.0
    assert b["success_ci95"][0] < 1 / 3 < b["success_ci95"][1]
    assert b["perception_ms_median"] == 5.5


def test_a_short_run_writes_the_results_the_issue_lists(tmp_path):
    config = RunConfig(crawl_s=4.0, calibration_s=2.0, loop=False, detector_images=0)
    results = runner.run_experiment(config, tmp_path, workers=2, progress=False)
    assert "loop" not in results and not (tmp_path / "trials.csv").exists()
    on_disk = json.loads((tmp_path / "results.json").read_text())
    crawl = on_disk["crawl"]
    for key in (
        "duration_s",
        "fell",
        "distance_m",
        "speed_m_s",
        "heading_drift_deg_per_m",
        "lateral_drift_share",
        "duty_factor",
        "diagonal_support_violations",
    ):
        assert key in crawl
    assert crawl["duration_s"] == 4.0 and set(crawl["duty_factor"]) == {"LF", "RF", "LH", "RH"}
    cpg = on_disk["cpg"]
    assert cpg["spine_amplitude_deg"] == pytest.approx([15.0, 10.0, 8.0], abs=0.3)
    assert cpg["frequency_hz"] == pytest.approx(1.0, rel=0.005)
    assert cpg["stance_fraction"] == pytest.approx(0.6, abs=0.02)
    assert all(v == pytest.approx(0.6, abs=0.02) for v in cpg["stance_fraction_per_leg"].values())
    assert set(crawl["stance_off_floor_share"]) == {"LF", "RF", "LH", "RH"}
    assert len(on_disk["calibration"]) == 13
    assert {"delta_phi", "knee_asym", "spine_bias_deg", "yaw_rate_deg_s", "speed_m_s"} <= set(
        on_disk["calibration"][0]
    )
    assert [r["frequency_hz"] for r in on_disk["speed_vs_frequency"]] == [
        0.5,
        0.6,
        0.7,
        0.8,
        0.9,
        1.0,
    ]
    assert on_disk["real_time_factor"] > 0
    for name in (
        "calibration.csv",
        "crawl.csv",
        "gecko_joints.png",
        "gecko_gait.png",
        "gecko_path.png",
        "gecko_calibration.png",
    ):
        assert (tmp_path / name).stat().st_size > 0
    with open(tmp_path / "calibration.csv") as fh:
        assert len(list(csv.reader(fh))) == 1 + 13 + 5
    assert {f.key for f in figures(results)} >= {"crawl", "duty", "cpg", "speed_vs_frequency"}
    assert "crawl 4 s" in runner.format_table(results)
