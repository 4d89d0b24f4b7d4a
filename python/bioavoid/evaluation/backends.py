"""Where jobs run: one interface, two backends.

Every experiment, fit and training run of bioavoid is a list of independent jobs,
each a pure function of its data (a config and a seed). They run on a *backend*:

* ``local`` (the default): spawned worker processes on this machine
  (:func:`bioavoid.evaluation.parallel.local_imap_unordered`); nothing to install.
* ``ray``: tasks on a Ray cluster (``pip install 'bioavoid[ray]'``) at ``address``
  (default: Ray's own ``RAY_ADDRESS``, else a Ray instance started on this machine
  with ``workers`` CPUs).

:func:`use_backend` selects the backend for the code inside it (the command line's
``--backend`` and ``--address``); :func:`bioavoid.evaluation.parallel.imap_unordered`,
which every system's runner and trainer calls, goes to it, so ``bioavoid run``,
``bioavoid train`` and ``bioavoid sweep`` run unchanged on either. :func:`run_jobs`
is the form that keeps going past a failing job: it gives each job's result or its
:class:`JobFailure`, by job index.

What travels to a Ray worker (``docs/cluster.md``):

* the function by reference (by value if it is defined in the driver's script) and
  the job pickled: the worker runs its own installed bioavoid (the same version as
  the driver's), which builds the MuJoCo models from the job's config;
* every file a job names (a ``str`` or ``Path`` anywhere in it, naming an existing
  file outside the installed package: weights, ONNX models) as data: each distinct
  file goes into Ray's object store once, the worker writes its copy under its temp
  folder (by content hash) and the job sees that path; paths in the result are
  given back as the driver named them. Files a job writes (videos) stay where it ran;
* the environment variables of :data:`FORWARDED_ENV` that are set on the driver.

A worker that dies (a crash, a lost node) has its task rerun by Ray, at most
:data:`RAY_TASK_RETRIES` times; an exception of the job's own is never retried (the
jobs are deterministic: it would raise again).
"""

from __future__ import annotations

import copy
import dataclasses
import hashlib
import os
import pickle
import tempfile
import traceback
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TypeVar

__all__ = [
    "BACKENDS",
    "FORWARDED_ENV",
    "RAY_TASK_RETRIES",
    "JobFailure",
    "current_backend",
    "run_jobs",
    "use_backend",
]

J = TypeVar("J")
R = TypeVar("R")

#: The backends :func:`use_backend` knows.
BACKENDS = ("local", "ray")
#: How many times Ray reruns a task whose worker died (Ray's ``max_retries``).
RAY_TASK_RETRIES = 3
#: Environment variables that travel with a Ray task when the driver sets them:
#: MuJoCo's and Mesa's renderer choices and the thread counts of the numeric libraries.
FORWARDED_ENV = ("MUJOCO_GL", "PYOPENGL_PLATFORM", "LP_NUM_THREADS", "OMP_NUM_THREADS")
#: Files a job writes, never sent as data even when an earlier run left one.
OUTPUT_SUFFIXES = (".mp4", ".avi", ".gif")
_PACKAGE = Path(__file__).resolve().parents[1]


@dataclass(frozen=True)
class JobFailure:
    """A job that raised: its ``index`` in the job list, the exception's type name and
    message, and the traceback where it ran."""

    index: int
    error: str
    message: str
    traceback: str

    def __str__(self) -> str:
        return f"{self.error}: {self.message}"


@dataclass(frozen=True)
class _Backend:
    name: str
    address: str | None = None


_CURRENT = _Backend("local")


def current_backend() -> tuple[str, str | None]:
    """(name, address) of the backend jobs run on now."""
    return _CURRENT.name, _CURRENT.address


@contextmanager
def use_backend(name: str = "local", address: str | None = None) -> Iterator[None]:
    """Run the jobs started inside on backend ``name`` ("local" or "ray"; module
    docstring). ``address``: the Ray cluster's (only with "ray"). Checks that Ray is
    installed before anything runs (ImportError naming the extra)."""
    global _CURRENT
    if name not in BACKENDS:
        raise ValueError(f"backend: expected one of {', '.join(BACKENDS)}, got {name!r}")
    if address is not None and name != "ray":
        raise ValueError("address: only the ray backend takes an address")
    if name == "ray":
        _import_ray()
    previous, _CURRENT = _CURRENT, _Backend(name, address)
    try:
        yield
    finally:
        _CURRENT = previous


def _import_ray() -> Any:
    try:
        import ray
    except ImportError:
        raise ImportError(
            "backend: the ray backend needs Ray: pip install 'bioavoid[ray]'"
        ) from None
    return ray


# -- a job, guarded ------------------------------------------------------------------
class _Guarded:
    """``fn(job)`` as (index, ("ok", result)) or (index, ("failed", (JobFailure, the
    exception pickled or None))): a job's own exception comes back as data, so that
    the other jobs' results are kept."""

    def __init__(self, fn: Callable[[Any], Any]) -> None:
        self.fn = fn

    def __call__(self, item: tuple[int, Any]) -> tuple[int, tuple[str, Any]]:
        index, job = item
        try:
            return index, ("ok", self.fn(job))
        except Exception as exc:  # the job's own failure, reported by its index
            tb = "".join(traceback.format_exception(type(exc), exc, exc.__traceback__))
            try:
                raised: bytes | None = pickle.dumps(exc)
            except Exception:  # an exception that does not pickle travels as text
                raised = None
            return index, ("failed", (JobFailure(index, type(exc).__name__, str(exc), tb), raised))


def run_jobs(
    fn: Callable[[J], R],
    jobs: Sequence[J],
    workers: int,
    *,
    initializer: Callable[[], None] | None = None,
    warn: Callable[[str], None] | None = None,
) -> Iterator[tuple[int, R | JobFailure]]:
    """(index, ``fn(jobs[index])`` or its :class:`JobFailure`) for every job, in
    completion order, on the backend current at the call (``workers`` processes on
    the local one). A job whose workers kept dying is a JobFailure of error
    "WorkerLost": on Ray that job alone; on the local pool, once no pool restart is
    left, every job not finished by then."""
    if workers < 1:
        raise ValueError(f"workers: must be >= 1, got {workers}")
    backend = _CURRENT
    if backend.name == "ray":
        return _ray_outcomes(backend, fn, jobs, workers, initializer, warn)
    return _local_outcomes(fn, jobs, workers, initializer, warn)


def _local_outcomes(
    fn: Callable[[Any], Any],
    jobs: Sequence[Any],
    workers: int,
    initializer: Callable[[], None] | None,
    warn: Callable[[str], None] | None,
) -> Iterator[tuple[int, Any]]:
    from bioavoid.evaluation.parallel import WorkerLostError, _warn, local_imap_unordered

    items = list(enumerate(jobs))
    try:
        for index, (status, value) in local_imap_unordered(
            _Guarded(fn), items, workers, initializer=initializer, warn=warn or _warn
        ):
            yield index, value if status == "ok" else value[0]
    except WorkerLostError as exc:  # no pool restart left
        for position in exc.unfinished:
            index = items[position][0]
            yield index, JobFailure(index, "WorkerLost", str(exc), "")


def ray_imap_unordered(
    fn: Callable[[J], R],
    jobs: Sequence[J],
    workers: int,
    *,
    initializer: Callable[[], None] | None = None,
    warn: Callable[[str], None] | None = None,
) -> Iterator[R]:
    """``fn(job)`` for every job on Ray, in completion order; a job's exception is
    raised again here as it was raised (after cancelling the others)."""
    if workers < 1:
        raise ValueError(f"workers: must be >= 1, got {workers}")
    outcomes = _ray_outcomes(_CURRENT, fn, jobs, workers, initializer, warn, raise_first=True)
    return (value for _, value in outcomes)


# -- Ray ----------------------------------------------------------------------------
_CONNECTED: dict[str, Any] = {}


def _connect(address: str | None, workers: int) -> Any:
    """Ray, connected to ``address`` (or RAY_ADDRESS, or a new local instance with
    ``workers`` CPUs); a connection to another address is closed first."""
    ray = _import_ray()
    target = address or os.environ.get("RAY_ADDRESS") or None
    if ray.is_initialized() and _CONNECTED.get("address", target) != target:
        ray.shutdown()
    if not ray.is_initialized():
        options: dict[str, Any] = {"include_dashboard": False, "log_to_driver": False,
                                   "logging_level": "ERROR"}  # fmt: skip
        if target is None:
            options["num_cpus"] = max(1, workers)
        try:
            ray.init(address=target, **options)
        except ConnectionError as exc:
            raise ConnectionError(f"address: no Ray cluster at {target} ({exc})") from None
        _CONNECTED["address"] = target
        _CONNECTED.pop("task", None)
    if "task" not in _CONNECTED:  # the task function, sent once per connection
        _CONNECTED["task"] = ray.remote(
            num_cpus=1, max_retries=RAY_TASK_RETRIES, retry_exceptions=False
        )(_ray_task)
    return ray


@dataclass(frozen=True)
class _FileRef:
    """A file a job names, sent as data: its content hash, file name, the name the
    driver gave it and whether it was a Path."""

    sha256: str
    name: str
    original: str
    is_path: bool


@dataclass(frozen=True)
class _PackageRef:
    """A file of the installed package a job names: its path inside the package, read
    from the worker's own install."""

    relative: str
    original: str
    is_path: bool


def _file_ref(value: str | os.PathLike[str], files: dict[str, bytes]) -> Any:
    """``value`` as a :class:`_FileRef` or :class:`_PackageRef` if it names an input
    file (an existing file that is not one of :data:`OUTPUT_SUFFIXES`), else itself."""
    try:
        path = Path(value)
        if not path.is_file() or path.suffix.lower() in OUTPUT_SUFFIXES:
            return value
        resolved = path.resolve()
    except (OSError, ValueError):  # a string no file system would take
        return value
    is_path = isinstance(value, Path)
    if _PACKAGE in resolved.parents:
        return _PackageRef(str(resolved.relative_to(_PACKAGE)), os.fspath(value), is_path)
    data = resolved.read_bytes()
    sha = hashlib.sha256(data).hexdigest()
    files.setdefault(sha, data)
    return _FileRef(sha, path.name, os.fspath(value), is_path)


def _walk(obj: Any, leaf: Callable[[Any], Any], rebuild: bool = False) -> Any:
    """``obj`` with ``leaf`` applied to every str, Path and file reference inside its
    dataclasses, dicts (keys and values), lists, tuples and sets (a copy where
    something changed). With ``rebuild``, a dataclass is rebuilt through
    ``dataclasses.replace`` where it can be, so that the fields its ``__post_init__``
    derives follow the new paths (not while the paths are placeholders)."""
    if isinstance(obj, (str, os.PathLike, _FileRef, _PackageRef)):
        return leaf(obj)
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        changed = {}
        for f in dataclasses.fields(obj):
            value = getattr(obj, f.name)
            new = _walk(value, leaf, rebuild)
            if new is not value:
                changed[f.name] = new
        if not changed:
            return obj
        init = {f.name for f in dataclasses.fields(obj) if f.init}
        if rebuild and set(changed) <= init:
            return dataclasses.replace(obj, **changed)
        out = copy.copy(obj)
        for name, value in changed.items():
            object.__setattr__(out, name, value)  # a field outside __init__
        return out
    if isinstance(obj, dict):
        items = [(_walk(k, leaf, rebuild), _walk(v, leaf, rebuild)) for k, v in obj.items()]
        if all(a is k and b is v for (a, b), (k, v) in zip(items, obj.items(), strict=True)):
            return obj
        out_dict = copy.copy(obj)  # keeps a dict subclass's type and state
        out_dict.clear()
        out_dict.update(items)
        return out_dict
    if isinstance(obj, (list, tuple, set, frozenset)):
        seq = [_walk(v, leaf, rebuild) for v in obj]
        if all(a is b for a, b in zip(seq, obj, strict=True)):
            return obj
        if isinstance(obj, tuple) and hasattr(obj, "_fields"):  # a namedtuple
            return type(obj)(*seq)
        return type(obj)(seq)
    return obj


def _pack_files(job: Any, files: dict[str, bytes]) -> Any:
    """``job`` with each input file replaced by a file reference; ``files`` gains the
    contents of those outside the package, by hash."""

    def leaf(value: Any) -> Any:
        if isinstance(value, (_FileRef, _PackageRef)):
            return value
        return _file_ref(value, files)

    return _walk(job, leaf)


def _file_cache() -> Path:
    """This user's folder of the files sent to this worker (mode 0700)."""
    uid = os.getuid() if hasattr(os, "getuid") else 0
    folder = Path(tempfile.gettempdir()) / f"bioavoid-ray-files-{uid}"
    folder.mkdir(mode=0o700, exist_ok=True)
    if folder.stat().st_mode & 0o077 or (hasattr(os, "getuid") and folder.stat().st_uid != uid):
        raise PermissionError(f"{folder}: not this user's private folder")
    return folder


def _cached_copy(ref: _FileRef, data: bytes) -> Path:
    """This worker's read-only copy of a sent file, one per content and driver path
    (a copy found there is used only if its content hash matches)."""
    key = hashlib.sha256(ref.original.encode()).hexdigest()[:16]
    target = _file_cache() / ref.sha256 / key / ref.name
    if target.is_file() and hashlib.sha256(target.read_bytes()).hexdigest() == ref.sha256:
        return target
    target.parent.mkdir(parents=True, exist_ok=True)
    part = target.with_name(f".{target.name}.{os.getpid()}")
    part.write_bytes(data)
    part.chmod(0o444)  # a job that writes to its input fails instead of changing it
    os.replace(part, target)
    return target


def _unpack_files(job: Any, contents: dict[str, bytes]) -> tuple[Any, dict[str, str]]:
    """``job`` with each file reference replaced by the path of this worker's copy
    (or of its own install's file); and the map local path → driver's name."""
    given_back: dict[str, str] = {}

    def leaf(value: Any) -> Any:
        if isinstance(value, _FileRef):
            local = _cached_copy(value, contents[value.sha256])
        elif isinstance(value, _PackageRef):
            local = _PACKAGE / value.relative
        else:
            return value
        given_back[str(local)] = value.original
        return local if value.is_path else str(local)

    return _walk(job, leaf, rebuild=True), given_back


def _give_back(value: Any, given_back: dict[str, str]) -> Any:
    """``value`` with every worker path of ``given_back`` named as the driver named it
    (whole strings and Paths; inside a failure's message and traceback too)."""
    if isinstance(value, JobFailure):
        message, tb = value.message, value.traceback
        for local, original in given_back.items():
            message, tb = message.replace(local, original), tb.replace(local, original)
        return dataclasses.replace(value, message=message, traceback=tb)

    def leaf(v: Any) -> Any:
        name = given_back.get(os.fspath(v))
        if name is None:
            return v
        return Path(name) if isinstance(v, Path) else name

    return _walk(value, leaf)


_INITIALIZED: set[str] = set()


def _ray_task(payload: bytes, shas: list[str], *contents: bytes) -> bytes:
    """One job on a Ray worker (the driver's environment variables are the task's
    runtime environment): the job's modules loaded, its files placed, the job run,
    guarded; the outcome pickled (so that arrays come back writable, as from a local
    worker). Nothing raises out of here but a dying worker."""
    index = -1
    try:
        fn, initializer, index, job = pickle.loads(payload)  # cloudpickle's output loads so
        if initializer is not None:
            key = f"{getattr(initializer, '__module__', '')}:{initializer.__qualname__}"
            if key not in _INITIALIZED:
                initializer()
                _INITIALIZED.add(key)
        job, given_back = _unpack_files(job, dict(zip(shas, contents, strict=True)))
        _, (status, value) = _Guarded(fn)((index, job))
        if status == "failed":
            failure, raised = value
            value = (_give_back(failure, given_back), raised)
        else:
            value = _give_back(value, given_back)
        return pickle.dumps((status, value))
    except Exception as exc:  # loading the job, its files or its result failed
        tb = "".join(traceback.format_exception(type(exc), exc, exc.__traceback__))
        failure = JobFailure(index, type(exc).__name__, f"on the Ray worker: {exc}", tb)
        return pickle.dumps(("failed", (failure, None)))


def _lost(ray: Any, exc: BaseException) -> bool:
    """Whether a task's error is its worker's or node's death (or its result lost)."""
    kinds = ("WorkerCrashedError", "NodeDiedError", "OutOfMemoryError", "ObjectLostError",
             "LocalRayletDiedError", "RaySystemError", "TaskUnschedulableError")  # fmt: skip
    return any(isinstance(exc, getattr(ray.exceptions, k, ())) for k in kinds)


def _ray_outcomes(
    backend: _Backend,
    fn: Callable[[Any], Any],
    jobs: Sequence[Any],
    workers: int,
    initializer: Callable[[], None] | None,
    warn: Callable[[str], None] | None,
    *,
    raise_first: bool = False,
) -> Iterator[tuple[int, Any]]:
    ray = _connect(backend.address, workers)
    env = {k: os.environ[k] for k in FORWARDED_ENV if k in os.environ}
    task = _CONNECTED["task"].options(runtime_env={"env_vars": env} if env else None)
    stored: dict[str, Any] = {}
    refs: dict[Any, int] = {}
    for index, job in enumerate(jobs):
        files: dict[str, bytes] = {}
        packed = _pack_files(job, files)
        for sha, data in files.items():
            if sha not in stored:
                stored[sha] = ray.put(data)
        shas = sorted(files)
        # cloudpickle: a function of the driver's own script travels by value (a
        # module's function still travels by reference).
        payload = ray.cloudpickle.dumps((fn, initializer, index, packed))
        refs[task.remote(payload, shas, *(stored[s] for s in shas))] = index
    pending = list(refs)
    try:
        while pending:
            ready, pending = ray.wait(pending, num_returns=1)
            for ref in ready:
                index = refs[ref]
                try:
                    status, value = pickle.loads(ray.get(ref))
                except ray.exceptions.RayError as exc:
                    if _lost(ray, exc):
                        reason = (f"its Ray worker died {RAY_TASK_RETRIES + 1} times "
                                  f"({type(exc).__name__})")  # fmt: skip
                        failure = JobFailure(index, "WorkerLost", reason, str(exc))
                    else:
                        failure = JobFailure(index, type(exc).__name__, str(exc), "")
                    status, value = "failed", (failure, None)
                if status == "failed":
                    failure, raised = value
                    if raise_first:
                        _raise_failure(failure, raised, len(jobs))
                    value = failure
                yield index, value
    finally:
        for ref in pending:  # Ctrl-C, a job's exception, or the caller leaving the loop
            ray.cancel(ref, force=True)


def _raise_failure(failure: JobFailure, raised: bytes | None, n_jobs: int) -> None:
    """Raise a job's own exception again on the driver, as the local pool does."""
    if failure.error == "WorkerLost":
        raise RuntimeError(f"job {failure.index} of {n_jobs}: {failure.message}")
    if raised is not None:
        try:
            exc = pickle.loads(raised)
        except Exception:  # its type is not importable here
            exc = None
        if isinstance(exc, BaseException):
            raise exc
    raise RuntimeError(f"job {failure.index} of {n_jobs} raised {failure}\n{failure.traceback}")
