"""The khepera-q experiment (seed 002 §V): config checks, training a tiny recipe
into networks, a manifest and a plot, and the greedy runs' results schema."""

from __future__ import annotations

import json

import numpy as np
import pytest
from bioavoid import QNetwork
from bioavoid.config import config_to_mapping
from bioavoid.errors import ConfigError
from bioavoid.systems.khepera_q.protocol import RunConfig
from bioavoid.systems.khepera_q.train import MANIFEST, TrainConfig, network_name, train
from bioavoid.systems.khepera_q.weights import shipped_recipe


@pytest.mark.parametrize(
    ("cls", "kwargs", "field"),
    [
        (RunConfig, {"seed": -1}, "seed"),
        (RunConfig, {"controllers": ()}, "controllers"),
        (RunConfig, {"controllers": ("A", "E")}, "controllers"),
        (RunConfig, {"controllers": ("A", "A")}, "controllers"),
        (RunConfig, {"seeds": 0}, "seeds"),
        (RunConfig, {"steps": 0}, "steps"),
        (TrainConfig, {"seeds": 0}, "seeds"),
        (TrainConfig, {"t_min": 3.0}, "t_min"),
        (TrainConfig, {"beta": 1.5}, "beta"),
        (TrainConfig, {"gamma_max": 1.0}, "gamma_max"),
        (TrainConfig, {"gamma0": 0.99}, "gamma_max"),
        (TrainConfig, {"lr": 0.0}, "lr"),
        (TrainConfig, {"momentum": 1.0}, "momentum"),
        (TrainConfig, {"min_forward_share": -0.1}, "min_forward_share"),
        (TrainConfig, {"maze_seed": -1}, "maze_seed"),
    ],
)
def test_bad_options_name_the_field(cls, kwargs, field):
    with pytest.raises(ConfigError) as exc:
        cls(**kwargs)
    assert exc.value.field == field and str(exc.value).startswith(f"{field}: ")


def test_the_shipped_recipe_is_the_default_recipe():
    assert shipped_recipe() == TrainConfig()


TINY = {"controllers": ("A",), "seeds": 2, "steps": 300, "check_every": 150,
        "check_steps": 100}  # fmt: skip


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    out = tmp_path_factory.mktemp("train")
    cfg = TrainConfig(**TINY)
    result = train(cfg, out, workers=1, progress=False)
    return cfg, out, result, result["summary"].splitlines()


def test_training_writes_networks_manifest_and_curves(trained):
    cfg, out, result, lines = trained
    with open(out / MANIFEST) as fh:
        manifest = json.load(fh)
    assert manifest["recipe"] == json.loads(json.dumps(config_to_mapping(cfg)))
    nets = manifest["networks"]
    assert [(n["controller"], n["seed"]) for n in nets] == [("A", 0), ("A", 1)]
    for n in nets:
        card = (out / network_name("A", n["seed"])).with_suffix(".md").read_text()
        assert card.startswith(f"# `{network_name('A', n['seed'])}`") and "--controllers A" in card
        net = QNetwork.load(out / network_name("A", n["seed"]))
        assert (net.n_inputs, net.n_hidden, net.n_actions) == (8, 16, 5)
        # 300 steps checked every 150: two checks unless the first passed.
        assert len(n["collisions"]) == len(n["checks"]) == (1 if n["steps_to_learn"] else 2)
        assert n["steps_run"] == (n["steps_to_learn"] or 300)
    assert (out / "learning_curves.png").stat().st_size > 1000
    assert len(lines) == 3 and lines[0].startswith("  A seed 0: ")
    # The two seeds learn differently.
    a, b = (QNetwork.load(out / network_name("A", s)).parameters() for s in (0, 1))
    assert not np.array_equal(a, b)


def test_runs_from_trained_networks_report_the_schema(trained, tmp_path, monkeypatch):
    from bioavoid.systems.khepera_q import runner

    _, folder, _, _ = trained
    monkeypatch.setattr(runner, "shipped_folder", lambda: folder)
    cfg = RunConfig(controllers=("A",), seeds=2, steps=120)
    results = runner.run_experiment(cfg, tmp_path, workers=1, progress=False)
    a = results["controllers"]["A"]
    assert a["n_seeds"] == 2 and len(a["collisions_by_seed"]) == 2
    assert a["seeds_collision_free"] == sum(c == 0 for c in a["collisions_by_seed"])
    with open(folder / MANIFEST) as fh:
        learnt = [n["steps_to_learn"] for n in json.load(fh)["networks"]]
    assert a["steps_to_learn"] == learnt
    assert results["real_time_factor"] > 0
    on_disk = json.loads((tmp_path / "results.json").read_text())
    assert on_disk["controllers"]["A"] == json.loads(json.dumps(a))
    assert len(on_disk["runs"]) == 2
    rows = (tmp_path / "runs.csv").read_text().splitlines()
    assert len(rows) == 3 and rows[0].startswith("controller,look,seed")
    for name in ("trajectories.png", "learning_curves.png"):
        assert (tmp_path / name).stat().st_size > 1000
    # The same networks and seed give the same runs.
    again = runner.run_experiment(cfg, tmp_path / "again", workers=1, progress=False)
    assert again["controllers"] == results["controllers"]


def test_missing_networks_name_the_command(tmp_path, monkeypatch):
    from bioavoid.systems.khepera_q import runner

    monkeypatch.setattr(runner, "shipped_folder", lambda: tmp_path)
    with pytest.raises(FileNotFoundError, match="bioavoid train khepera-q"):
        runner.run_experiment(RunConfig(controllers=("A",), seeds=1, steps=10), tmp_path / "o",
                              workers=1, progress=False)  # fmt: skip


def test_the_learning_defaults_are_the_recipe_defaults():
    from bioavoid.systems.khepera_q.learning import LearnConfig
    from bioavoid.systems.khepera_q.train import learn_config

    assert learn_config(TrainConfig(), "A", 0) == LearnConfig()


def test_the_train_command_writes_into_the_weights_folder(tmp_path, capsys):
    from bioavoid.cli import main

    argv = ["train", "khepera-q", "--out", str(tmp_path / "report"), "--weights",
            str(tmp_path / "nets"), "--controllers", "B", "--seeds", "1", "--steps", "200",
            "--check-every", "100", "--check-steps", "50", "--no-progress"]  # fmt: skip
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert out.startswith("  B seed 0: ") and "wrote 1 networks" in out
    manifest = json.loads((tmp_path / "nets" / MANIFEST).read_text())
    assert manifest["recipe"]["controllers"] == ["B"] and manifest["recipe"]["steps"] == 200
    assert (tmp_path / "nets" / network_name("B", 0)).is_file()
    assert (tmp_path / "report" / "learning_curves.png").is_file()
    assert main([*argv[:-1], "--t-min", "5.0"]) == 2
    assert "--t-min: must be in (0, t0]" in capsys.readouterr().err
