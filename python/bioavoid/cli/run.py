"""``bioavoid run [SYSTEM ...]``: the systems' reproductions, and one table of their
headline figures beside the papers'.

With no SYSTEM it runs every registered system (the main job). Each system writes
OUT/<system>/ (results.json, CSVs, plots); OUT/summary.json holds every system's
headline figures, measured and the paper's, with 95 % intervals, and its wall time.
A config comes from the system's defaults, then the [<system>] table of --config FILE,
then the options given; an option applies to every selected system that has it
(bioavoid run hexapod --perception nearness).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

from bioavoid.cli.options import (
    CliError,
    add_backend_options,
    backend_of,
    config_error,
    load_system_config,
    positive_workers,
)
from bioavoid.config import add_options, apply_options, option_name
from bioavoid.errors import ConfigError

if TYPE_CHECKING:
    from _typeshed import DataclassInstance

#: Options every system's config has, shown once at the top of ``--help``.
COMMON = ("seed", "trials")
_DEST = "opt_"


def register(sub: argparse._SubParsersAction) -> None:
    from bioavoid.systems import systems

    known = systems()
    p = sub.add_parser(
        "run",
        help="run the systems' reproductions (all of them by default) and print the table",
        description=__doc__.split("\n\n", 1)[1] if __doc__ else None,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument(
        "systems",
        nargs="*",
        metavar="SYSTEM",
        help=f"systems to run (default: every registered one: {', '.join(known)})",
    )
    p.add_argument(
        "--config",
        metavar="FILE",
        help="TOML file with a [SYSTEM] table of config fields per system",
    )
    p.add_argument("--seed", dest=_DEST + "seed", type=int, default=None, metavar="N",
                   help="each system's experiment seed (default 0)")  # fmt: skip
    p.add_argument("--trials", dest=_DEST + "trials", type=int, default=None, metavar="N",
                   help="trials where a system runs trials (each system's default)")  # fmt: skip
    p.add_argument("--out", default="report", metavar="DIR", help="report folder (report/)")
    p.add_argument("--workers", type=int, default=None, help="worker processes (all cores)")
    p.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    add_backend_options(p)
    added: set[str] = set(COMMON)
    for name, system in known.items():
        group = p.add_argument_group(f"{name} options ({system.paper.citation})")
        added.update(add_options(group, system.config, dest_prefix=_DEST, skip=sorted(added)))
    p.set_defaults(func=_run)


def _given(args: argparse.Namespace) -> set[str]:
    return {k[len(_DEST) :] for k, v in vars(args).items() if k.startswith(_DEST) and v is not None}


def _configs(args: argparse.Namespace, names: list[str]) -> dict[str, Any]:
    from bioavoid.systems import get

    chosen = {name: get(name) for name in names}
    given = _given(args)
    for field in sorted(given):
        if not any(
            field in cast("type[DataclassInstance]", s.config).__dataclass_fields__
            for s in chosen.values()
        ):
            raise CliError(f"{option_name(field)}: not an option of {', '.join(names)}")
    configs = {}
    for name, system in chosen.items():
        config = load_system_config(system.config, name, args.config)
        try:
            configs[name] = apply_options(config, args, dest_prefix=_DEST)
        except ConfigError as exc:
            raise config_error(exc) from None
    return configs


def summary_table(reports: list[Any]) -> str:
    """One row per headline figure: system, figure, measured, the paper's."""
    rows = [("system", "figure", "measured [95 %]", "paper [95 %]")]
    for r in reports:
        for f in r.figures:
            rows.append((f"{r.system} ({r.citation})", f.label, f.measured_text, f.paper_text))
    widths = [max(len(row[k]) for row in rows) for k in range(3)]
    lines = [f"{a:<{widths[0]}}  {b:<{widths[1]}}  {c:<{widths[2]}}  {d}" for a, b, c, d in rows]
    lines.insert(1, "-" * len(lines[0]))
    return "\n".join(lines)


def _run(args: argparse.Namespace) -> int:
    from bioavoid.systems import get, systems

    known = systems()
    for name in args.systems:
        if name not in known:
            raise CliError(f"SYSTEM: unknown system {name!r} (expected one of {sorted(known)})")
    names = list(dict.fromkeys(args.systems)) or list(known)
    workers = positive_workers(args)
    configs = _configs(args, names)
    os.environ.setdefault("MUJOCO_GL", "egl")
    out = Path(args.out)
    reports = []
    summary: dict[str, Any] = {"systems": {}}
    t0 = time.perf_counter()
    for name in names:
        if len(names) > 1:
            print(f"bioavoid run: {name}", file=sys.stderr)
        try:
            with backend_of(args):
                report = get(name).run(
                    configs[name], out / name, workers=workers, progress=not args.no_progress
                )
        except ConfigError as exc:
            raise config_error(exc) from None
        except OSError as exc:
            raise CliError(f"--out: {out / name}: {exc.strerror or exc}") from None
        except ValueError as exc:
            field = getattr(exc, "field", None)
            if field is not None:
                raise CliError(f"{option_name(field)}: {exc}") from None
            raise CliError(str(exc)) from None
        reports.append(report)
        summary["systems"][name] = report.summary()
        print(report.table)
        print()
    summary["wall_s"] = round(time.perf_counter() - t0, 1)
    try:
        with open(out / "summary.json", "w") as fh:
            json.dump(summary, fh, indent=2)
    except OSError as exc:
        raise CliError(f"--out: {out}: {exc.strerror or exc}") from None
    print(summary_table(reports))
    print(f"summary: {out / 'summary.json'}")
    for r in reports:
        print(f"{r.system}: {r.out / 'results.json'}")
        for key, path in sorted(r.files.items()):
            print(f"  {key}: {path}")
    return 0
