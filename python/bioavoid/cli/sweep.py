"""``bioavoid sweep SYSTEM --grid FILE.toml``: a system's trials over a grid of its
run-config values × seeds, on the local pool or a Ray cluster, as one table
(sweep.csv, sweep.json) and a plot of the headline metric against each swept field
(:mod:`bioavoid.evaluation.sweep`)."""

from __future__ import annotations

import argparse
import os
import textwrap
from typing import Any

from bioavoid.cli.options import CliError, add_backend_options, backend_of, config_error
from bioavoid.errors import ConfigError


def register(sub: argparse._SubParsersAction) -> None:
    from bioavoid.systems import systems

    sweepable = [n for n, s in systems().items() if s.sweep_entry is not None]
    p = sub.add_parser(
        "sweep",
        help="run a system's trials over a grid of config values and seeds",
        description=textwrap.fill(
            "Run the trials of SYSTEM over every combination of the [sweep.grid] values of "
            "--grid FILE.toml, its seeds and trials, and write OUT/sweep.csv, sweep.json and "
            "sweep_<field>.png (the headline metric against each swept field, 95 % "
            "intervals). A job that fails is reported by its values, seed and trial; the "
            "others still run; Ctrl-C keeps the rows done. Jobs run on the local pool or, "
            "with --backend ray, on a Ray cluster (docs/cluster.md).",
            80,
        )
        + "\n\nThe grid file:\n\n"
        "  [sweep]\n  seeds = [0, 1]        # experiment seeds\n"
        "  trials = 2            # trials per seed and grid point\n"
        '  metric = "success"    # the plotted metric (default: the headline)\n'
        "  [sweep.set]           # fields of every job (bioavoid run SYSTEM --help)\n"
        '  perception = "nearness"\n'
        "  [sweep.grid]          # fields swept: every combination\n"
        "  lstm_gain = [0.8, 1.0]\n\n"
        f"Systems with a sweep: {', '.join(sweepable)}; `bioavoid sweep SYSTEM --fields` "
        "lists a system's fields.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("system", metavar="SYSTEM", help=f"one of {', '.join(sweepable)}")
    p.add_argument("--grid", metavar="FILE.toml", help="the sweep's grid file")
    p.add_argument("--fields", action="store_true",
                   help="list SYSTEM's sweep fields with their defaults, and exit")  # fmt: skip
    p.add_argument("--out", default="sweep", metavar="DIR", help="output folder (sweep/)")
    p.add_argument("--workers", type=int, default=None,
                   help="local worker processes (all cores); Ray uses the cluster's")  # fmt: skip
    p.add_argument("--no-plots", action="store_true", help="skip the PNG plots")
    p.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    add_backend_options(p)
    p.set_defaults(func=_sweep)


def fields_text(system: Any) -> str:
    """The fields of ``system``'s sweep config, one per line: name, default, help."""
    import dataclasses

    cls = system.sweep_config
    lines = [f"{system.name} sweep fields ({cls.__name__}; headline metric: "
             f"{system.headline}):"]  # fmt: skip
    for f in dataclasses.fields(cls):
        default = f.default if f.default is not dataclasses.MISSING else "(required)"
        choices = f.metadata.get("choices")
        extra = f" (one of {', '.join(map(str, choices))})" if choices else ""
        lines.append(f"  {f.name:<18} {default!r:<16} {f.metadata.get('help', '')}{extra}")
    return "\n".join(lines)


def _sweep(args: argparse.Namespace) -> int:
    from bioavoid.evaluation.sweep import load_grid, run_sweep
    from bioavoid.systems import get

    try:
        system = get(args.system)
    except ValueError as exc:
        raise CliError(f"SYSTEM: {exc}".replace("system: ", "", 1)) from None
    if system.sweep_entry is None:
        raise CliError(f"SYSTEM: {system.name} has no sweep")
    if args.fields:
        print(fields_text(system))
        return 0
    if args.grid is None:
        raise CliError("--grid: required (or --fields to list the fields)")
    if args.workers is not None and args.workers < 1:
        raise CliError(f"--workers: must be ≥ 1, got {args.workers}")
    os.environ.setdefault("MUJOCO_GL", "egl")
    try:
        grid = load_grid(args.grid)
    except FileNotFoundError as exc:
        raise CliError(f"--grid: {exc}".replace("grid: ", "", 1)) from None
    except ConfigError as exc:
        raise config_error(exc) from None
    try:
        with backend_of(args):
            result = run_sweep(system, grid, args.out, workers=args.workers,
                               progress=not args.no_progress, plots=not args.no_plots)  # fmt: skip
    except ConfigError as exc:
        raise config_error(exc) from None
    except ValueError as exc:
        raise CliError(str(exc)) from None
    except KeyboardInterrupt:
        print(f"bioavoid sweep: interrupted; the rows done are in {args.out}/sweep.csv")
        return 130
    except OSError as exc:
        raise CliError(f"--out: {args.out}: {exc.strerror or exc}") from None
    failed = len(result["failures"])
    print(f"sweep {system.name}: {result['done']} jobs on {result['backend']} in "
          f"{result['wall_s']:.1f} s, {failed} failed")  # fmt: skip
    for name, entries in result["summary"].items():
        for e in entries:
            mean = "—" if e["mean"] is None else f"{e['mean']:.3f}"
            ci = "" if e["ci95"] is None else f" [{e['ci95'][0]:.3f}, {e['ci95'][1]:.3f}]"
            gap = f", {e['missing']} without a value" if e["missing"] else ""
            print(f"  {name} = {e['value']!s:<10} {result['metric']} {mean}{ci} "
                  f"(n={e['n']}{gap})")  # fmt: skip
    for f in result["failures"]:
        print(f"  failed: job {f['job']} {f['point']} seed {f['seed']} trial {f['index']}: "
              f"{f['error']}: {f['message']}")  # fmt: skip
    print(f"table: {os.path.join(args.out, 'sweep.csv')}")
    return 1 if failed else 0
