"""``bioavoid train``: train controllers. ``train lstm DATA.npz --out weights.npz``
fits an LSTM by BPTT; ``train demo-data OUT.npz`` writes a synthetic data set in the
same format; ``train SYSTEM`` runs a registered system's training
(``bioavoid train hexapod --config RECIPE``: seed 000 §4.1, the shipped weights)."""

from __future__ import annotations

import argparse
import os
import re
from typing import Any

import numpy as np

from bioavoid.cli.options import (
    CliError,
    add_backend_options,
    backend_of,
    config_error,
    load_system_config,
    positive_workers,
)
from bioavoid.config import add_options, apply_options
from bioavoid.errors import ConfigError

_KEY = re.compile(r"^(inputs|targets)_(\d+)$")
_DEST = "opt_"


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("train", help="train controllers (LSTM)")
    p.set_defaults(func=lambda a: p.print_help())
    tsub = p.add_subparsers(dest="train_command", metavar="WHAT")

    q = tsub.add_parser(
        "lstm",
        help="fit an LSTM by BPTT + Adam on inputs_k/targets_k sequences",
        description=(
            "Fit an LSTM (seed 000 §4.1: 2-16-1, sigmoid head, 1000 iterations) on the "
            "sequences inputs_0, inputs_1, ... / targets_0, targets_1, ... of DATA.npz "
            "(each (T_k, I) / (T_k, O)); write the weights and a loss-curve PNG."
        ),
    )
    q.add_argument("data", metavar="DATA.npz")
    q.add_argument("--out", required=True, metavar="WEIGHTS.npz", help="weights file to write")
    q.add_argument("--hidden", type=int, default=16, help="hidden size (default 16)")
    q.add_argument("--iterations", type=int, default=1000, help="Adam steps (default 1000)")
    q.add_argument("--lr", type=float, default=1e-2, help="Adam learning rate (default 0.01)")
    q.add_argument("--seed", type=int, default=0, help="initialisation and split seed")
    q.add_argument(
        "--validation", type=float, default=0.0, help="fraction of sequences held out (0)"
    )
    q.add_argument(
        "--head-activation", default="sigmoid", choices=["sigmoid", "identity", "softmax"]
    )
    q.add_argument("--loss", default="mse", choices=["mse", "cross_entropy"])
    q.add_argument("--clip-norm", type=float, default=None, help="gradient norm clip")
    q.add_argument("--plot", default=None, metavar="PNG", help="loss curve (default OUT_loss.png)")
    q.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    q.set_defaults(func=_train_lstm)

    d = tsub.add_parser(
        "demo-data",
        help="write a synthetic data set (leaky integral of u_left − u_right)",
    )
    d.add_argument("out", metavar="OUT.npz")
    d.add_argument("--sequences", type=int, default=10)
    d.add_argument("--length", type=int, default=2253)
    d.add_argument("--seed", type=int, default=0)
    d.set_defaults(func=_demo_data)

    from bioavoid.systems import systems

    for name, system in systems().items():
        if system.train_config is None:
            continue
        doc = (system.train_config.__doc__ or "").strip()
        h = tsub.add_parser(
            name,
            help=f"train the {name} system's controller ({system.paper.citation})",
            description=doc + "\n\nA recipe comes from the defaults, then the "
            f"[{name}] table of --config FILE, then the options given.",
            formatter_class=argparse.RawDescriptionHelpFormatter,
        )
        h.add_argument("--out", required=True, metavar="DIR", help="report folder to write")
        h.add_argument(
            "--config",
            metavar="FILE",
            help=f"TOML recipe with a [{name}] table (a shipped one: "
            "bioavoid/systems/<name>/recipes/)",
        )
        h.add_argument(
            "--weights", default=None, metavar="PATH",
            help="weights file to write, or folder for a system of several networks (default: "
            "DIR/ and the file names the system's runs read)",
        )  # fmt: skip
        h.add_argument("--workers", type=int, default=None, help="processes (all cores)")
        h.add_argument("--no-progress", action="store_true", help="hide the progress bars")
        add_backend_options(h)
        add_options(h, system.train_config, dest_prefix=_DEST)
        h.set_defaults(func=_train_system, system=name)


def load_sequences(path: str) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """The inputs_k / targets_k arrays of a data file, in k order (CliError if invalid)."""
    if not os.path.isfile(path):
        raise CliError(f"{path}: no such file")
    try:
        archive = np.load(path, allow_pickle=False)
    except Exception as exc:
        raise CliError(f"{path}: not a readable .npz file ({exc})") from None
    if not isinstance(archive, np.lib.npyio.NpzFile):
        raise CliError(f"{path}: expected an .npz archive with inputs_k / targets_k arrays")
    with archive:
        found: dict[str, dict[int, Any]] = {"inputs": {}, "targets": {}}
        for key in archive.files:
            m = _KEY.match(key)
            if m is None:
                raise CliError(f"{path}: unexpected key {key!r} (expected inputs_k / targets_k)")
            try:
                found[m.group(1)][int(m.group(2))] = archive[key]
            except Exception as exc:
                raise CliError(f"{path}: cannot read {key!r} ({exc})") from None
    ks = sorted(found["inputs"])
    if not ks:
        raise CliError(f"{path}: no inputs_k arrays")
    if ks != list(range(len(ks))):
        raise CliError(f"{path}: inputs_k must be numbered 0..{len(ks) - 1}, found {ks}")
    if sorted(found["targets"]) != ks:
        missing = sorted(set(ks) ^ set(found["targets"]))
        raise CliError(f"{path}: inputs_k and targets_k do not pair up (k = {missing})")
    inputs, targets = [], []
    for k in ks:
        x, t = found["inputs"][k], found["targets"][k]
        for name, a in ((f"inputs_{k}", x), (f"targets_{k}", t)):
            if a.ndim != 2 or a.dtype.kind not in "fiu" or a.shape[0] == 0:
                raise CliError(
                    f"{path}: {name}: expected a non-empty 2-D numeric array, "
                    f"got shape {a.shape} dtype {a.dtype}"
                )
        if x.shape[0] != t.shape[0]:
            raise CliError(f"{path}: inputs_{k} has {x.shape[0]} rows, targets_{k} {t.shape[0]}")
        if x.shape[1] != found["inputs"][0].shape[1]:
            raise CliError(
                f"{path}: inputs_{k} has {x.shape[1]} columns, inputs_0 has "
                f"{found['inputs'][0].shape[1]}"
            )
        if t.shape[1] != found["targets"][0].shape[1]:
            raise CliError(
                f"{path}: targets_{k} has {t.shape[1]} columns, targets_0 has "
                f"{found['targets'][0].shape[1]}"
            )
        inputs.append(np.asarray(x, dtype=np.float64))
        targets.append(np.asarray(t, dtype=np.float64))
    return inputs, targets


def _train_lstm(args: argparse.Namespace) -> int:
    from bioavoid.learning.bptt import fit_lstm
    from bioavoid.learning.plots import plot_history

    inputs, targets = load_sequences(args.data)
    if args.hidden < 1:
        raise CliError(f"--hidden: must be ≥ 1, got {args.hidden}")
    if args.iterations < 1:
        raise CliError(f"--iterations: must be ≥ 1, got {args.iterations}")
    try:
        model, history = fit_lstm(
            inputs,
            targets,
            hidden=args.hidden,
            iterations=args.iterations,
            lr=args.lr,
            seed=args.seed,
            head_activation=args.head_activation,
            loss=args.loss,
            validation=args.validation,
            clip_norm=args.clip_norm,
            progress=not args.no_progress,
        )
    except (ValueError, TypeError, FloatingPointError) as exc:
        raise CliError(str(exc)) from None
    try:
        model.save(args.out)
    except OSError as exc:
        raise CliError(f"{args.out}: cannot write ({exc.strerror or exc})") from None
    stem = args.out[:-4] if args.out.endswith(".npz") else args.out
    plot = args.plot or f"{stem}_loss.png"
    n = sum(len(x) for x in inputs)
    sizes = f"{model.input_size}-{model.hidden_size}-{model.output_size}"
    title = f"LSTM {sizes} ({model.head_activation}), {len(inputs)} sequences, {n} samples"
    plot_history(history, plot, title)
    val = "" if history.val_loss is None else f", best validation loss {history.val_loss.min():.4g}"
    print(
        f"trained {model!r} on {len(inputs)} sequences ({n} samples) in {history.seconds:.1f} s: "
        f"loss {history.loss[0]:.4g} -> {history.loss[-1]:.4g}{val}; wrote {args.out} and {plot}"
    )
    return 0


def _demo_data(args: argparse.Namespace) -> int:
    from bioavoid.learning.bptt import leaky_integral_task

    if args.sequences < 1 or args.length < 1:
        raise CliError("--sequences and --length must be ≥ 1")
    inputs, targets = leaky_integral_task([args.length] * args.sequences, seed=args.seed)
    arrays = {f"inputs_{k}": x for k, x in enumerate(inputs)}
    arrays.update({f"targets_{k}": t for k, t in enumerate(targets)})
    try:
        with open(args.out, "wb") as f:
            # mypy matches **arrays against numpy's allow_pickle: bool; the keys are array names.
            np.savez(f, **arrays)  # type: ignore[arg-type]
    except OSError as exc:
        raise CliError(f"{args.out}: cannot write ({exc.strerror or exc})") from None
    print(f"wrote {args.out}: {args.sequences} sequences of {args.length} samples")
    return 0


def _train_system(args: argparse.Namespace) -> int:
    from bioavoid.systems import get

    system = get(args.system)
    workers = positive_workers(args)
    config = load_system_config(system.train_config, args.system, args.config)  # type: ignore[arg-type]
    try:
        config = apply_options(config, args, dest_prefix=_DEST)
    except ConfigError as exc:
        raise config_error(exc) from None
    try:
        with backend_of(args):
            report = system.train(
                config, args.out, workers=workers, progress=not args.no_progress,
                weights=args.weights,
            )  # fmt: skip
    except ConfigError as exc:
        raise config_error(exc) from None
    except ImportError as exc:  # a trainer that is an optional extra
        raise CliError(str(exc)) from None
    except OSError as exc:
        raise CliError(
            f"--out/--weights: {exc.filename or args.out}: {exc.strerror or exc}"
        ) from None
    except (ValueError, FloatingPointError) as exc:
        raise CliError(str(exc)) from None
    print(report["summary"])
    return 0
