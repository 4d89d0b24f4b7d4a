"""Shared test setup. Tests are grouped by layer: ``unit/`` (the cores, their NumPy
references and the shared Python layers), ``cli/`` (the ``bioavoid`` command) and
``systems/<name>/`` (each system, on MuJoCo; marked ``sim``). The package is
imported from the installed wheel; the NumPy references live beside the unit tests.

``-m "not sim"`` runs what needs no MuJoCo; ``-m "not slow"`` skips the tests that
take seconds each (training, multi-process pools, closed-loop runs).
"""

import os

import pytest

# MuJoCo renders offscreen through EGL (Mesa's software renderer without a GPU).
os.environ.setdefault("MUJOCO_GL", "egl")


@pytest.fixture(scope="session")
def ray_head(tmp_path_factory):
    """The address of a Ray head on 127.0.0.1 with two worker CPUs, started for the
    tests (its workers import the tests' job modules) and stopped after them."""
    import shutil
    import socket
    import subprocess
    import sys
    from pathlib import Path

    pytest.importorskip("ray")
    ray_cli = shutil.which("ray") or str(Path(sys.executable).with_name("ray"))
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    here = Path(__file__).parent
    import bioavoid

    # The workers import the bioavoid under test and the tests' job modules.
    paths = [here / "unit", Path(bioavoid.__file__).parents[1]]
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(str(p.resolve()) for p in paths)}
    env["RAY_USAGE_STATS_ENABLED"] = "0"
    temp = tmp_path_factory.mktemp("ray")
    start = [ray_cli, "start", "--head", "--node-ip-address=127.0.0.1", f"--port={port}",
             "--num-cpus=2", "--include-dashboard=false", "--disable-usage-stats",
             f"--temp-dir={temp}"]  # fmt: skip
    subprocess.run(start, env=env, check=True, capture_output=True, timeout=120)
    address = f"127.0.0.1:{port}"
    try:
        yield address
    finally:
        import ray

        ray.shutdown()
        _kill_processes_naming(str(temp))


def _kill_processes_naming(text: str) -> None:
    """SIGKILL the processes whose command line contains ``text`` (this head's own:
    they name its temp folder), not every Ray process on the machine."""
    import signal
    from pathlib import Path

    for proc in Path("/proc").iterdir():
        if not proc.name.isdigit() or int(proc.name) == os.getpid():
            continue
        try:
            cmdline = (proc / "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
        except OSError:
            continue
        if text in cmdline:
            try:
                os.kill(int(proc.name), signal.SIGKILL)
            except ProcessLookupError:
                pass
