"""``bioavoid sweep hexapod``: eight aimed trials over two seeds give the same rows,
field for field, on the local pool and on a Ray head with two workers, also when a
Ray worker is killed in the middle; a failing job is reported by its config and seed
while the others complete; the local backend needs no Ray."""

from __future__ import annotations

import csv
import json
import os
import signal
import sys
import threading
import time
from pathlib import Path

import pytest
from bioavoid.cli import main

pytestmark = [pytest.mark.sim, pytest.mark.slow]

GRID = """
[sweep]
seeds = [0, 1]
trials = 2
[sweep.set]
controller = "lstm"
perception = "nearness"
path_m = 2.0
[sweep.grid]
lstm_gain = [0.5, 1.0]
"""


def _rows(folder) -> list[dict]:
    return list(csv.DictReader(open(folder / "sweep.csv")))


@pytest.fixture(scope="module")
def local_sweep(tmp_path_factory):
    """The grid on the local pool (two workers)."""
    d = tmp_path_factory.mktemp("sweep")
    (d / "grid.toml").write_text(GRID)
    assert main(["sweep", "hexapod", "--grid", str(d / "grid.toml"), "--out", str(d / "local"),
                 "--workers", "2", "--no-progress"]) == 0  # fmt: skip
    return d


def test_the_local_sweep_writes_its_table_and_plot(local_sweep):
    rows = _rows(local_sweep / "local")
    assert len(rows) == 8 and {r["status"] for r in rows} == {"ok"}
    assert {(r["lstm_gain"], r["seed"], r["index"]) for r in rows} == {
        (g, s, i) for g in ("0.5", "1.0") for s in ("0", "1") for i in ("0", "1")}  # fmt: skip
    data = json.loads((local_sweep / "local" / "sweep.json").read_text())
    assert [e["n"] for e in data["summary"]["lstm_gain"]] == [4, 4]
    assert (local_sweep / "local" / "sweep_lstm_gain.png").stat().st_size > 5000


def test_a_ray_sweep_equals_the_local_one_field_for_field(local_sweep, ray_head):
    out = local_sweep / "ray"
    assert main(["sweep", "hexapod", "--grid", str(local_sweep / "grid.toml"), "--out", str(out),
                 "--backend", "ray", "--address", ray_head, "--no-progress"]) == 0  # fmt: skip
    assert _rows(out) == _rows(local_sweep / "local")
    assert json.loads((out / "sweep.json").read_text())["backend"] == "ray"


def _task_workers() -> list[int]:
    """PIDs of the Ray workers running a job now (Ray titles them ``ray::_ray_task``)."""
    pids = []
    for proc in Path("/proc").iterdir():
        if proc.name.isdigit():
            try:
                if (proc / "cmdline").read_bytes().startswith(b"ray::_ray_task"):
                    pids.append(int(proc.name))
            except OSError:
                continue
    return pids


def _kill_one_task_worker(killed: list[int], stop: threading.Event) -> None:
    """Kill the first Ray worker seen running a job, half a second into it."""
    while not stop.is_set() and not killed:
        for pid in _task_workers():
            time.sleep(0.5)  # in the middle of its trial
            try:
                os.kill(pid, signal.SIGKILL)
                killed.append(pid)
            except ProcessLookupError:
                continue
            return
        time.sleep(0.05)


def test_a_ray_worker_killed_mid_sweep_loses_nothing(local_sweep, ray_head):
    out = local_sweep / "ray_killed"
    killed: list[int] = []
    stop = threading.Event()
    killer = threading.Thread(target=_kill_one_task_worker, args=(killed, stop), daemon=True)
    killer.start()
    try:
        code = main(["sweep", "hexapod", "--grid", str(local_sweep / "grid.toml"),
                     "--out", str(out), "--backend", "ray", "--address", ray_head,
                     "--no-progress"])  # fmt: skip
    finally:
        stop.set()
        killer.join(10)
    assert killed, "no Ray worker was running a job to kill"
    assert code == 0
    assert _rows(out) == _rows(local_sweep / "local")


@pytest.mark.parametrize("backend", ["local", "ray"])
def test_a_failing_job_is_reported_by_config_and_seed(tmp_path, backend, request, capsys):
    # Seed 1000 is past the hexapod's arenas: its trials raise where they run.
    (tmp_path / "grid.toml").write_text(GRID.replace("seeds = [0, 1]", "seeds = [0, 1000]")
                                        .replace("trials = 2", "trials = 1"))  # fmt: skip
    argv = ["sweep", "hexapod", "--grid", str(tmp_path / "grid.toml"), "--out",
            str(tmp_path / "out"), "--no-progress", "--backend", backend]  # fmt: skip
    if backend == "ray":
        argv += ["--address", request.getfixturevalue("ray_head")]
    assert main(argv) == 1
    rows = _rows(tmp_path / "out")
    assert [r["status"] for r in rows] == ["ok", "failed", "ok", "failed"]
    assert all(r["seed"] == "1000" and "seed" in r["error"] for r in rows if r["status"] != "ok")
    text = capsys.readouterr().out
    assert "failed: job 1 {'lstm_gain': 0.5} seed 1000 trial 0: ValueError" in text
    assert "failed: job 3 {'lstm_gain': 1.0} seed 1000 trial 0" in text


def test_the_local_backend_needs_no_ray(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "ray", None)
    (tmp_path / "grid.toml").write_text(GRID.replace("seeds = [0, 1]", "seeds = [0]")
                                        .replace("trials = 2", "trials = 1")
                                        .replace("[0.5, 1.0]", "[1.0]"))  # fmt: skip
    argv = ["sweep", "hexapod", "--grid", str(tmp_path / "grid.toml"), "--no-progress"]
    assert main([*argv, "--out", str(tmp_path / "out"), "--workers", "1"]) == 0
    assert len(_rows(tmp_path / "out")) == 1
    assert main([*argv, "--out", str(tmp_path / "r"), "--backend", "ray"]) == 2
