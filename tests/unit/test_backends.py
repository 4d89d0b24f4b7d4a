"""bioavoid.evaluation.backends: the same jobs give the same results on the local pool
and on Ray; a job's own error comes back by its index, the others complete; files a
job names travel to Ray workers as data; a dead Ray worker's job is rerun."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import backend_jobs
import pytest
from bioavoid.evaluation import backends
from bioavoid.evaluation.backends import JobFailure, run_jobs, use_backend
from bioavoid.evaluation.parallel import imap_unordered

pytestmark = pytest.mark.slow


def _by_index(outcomes) -> dict:
    return dict(outcomes)


def test_unknown_backend_and_a_stray_address_are_named():
    with pytest.raises(ValueError, match="backend"), use_backend("dask"):
        pass
    with pytest.raises(ValueError, match="address"), use_backend("local", "127.0.0.1:1"):
        pass


def test_without_ray_the_error_names_the_extra(monkeypatch):
    monkeypatch.setitem(sys.modules, "ray", None)
    with pytest.raises(ImportError, match=r"bioavoid\[ray\]"), use_backend("ray"):
        pass
    # The local backend needs no Ray.
    jobs = [(k, "") for k in range(4)]
    with use_backend("local"):
        out = _by_index(run_jobs(backend_jobs.square, jobs, 2))
    assert out[3] == {"job": 3, "square": 9}


def test_local_failures_come_back_by_index_and_the_rest_complete():
    jobs = [(k, "") for k in range(5)]
    out = _by_index(run_jobs(backend_jobs.square, jobs, 2))
    assert sorted(out) == [0, 1, 2, 3, 4]
    assert isinstance(out[2], JobFailure) and out[2].index == 2
    assert out[2].error == "ValueError" and "job 2: bad input" in out[2].message
    assert "backend_jobs.py" in out[2].traceback
    assert [out[k]["square"] for k in (0, 1, 3, 4)] == [0, 1, 9, 16]


def test_local_workers_that_keep_dying_are_reported_as_lost(tmp_path):
    jobs = [(k, str(tmp_path)) for k in range(3)]
    out = _by_index(run_jobs(backend_jobs.crash_always, jobs, 2, warn=lambda m: None))
    assert sorted(out) == [0, 1, 2]
    assert isinstance(out[1], JobFailure) and out[1].error == "WorkerLost"
    # The pool's last restart gone, the jobs it had not finished are lost with job 1.
    for k in (0, 2):
        assert out[k] == {"job": k} or (isinstance(out[k], JobFailure)
                                        and out[k].error == "WorkerLost")  # fmt: skip
    assert len(list(tmp_path.glob("attempt-*"))) == 3  # the first pool and 2 restarts


def test_file_refs_walk_dataclasses_dicts_and_tuples(tmp_path):
    import dataclasses
    from dataclasses import dataclass

    @dataclass(frozen=True)
    class Job:
        weights: str
        model: Path
        name: str = "lstm"

    w, m = tmp_path / "w.npz", tmp_path / "m.onnx"
    w.write_bytes(b"weights")
    m.write_bytes(b"model")
    (tmp_path / "v.mp4").write_bytes(b"an earlier video")
    job = {"a": Job(str(w), m), "b": (str(tmp_path / "v.mp4"), "lstm", 3)}
    files: dict[str, bytes] = {}
    packed = backends._pack_files(job, files)
    assert sorted(files.values()) == [b"model", b"weights"]
    assert isinstance(packed["a"].weights, backends._FileRef)
    assert packed["b"] == job["b"]  # an output (a video) and plain strings stay
    assert job["a"].weights == str(w)  # the job itself is not changed
    # A dict subclass, a set and a dataclass field derived in __post_init__.
    from collections import defaultdict

    tree = defaultdict(list, {"w": [str(w)]})
    packed_tree = backends._pack_files({"d": tree, "s": {str(m)}}, files)
    assert isinstance(packed_tree["d"], defaultdict) and packed_tree["d"].default_factory is list
    assert isinstance(packed_tree["d"]["w"][0], backends._FileRef)
    assert isinstance(next(iter(packed_tree["s"])), backends._FileRef)

    @dataclass(frozen=True)
    class Derived:
        weights: str
        sig: str = dataclasses.field(init=False)

        def __post_init__(self) -> None:
            object.__setattr__(self, "sig", self.weights + ".sig")

    d = backends._pack_files(Derived(str(w)), files)
    got, _ = backends._unpack_files(d, files)
    assert got.sig == got.weights + ".sig" and got.weights != str(w)
    unpacked, back = backends._unpack_files(packed, files)
    assert isinstance(unpacked["a"].model, Path) and isinstance(unpacked["a"].weights, str)
    assert Path(unpacked["a"].weights).read_bytes() == b"weights"
    assert Path(unpacked["a"].weights) != w and back[unpacked["a"].weights] == str(w)
    assert unpacked["a"].name == "lstm"


def test_files_inside_the_package_are_not_sent():
    import bioavoid

    inside = Path(bioavoid.__file__)
    files: dict[str, bytes] = {}
    packed = backends._pack_files({"f": str(inside)}, files)
    assert not files  # read from the worker's own install: a path inside the package
    assert packed["f"] == backends._PackageRef("__init__.py", str(inside), False)


# -- on a Ray head with two workers ---------------------------------------------------
def test_ray_gives_the_local_results_and_failures(ray_head):
    jobs = [(k, "") for k in range(6)]
    local = _by_index(run_jobs(backend_jobs.square, jobs, 2))
    with use_backend("ray", ray_head):
        remote = _by_index(run_jobs(backend_jobs.square, jobs, 2))
    assert sorted(remote) == list(range(6))
    for k in range(6):
        if k == 2:
            assert isinstance(remote[k], JobFailure)
            assert (remote[k].error, remote[k].message) == (local[k].error, local[k].message)
        else:
            assert remote[k] == local[k]


def test_ray_raises_a_jobs_own_exception_as_it_was(ray_head):
    jobs = [(k, "") for k in range(4)]
    with use_backend("ray", ray_head), pytest.raises(ValueError, match="job 2: bad input"):
        list(imap_unordered(backend_jobs.square, jobs, 2))


def test_files_travel_to_ray_workers_as_data(ray_head, tmp_path, monkeypatch):
    f = tmp_path / "weights.txt"
    f.write_text("the weights")
    monkeypatch.setenv("LP_NUM_THREADS", "3")  # the head was started without it
    with use_backend("ray", ray_head):
        out = _by_index(run_jobs(backend_jobs.read_file, [{"file": f}, {"file": str(f)}], 2))
        run_jobs_done = _by_index(run_jobs(backend_jobs.write_file, [{"file": f}], 1))
        again = _by_index(run_jobs(backend_jobs.read_file, [{"file": f}], 1))
    for k, is_path in ((0, True), (1, False)):
        assert out[k]["text"] == "the weights"
        assert "bioavoid-ray-files" in out[k]["folder"]  # the worker read its own copy
        assert out[k]["path"] == (f if is_path else str(f))  # named back as given
        assert out[k]["is_path"] is is_path and out[k]["lp"] == "3"
    # A job that writes to its copy (root may, read-only or not) changes neither the
    # driver's file nor what the next job reads: a copy is used only if its hash holds.
    assert run_jobs_done == {0: {}} or isinstance(run_jobs_done[0], JobFailure)
    assert f.read_text() == "the weights" and again[0]["text"] == "the weights"


def test_package_files_are_read_from_the_workers_install(ray_head):
    import bioavoid

    inside = Path(bioavoid.__file__).parent / "py.typed"
    with use_backend("ray", ray_head):
        out = _by_index(run_jobs(backend_jobs.read_file, [{"file": inside}], 1))
    assert out[0]["path"] == inside and "bioavoid-ray-files" not in out[0]["folder"]


def test_a_dead_ray_worker_is_rerun(ray_head, tmp_path):
    jobs = [(k, str(tmp_path)) for k in range(6)]
    with use_backend("ray", ray_head):
        out = _by_index(run_jobs(backend_jobs.crash_once, jobs, 2))
    assert (tmp_path / "crashed3").exists()  # job 3's first worker died
    assert out == {k: {"job": k, "square": k * k} for k in range(6)}


def test_a_ray_job_whose_workers_keep_dying_is_lost_not_hung(ray_head, tmp_path):
    jobs = [(k, str(tmp_path)) for k in range(3)]
    with use_backend("ray", ray_head):
        out = _by_index(run_jobs(backend_jobs.crash_always, jobs, 2))
    assert isinstance(out[1], JobFailure) and out[1].error == "WorkerLost"
    # Tried once and rerun RAY_TASK_RETRIES times; on Ray the other jobs are not lost.
    assert len(list(tmp_path.glob("attempt-*"))) == backends.RAY_TASK_RETRIES + 1
    assert out[0] == {"job": 0} and out[2] == {"job": 2}


def test_a_function_of_the_drivers_own_script_runs_on_ray(ray_head, tmp_path):
    import subprocess

    script = tmp_path / "script.py"
    script.write_text(
        "from bioavoid.evaluation.backends import run_jobs, use_backend\n"
        "def triple(x):\n    return 3 * x\n"
        'if __name__ == "__main__":\n'
        f"    with use_backend('ray', {ray_head!r}):\n"
        "        print(sorted(run_jobs(triple, [1, 2, 3], 2)))\n"
    )
    import bioavoid

    # The bioavoid under test, wherever it is imported from.
    env = {**os.environ, "PYTHONPATH": str(Path(bioavoid.__file__).parents[1])}
    out = subprocess.run([sys.executable, str(script)], capture_output=True, text=True,
                         timeout=300, cwd=tmp_path, env=env)  # fmt: skip
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip().splitlines()[-1] == "[(0, 3), (1, 6), (2, 9)]"
