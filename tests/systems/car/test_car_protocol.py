"""``bioavoid train car`` and ``bioavoid run car`` end to end on tiny recipes: the
files each writes, the replays of the authors' weights as spec 003 lists them, the
results.json the issue asks for, and errors naming what is wrong."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest
from bioavoid import Lstm
from bioavoid.cli import main
from bioavoid.errors import ConfigError
from bioavoid.systems.car.protocol import REPLAYS, RunConfig, figures
from bioavoid.systems.car.runner import format_table, run_experiment
from bioavoid.systems.car.train import TrainConfig, manifest_name, policy_name, train

pytestmark = pytest.mark.sim

TINY_OWN = TrainConfig(
    name="bioavoid", seeds=1, preset="paper", state="steering", reward="distance",
    episodes=4, time_limit=30, gamma=0.99, lr=1e-3, update="batch",
    conditions=("open", "static", "moving"), batch=2, exploration="gaussian",
    advantage="linear", entropy=0.01, check_steps=40, scenario="ex_static_obs_success",
)  # fmt: skip
TINY_AUTHORS = TrainConfig(seeds=2, episodes=2, time_limit=15, loss="authors", check_steps=20)


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    folder = tmp_path_factory.mktemp("car_weights")
    # The authors' two seeds on a pool of two (progress through a queue), ours in-process.
    reports = [train(TINY_OWN, folder, workers=1, progress=False),
               train(TINY_AUTHORS, folder, workers=2, progress=True)]  # fmt: skip
    return folder, reports


def test_training_writes_policies_manifest_and_learning_curves(trained):
    folder, (own, authors) = trained
    for config, report in ((TINY_OWN, own), (TINY_AUTHORS, authors)):
        manifest = json.loads((folder / manifest_name(config.name)).read_text())
        assert [p["seed"] for p in manifest["policies"]] == list(range(config.seeds))
        assert manifest["recipe"]["episodes"] == config.episodes
        for p in manifest["policies"]:
            lstm = Lstm.load(folder / policy_name(config.name, p["seed"]))
            assert (lstm.input_size, lstm.hidden_size, lstm.output_size) == (23, 36, 2)
            assert (folder / p["file"]).with_suffix(".md").is_file()
            assert p["episodes"] == config.episodes
            assert p["check"]["outcome"] in ("goal", "collision", "timeout")
            assert 1 <= p["check"]["steps"] <= config.check_steps
            assert p["curve"][0][0] == 0 and 0.0 <= p["curve"][0][2] <= 1.0
        rows = list(csv.reader(open(folder / f"car_{config.name}_learning_curves.csv")))
        assert rows[0] == ["seed", "episode", "return", "goal_share"]
        assert len(rows) == 1 + config.seeds  # one block of 100 episodes or fewer a seed
        assert (folder / f"car_{config.name}_learning_curves.png").stat().st_size > 5000
        assert f"wrote {config.seeds} policies" in report["summary"]
    # The seeds differ; a seed repeats.
    a, b = (Lstm.load(folder / policy_name("authors", s)).parameters() for s in (0, 1))
    assert not np.array_equal(a, b)


def test_the_run_replays_evaluates_and_writes_the_results(trained, tmp_path):
    folder, _ = trained
    out = tmp_path / "run"
    config = RunConfig(starts=3, time_limit=40, policies=str(folder), video=True)
    results = run_experiment(config, out, workers=1, progress=False)
    # Acceptance 1: the authors' weights replay their figure scenarios as listed.
    assert list(results["replay"]) == list(REPLAYS)
    for name, r in results["replay"].items():
        assert r["as_listed"], (name, r)
    assert results["replay"]["ex_static_no_obs_success"]["steps"] == pytest.approx(43, abs=2)
    assert results["perpendicular"]["static_180_goal_right"]["circling"]
    for label in ("bioavoid", "authors", "authors_static_starting", "authors_dynamic_obs"):
        for c in ("open", "static", "moving"):
            block = results["policies"][label][c]
            n = 3 * (2 if label == "authors" else 1)
            assert block["n"] == n
            assert block["goal"] + block["collision"] + block["timeout"] == n
            lo, hi = block["goal_ci95"]
            assert 0.0 <= lo <= block["goal_share"] <= hi <= 1.0
    mujoco = results["engine_transfer"]["mujoco"]
    assert list(mujoco) == ["bioavoid"] and mujoco["bioavoid"]["open"]["n"] == 3
    assert results["env_steps_per_s"]["kinematic"] > results["env_steps_per_s"]["mujoco"] > 0
    assert results["training"]["authors"]["n_seeds"] == 2
    written = json.loads((out / "results.json").read_text())
    assert written["replay"]["ex_static_obs_success"]["outcome"] == "goal"
    rows = list(csv.DictReader(open(out / "outcomes.csv")))
    assert len(rows) == 3 * 3 * (1 + 2 + 2 + 1)  # kinematic own, authors x2, weights x2, mujoco
    for png in ("replay.png", "trajectories.png", "trajectories_mujoco.png",
                "learning_curves_bioavoid.png", "learning_curves_authors.png"):  # fmt: skip
        assert (out / png).stat().st_size > 5000, png
    import cv2

    video = cv2.VideoCapture(str(out / "car_static.mp4"))
    assert video.isOpened() and 2 <= video.get(cv2.CAP_PROP_FRAME_COUNT) <= 42
    video.release()
    table = format_table(results)
    assert "ex_static_obs_success" in table and "bioavoid" in table
    keys = [f.key for f in figures(results)]
    assert "replay" in keys and "bioavoid_static" in keys and "mujoco_bioavoid_moving" in keys


def test_the_run_names_missing_weights_and_bad_options(tmp_path):
    with pytest.raises(FileNotFoundError, match="policies"):
        run_experiment(RunConfig(policies=str(tmp_path)), tmp_path / "o", progress=False)
    for kwargs, field in (({"starts": 0}, "starts"), ({"seed": -1}, "seed"),
                          ({"time_limit": 0}, "time_limit")):  # fmt: skip
        with pytest.raises(ConfigError) as info:
            RunConfig(**kwargs)
        assert info.value.field == field


def test_the_cli_trains_a_recipe_with_options_over_it(tmp_path, capsys):
    argv = ["train", "car", "--out", str(tmp_path), "--seeds", "1", "--episodes", "2",
            "--time-limit", "10", "--check-steps", "10", "--no-progress"]  # fmt: skip
    assert main(argv) == 0
    assert "seed 0: 2 episodes" in capsys.readouterr().out
    assert (tmp_path / policy_name("authors", 0)).is_file()
    assert main([*argv[:-1], "--gamma", "2"]) == 2
    assert "--gamma" in capsys.readouterr().err


@pytest.mark.slow
def test_training_on_ray_gives_the_local_policies(trained, ray_head, tmp_path):
    from bioavoid.evaluation.backends import use_backend

    folder, _ = trained
    with use_backend("ray", ray_head):
        train(TINY_AUTHORS, tmp_path, workers=2, progress=True)
    for s in range(TINY_AUTHORS.seeds):
        local = Lstm.load(folder / policy_name("authors", s)).parameters()
        remote = Lstm.load(tmp_path / policy_name("authors", s)).parameters()
        assert np.array_equal(local, remote)
