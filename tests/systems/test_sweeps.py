"""Each system's sweep job (``bioavoid sweep SYSTEM``) is the trial its run would give
at that seed and index: gecko's course seeds, khepera-lgmd's corridor variants,
khepera-q's learning seeds and car's random starts; bad fields are named."""

from __future__ import annotations

import csv

import pytest
from bioavoid.cli import main
from bioavoid.errors import ConfigError

pytestmark = [pytest.mark.sim, pytest.mark.slow]


def test_hexapod_trial_k_is_the_runs_trial_k():
    from bioavoid.systems.hexapod import runner
    from bioavoid.systems.hexapod.perception import Sensing
    from bioavoid.systems.hexapod.sweep import SweepConfig, trial
    from bioavoid.systems.hexapod.weights import shipped_weights

    got = trial(SweepConfig(controller="lstm", perception="nearness", path_m=2.0), seed=4,
                index=1)  # fmt: skip
    weights = str(shipped_weights("nearness"))
    ref = runner.run_job(runner.Job("trial", "lstm", 1, 4, weights, path_m=2.0,
                                    sensing=Sensing(perception="nearness")))  # fmt: skip
    assert (got["outcome"], got["sim_time_s"]) == (ref["outcome"], round(ref["sim_time_s"], 6))
    assert got["walked_m"] == round(ref["path_m"], 6)
    with pytest.raises(ConfigError) as info:
        SweepConfig(controller="all")
    assert info.value.field == "controller"


def test_gecko_trial_k_of_seed_0_is_the_runs_course_k():
    from bioavoid.systems.gecko.loop import TrialConfig, run_trial
    from bioavoid.systems.gecko.runner import EVAL_SEED0
    from bioavoid.systems.gecko.sweep import SweepConfig, trial

    got = trial(SweepConfig(t_max_s=60.0), seed=0, index=1)
    ref = run_trial(TrialConfig(seed=EVAL_SEED0 + 1, t_max_s=60.0))
    assert got["success"] == int(ref["success"]) and got["outcome"] == ref["outcome"]
    assert got["time_to_goal_s"] == ref["time_to_goal_s"]
    assert got["classes"] == " ".join(ref["classes"])
    other = trial(SweepConfig(t_max_s=60.0), seed=1, index=1)  # course 2001: other props
    assert other["path_m"] != got["path_m"]
    with pytest.raises(ConfigError) as info:
        SweepConfig(rho_max=-1.0)
    assert info.value.field == "rho_max"


def test_khepera_lgmd_trial_k_is_the_runs_corridor_variant_k():
    from bioavoid.systems.khepera_lgmd.protocol import RunConfig
    from bioavoid.systems.khepera_lgmd.runner import jobs_of, run_job
    from bioavoid.systems.khepera_lgmd.sweep import SweepConfig, trial

    jobs = [j for j in jobs_of(RunConfig(seed=3, trials=2, compare_summations=False,
                                         sweep_variants=0)) if j.variant >= 0]  # fmt: skip
    for job in jobs:
        ref = run_job(job)["trials"][0]
        got = trial(SweepConfig(), seed=3, index=job.variant)
        assert (got["success"], got["collisions"]) == (int(ref["success"]), ref["collisions"])
        assert got["min_clearance_m"] == round(ref["min_clearance_m"], 6)
    with pytest.raises(ConfigError) as info:
        SweepConfig(kc=0.0)
    assert info.value.field == "kc"


def test_khepera_q_trial_k_of_seed_0_learns_as_the_recipes_seed_k():
    from bioavoid.systems.khepera_q.sweep import SweepConfig, trial
    from bioavoid.systems.khepera_q.train import TrainConfig, train_one

    small = {"steps": 3000, "check_every": 1500, "check_steps": 300}
    got = trial(SweepConfig(controller="B", eval_steps=200, **small), seed=0, index=1)
    ref = train_one((TrainConfig(controllers=("B",), seeds=2, **small), "B", 1, {}))
    assert got["steps_to_learn"] == ref["steps_to_learn"]
    assert got["steps_run"] == ref["steps_run"] == 3000
    assert got["learn_collisions"] == sum(ref["collisions"])
    with pytest.raises(ConfigError) as info:
        SweepConfig(lr=2.0)
    assert info.value.field == "lr"
    with pytest.raises(ConfigError) as info:
        SweepConfig(eval_steps=0)
    assert info.value.field == "eval_steps"


def test_car_trial_k_is_the_runs_random_start_k():
    from bioavoid._lstm import Lstm
    from bioavoid.systems.car.evaluation import evaluate_policy
    from bioavoid.systems.car.policy import shipped_policy
    from bioavoid.systems.car.runner import RECIPE_ENV
    from bioavoid.systems.car.sweep import SweepConfig, trial

    lstm = Lstm.from_state_dict(shipped_policy("bioavoid", 1).state_dict(), "softmax")
    env = {**RECIPE_ENV["bioavoid"], "time_limit": 400}
    _, infos = evaluate_policy(lstm, "moving", n=6, seed=2, env_kwargs=env)
    for k in (0, 5):
        got = trial(SweepConfig(policy_seed=1, condition="moving"), seed=2, index=k)
        assert (got["outcome"], got["steps"]) == (infos[k]["outcome"], int(infos[k]["step"]))
    with pytest.raises(ConfigError) as info:
        SweepConfig(policy="authors_dynamic_obs", engine="mujoco")
    assert info.value.field == "engine"


@pytest.mark.parametrize(
    ("system", "grid", "metric"),
    [
        ("gecko", 'mode = ["open", "paper"]', "success"),
        ("khepera-lgmd", "u0 = [4.0, 6.0]", "success"),
        ("khepera-q", 'controller = ["A"]', "learned"),
        ("car", 'condition = ["open", "static"]', "goal"),
    ],
)  # fmt: skip
def test_each_system_sweeps_from_the_command_line(tmp_path, system, grid, metric):
    extra = "[sweep.set]\nsteps = 1500\ncheck_every = 1500\ncheck_steps = 200\n" \
            "eval_steps = 200\n" if system == "khepera-q" else ""  # fmt: skip
    (tmp_path / "g.toml").write_text(f"[sweep]\nseeds = [0]\n{extra}[sweep.grid]\n{grid}\n")
    out = tmp_path / "out"
    assert main(["sweep", system, "--grid", str(tmp_path / "g.toml"), "--out", str(out),
                 "--no-progress", "--workers", "1"]) == 0  # fmt: skip
    rows = list(csv.DictReader(open(out / "sweep.csv")))
    assert rows and all(r["status"] == "ok" and r[metric] in ("0", "1") for r in rows)
    assert any(p.name.startswith("sweep_") for p in out.glob("*.png"))
    (tmp_path / "bad.toml").write_text("[sweep]\nseeds = [0]\n[sweep.grid]\nnot_a_field = [1]\n")
    assert main(["sweep", system, "--grid", str(tmp_path / "bad.toml"), "--out",
                 str(tmp_path / "bad")]) == 2  # fmt: skip
