"""bioavoid.systems: the registry of reproduced systems."""

from __future__ import annotations

import dataclasses
import subprocess
import sys

import gymnasium
import pytest
from bioavoid.evaluation.report import Figure, Report
from bioavoid.systems import Paper, System, get, register, systems
from bioavoid.systems.hexapod import RunConfig, TrainConfig


def test_hexapod_is_registered_with_its_paper_envs_and_configs():
    known = systems()
    # In the order of the seeds (the papers' order), not of the names.
    assert "hexapod" in known
    assert list(known) == sorted(known, key=lambda n: known[n].paper.seed_file)
    assert list(known)[0] == "hexapod" and list(known).index("car") > list(known).index("khepera-q")
    hexapod = get("hexapod")
    assert hexapod.paper.citation == "cizek2017"
    assert hexapod.paper.seed_file.startswith("000_")
    assert hexapod.config is RunConfig and hexapod.train_config is TrainConfig
    for env in hexapod.envs:
        assert env.id in gymnasium.registry
        assert gymnasium.spec(env.id).max_episode_steps == env.max_episode_steps
    with pytest.raises(ValueError, match="unknown system 'walker'"):
        get("walker")


def test_register_refuses_a_taken_name_or_env_id():
    hexapod = get("hexapod")
    with pytest.raises(ValueError, match="already registered"):
        register(dataclasses.replace(hexapod, summary="another"))
    with pytest.raises(ValueError, match="env id"):
        register(dataclasses.replace(hexapod, name="copy"))
    assert "copy" not in systems()


def test_run_and_train_check_the_config_type(tmp_path):
    hexapod = get("hexapod")
    with pytest.raises(TypeError, match="RunConfig"):
        hexapod.run(TrainConfig(), tmp_path)
    with pytest.raises(TypeError, match="TrainConfig"):
        hexapod.train(RunConfig(), tmp_path)
    untrained = System(
        name="none", summary="", robot="", paper=Paper("x", "", ""), envs=(),
        config=RunConfig, run_entry="bioavoid.systems.hexapod.protocol:run",
    )  # fmt: skip
    with pytest.raises(ValueError, match="nothing to train"):
        untrained.train(RunConfig(), tmp_path)


def test_listing_the_systems_does_not_load_mujoco():
    code = (
        "import sys, bioavoid, bioavoid.systems as s, bioavoid.cli as c; s.systems(); "
        "c.build_parser(); print('mujoco' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_report_summary_holds_paper_and_measured(tmp_path):
    fig = Figure("trials_lstm", "trials, lstm", {"successes": 1, "n": 2}, "1/2", "17/20", "17/20")
    report = Report("hexapod", "cizek2017", [fig], {}, "table", tmp_path, wall_s=12.34)
    summary = report.summary()
    assert summary["paper"] == {"trials_lstm": "17/20"}
    assert summary["measured"] == {"trials_lstm": {"successes": 1, "n": 2}}
    assert summary["wall_s"] == 12.3 and summary["paper_citation"] == "cizek2017"
