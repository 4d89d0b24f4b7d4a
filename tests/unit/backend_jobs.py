"""Jobs for the backend tests, importable by the tests' Ray workers (the Ray head the
tests start puts this folder on its PYTHONPATH)."""

from __future__ import annotations

import os
import signal
from pathlib import Path


def square(job: tuple[int, str]) -> dict:
    """Job k: k², and job 2 raises."""
    k, _ = job
    if k == 2:
        raise ValueError("job 2: bad input")
    return {"job": k, "square": k * k}


def read_file(job: dict) -> dict:
    """The file the job names, read where the job runs: its text, the folder it was
    read from (a folder is not a file the backend names back), the path as seen."""
    path = job["file"]
    return {"text": Path(path).read_text(), "folder": str(Path(path).parent), "path": path,
            "is_path": isinstance(path, Path), "lp": os.environ.get("LP_NUM_THREADS")}  # fmt: skip


def write_file(job: dict) -> dict:
    """Write to the file the job names."""
    Path(job["file"]).write_text("changed")
    return {}


def crash_once(job: tuple[int, str]) -> dict:
    """Job 3 kills its own worker process the first time (a flag file), then works."""
    k, flag_dir = job
    flag = Path(flag_dir) / f"crashed{k}"
    if k == 3 and not flag.exists():
        flag.touch()
        os.kill(os.getpid(), signal.SIGKILL)
    return {"job": k, "square": k * k}


def crash_always(job: tuple[int, str]) -> dict:
    """Job 1 kills its worker every time, leaving a file per attempt."""
    k, flag_dir = job
    if k == 1:
        (Path(flag_dir) / f"attempt-{os.getpid()}").touch()
        os.kill(os.getpid(), signal.SIGKILL)
    return {"job": k}


def trial(config, *, seed: int, index: int) -> dict:
    """A sweep trial of the tests' toy system: success when gain · (seed + index) is
    even; a negative gain raises."""
    if config.gain < 0:
        raise ValueError(f"gain: must be >= 0, got {config.gain}")
    score = config.gain * (seed + index)
    return {"success": int(score % 2 == 0), "score": float(score), "label": config.label}
