"""bioavoid.evaluation.sweep on a toy system: the grid file's checks, the jobs it
plans, the table, the summary and the plot; failures by config and seed; Ctrl-C
keeps the rows done."""

from __future__ import annotations

import csv
import json
from dataclasses import dataclass
from types import SimpleNamespace

import pytest
from bioavoid.config import option
from bioavoid.errors import ConfigError
from bioavoid.evaluation import sweep as S


@dataclass(frozen=True)
class ToyConfig:
    gain: float = option(1.0, "gain")
    label: str = option("a", "label")


TOY = SimpleNamespace(name="toy", config=ToyConfig, sweep_config=ToyConfig,
                      sweep_entry="backend_jobs:trial", headline="success")  # fmt: skip


def _grid(tmp_path, text: str):
    p = tmp_path / "grid.toml"
    p.write_text(text)
    return S.load_grid(p)


def test_the_grid_plans_point_by_seed_by_trial(tmp_path):
    g = _grid(tmp_path, '[sweep]\nseeds = [0, 1]\ntrials = 2\n[sweep.set]\nlabel = "b"\n'
              "[sweep.grid]\ngain = [1, 2.5]\n")  # fmt: skip
    jobs = S.plan_sweep(TOY, g)
    assert len(jobs) == 8
    assert [(dict(j.point)["gain"], j.seed, j.index) for j in jobs[:4]] == [
        (1, 0, 0), (1, 0, 1), (1, 1, 0), (1, 1, 1)]  # fmt: skip
    assert jobs[0].config == ToyConfig(gain=1.0, label="b")
    assert jobs[4].config.gain == 2.5


@pytest.mark.parametrize(
    ("text", "field"),
    [
        ("[other]\n", "sweep"),
        ("[sweep]\ntrials = 2\n", "seeds"),
        ("[sweep]\nseeds = [0, 0]\n", "seeds"),
        ("[sweep]\nseeds = [-1]\n", "seeds"),
        ("[sweep]\nseeds = 3\n", "seeds"),
        ("[sweep]\nseeds = [0]\ntrials = 0\n", "trials"),
        ("[sweep]\nseeds = [0]\nrepeats = 2\n", "repeats"),
        ("[sweep]\nseeds = [0]\n[sweep.grid]\ngain = 2\n", "grid.gain"),
        ("[sweep]\nseeds = [0]\n[sweep.grid]\ngain = []\n", "grid.gain"),
        ("[sweep]\nseeds = [0]\n[sweep.grid]\ngain = [1, 1]\n", "grid.gain"),
        ("[sweep]\nseeds = [0]\n[sweep.set]\ngain = 1\n[sweep.grid]\ngain = [1, 2]\n",
         "grid.gain"),
        ("[sweep\n", "grid"),
    ],
)  # fmt: skip
def test_bad_grid_files_name_the_key_and_the_file(tmp_path, text, field):
    with pytest.raises(ConfigError) as info:
        _grid(tmp_path, text)
    assert info.value.field == field and "grid.toml" in str(info.value)


def test_unknown_and_bad_fields_are_named_before_anything_runs(tmp_path):
    with pytest.raises(ConfigError) as info:
        S.plan_sweep(TOY, _grid(tmp_path, "[sweep]\nseeds = [0]\n[sweep.grid]\ngian = [1]\n"))
    assert info.value.field == "gian"
    with pytest.raises(ConfigError) as info:
        S.plan_sweep(TOY, _grid(tmp_path, '[sweep]\nseeds = [0]\n[sweep.grid]\ngain = ["x"]\n'))
    assert info.value.field == "gain"
    with pytest.raises(FileNotFoundError, match="grid"):
        S.load_grid(tmp_path / "none.toml")
    with pytest.raises(ValueError, match="no sweep"):
        S.plan_sweep(SimpleNamespace(**{**vars(TOY), "sweep_entry": None}),
                     _grid(tmp_path, "[sweep]\nseeds = [0]\n"))  # fmt: skip


@pytest.mark.slow
def test_the_table_summary_and_plot(tmp_path):
    g = _grid(tmp_path, "[sweep]\nseeds = [0, 1, 2]\ntrials = 2\n[sweep.grid]\n"
              "gain = [1, 2, -1]\n")  # fmt: skip
    told: list[str] = []
    result = S.run_sweep(TOY, g, tmp_path / "out", workers=2, progress=False, log=told.append)
    rows = list(csv.DictReader(open(tmp_path / "out" / "sweep.csv")))
    assert len(rows) == 18 and [int(r["job"]) for r in rows] == list(range(18))
    ok = [r for r in rows if r["status"] == "ok"]
    assert len(ok) == 12
    for r in ok:
        gain, seed, index = float(r["gain"]), int(r["seed"]), int(r["index"])
        assert float(r["score"]) == gain * (seed + index)
        assert int(r["success"]) == int(gain * (seed + index) % 2 == 0)
    # gain −1 fails in every job, each reported by its values, seed and trial.
    failed = [r for r in rows if r["status"] == "failed"]
    assert len(failed) == 6 and all(float(r["gain"]) == -1 for r in failed)
    assert all("gain: must be >= 0" in r["error"] for r in failed)
    assert len(told) == 6 and "gain=-1" in told[0] and "seed" in told[0]
    data = json.loads((tmp_path / "out" / "sweep.json").read_text())
    assert [(f["point"], f["seed"], f["index"]) for f in data["failures"]][:2] == [
        ({"gain": -1}, 0, 0), ({"gain": -1}, 0, 1)]  # fmt: skip
    assert "Traceback" in data["failures"][0]["traceback"]
    # Gain 1: score seed+index is even in 3 of 6 jobs; gain 2 always.
    by_gain = {e["value"]: e for e in result["summary"]["gain"]}
    assert by_gain[1]["n"] == 6 and by_gain[1]["mean"] == pytest.approx(0.5)
    assert by_gain[2]["mean"] == pytest.approx(1.0) and -1 not in by_gain
    lo, hi = by_gain[1]["ci95"]
    assert lo < 0.5 < hi  # Wilson for a 0/1 metric
    assert (tmp_path / "out" / "sweep_gain.png").stat().st_size > 5000
    assert data["backend"] == "local" and data["interrupted"] is False


def test_ctrl_c_keeps_the_rows_done(tmp_path, monkeypatch):
    from bioavoid.evaluation import backends

    def two_then_interrupt(fn, jobs, workers, **kw):
        for k in (1, 0):
            yield k, fn(jobs[k])
        raise KeyboardInterrupt

    monkeypatch.setattr(backends, "run_jobs", two_then_interrupt)
    g = _grid(tmp_path, "[sweep]\nseeds = [0, 1, 2]\n[sweep.grid]\ngain = [1, 2]\n")
    with pytest.raises(KeyboardInterrupt):
        S.run_sweep(TOY, g, tmp_path / "out", workers=1, progress=False, plots=False)
    rows = list(csv.DictReader(open(tmp_path / "out" / "sweep.csv")))
    assert [r["job"] for r in rows] == ["0", "1"]
    data = json.loads((tmp_path / "out" / "sweep.json").read_text())
    assert data["interrupted"] is True and data["done"] == 2 and data["jobs"] == 6


def test_intervals_of_a_continuous_metric():
    mean, lo, hi = S._interval([1.0, 2.0, 3.0, 4.0], binary=False)
    assert mean == 2.5 and hi - mean == pytest.approx(1.96 * (5 / 3) ** 0.5 / 2)
    assert lo == pytest.approx(2 * mean - hi)
    assert S._interval([3.5], binary=False) == (3.5, None, None)
    # A count that happens to be 0 or 1 at one value keeps the normal interval.
    rows = [{"status": "ok", "g": g, "m": m} for g, m in ((1, 0), (1, 1), (2, 3), (2, 5))]
    by = {e["value"]: e for e in S.summarise(rows, ["g"], "m")["g"]}
    lo, hi = by[1]["ci95"]
    assert hi - 0.5 == pytest.approx(1.96 * 0.5**0.5 / 2**0.5)  # not Wilson's
    rows.append({"status": "ok", "g": 2, "m": None})
    assert S.summarise(rows, ["g"], "m")["g"][1]["missing"] == 1


def test_an_unknown_metric_and_a_clashing_one_are_named(tmp_path):
    g = _grid(tmp_path, '[sweep]\nseeds = [0]\nmetric = "sucess"\n')
    with pytest.raises(ConfigError) as info:
        S.run_sweep(TOY, g, tmp_path / "a", workers=1, progress=False, plots=False)
    assert info.value.field == "metric" and "success" in str(info.value)
    g = _grid(tmp_path, '[sweep]\nseeds = [0]\n[sweep.grid]\nlabel = ["a"]\n')
    with pytest.raises(ValueError, match="'label'.*also a column"):
        S.run_sweep(TOY, g, tmp_path / "b", workers=1, progress=False, plots=False)
    with pytest.raises(ValueError, match="workers"):
        S.run_sweep(TOY, _grid(tmp_path, "[sweep]\nseeds = [0]\n"), tmp_path / "c", workers=0)


def test_the_example_grids_plan():
    import re
    from pathlib import Path

    from bioavoid.systems import get

    folder = Path(__file__).parents[2] / "examples" / "sweeps"
    files = sorted(folder.glob("*.toml"))
    assert len(files) == 5
    for path in files:
        # Each file's first line is the command that runs it.
        name = re.match(r"# bioavoid sweep (\S+) --grid", path.read_text()).group(1)
        jobs = S.plan_sweep(get(name), S.load_grid(path))
        assert len(jobs) >= 10, path.name
