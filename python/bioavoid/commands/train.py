"""``bioavoid train``: train controllers. ``train lstm DATA.npz --out weights.npz``
fits the seed 000 LSTM by BPTT; ``train demo-data OUT.npz`` writes a synthetic data
set in the same format; ``train hexapod`` collects expert-guided trajectories in the
MuJoCo hexapod arenas and trains the shipped seed 000 weights (§4.1)."""

from __future__ import annotations

import argparse
import math
import os
import re
from typing import Any

import numpy as np

from bioavoid.cli import CliError
from bioavoid.commands import add_lighting_option, add_perception_option

_KEY = re.compile(r"^(inputs|targets)_(\d+)$")


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser("train", help="train controllers (LSTM)")
    p.set_defaults(func=lambda a: p.print_help())
    tsub = p.add_subparsers(dest="train_command", metavar="MODEL")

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

    h = tsub.add_parser(
        "hexapod",
        help="collect expert-guided hexapod trajectories and train the seed 000 LSTM",
        description=(
            "Seed 000 §4.1 in simulation: walk TRAJECTORIES expert-guided trajectories "
            "(SAMPLES camera frames in all, at --camera-hz) on training arenas of "
            "bioavoid/HexapodArena-v0, record (u_left, u_right) of the binocular LGMD "
            "(cizek2017, 10 percent overlap) and the expert's e, fit the 2-16-1 LSTM (sigmoid "
            "head) on e + 0.5, and write the weights, a loss-curve PNG, the data and "
            "train_report.json. --perception nearness trains the depth-aware LGMD's "
            "weights instead, --perception grey-derotated the grey LGMD's with the "
            "camera's rotation removed, --perception parallax the motion-parallax range "
            "cue's (none is seed 000's perception; see "
            "bioavoid.experiments.perception); --lighting room lights the rooms by their "
            "lamps instead of mostly by a lamp on the camera."
        ),
    )
    h.add_argument("--out", required=True, metavar="DIR", help="report folder to write")
    h.add_argument("--seed", type=int, default=0, help="arena and initialisation seed (0)")
    h.add_argument("--trajectories", type=int, default=10, help="trajectories (10)")
    h.add_argument("--samples", type=int, default=22530, help="samples in all (22530)")
    h.add_argument("--workers", type=int, default=None, help="processes (default: all cores)")
    h.add_argument("--iterations", type=int, default=1000, help="Adam steps (1000)")
    h.add_argument("--hidden", type=int, default=16, help="hidden size (16)")
    # Measured on the 22530-sample data (2026-12-12): lr 0.01 leaves the loss within
    # 4 % of the mean-target baseline after 1000 steps; lr 0.03 without clipping
    # reaches 24 % below it and then diverges; lr 0.03 with norm clip 0.05 descends
    # steadily (train 37 %, validation 25 % below the baseline).
    h.add_argument("--lr", type=float, default=3e-2, help="Adam learning rate (0.03)")
    h.add_argument("--clip-norm", type=float, default=0.05, help="gradient global-norm clip (0.05)")
    h.add_argument(
        "--validation",
        type=float,
        default=0.2,
        help=(
            "fraction of trajectories held out; the weights of the best validation loss "
            "are kept (0.2; 0 trains on all, as the seed did)"
        ),
    )
    h.add_argument(
        "--weights",
        default=None,
        metavar="PATH",
        help="weights file to write (default DIR/lstm_seed000.npz, or "
        "DIR/lstm_nearness_seed000.npz with --perception nearness, "
        "DIR/lstm_grey_derotated_seed000.npz with grey-derotated, "
        "DIR/lstm_grey_zone_seed000.npz with grey-zone, "
        "DIR/lstm_grey_zone_derotated_seed000.npz with grey-zone-derotated, "
        "DIR/lstm_parallax_seed000.npz with parallax)",
    )
    add_perception_option(h)
    add_lighting_option(h)
    h.add_argument(
        "--teacher",
        choices=("expert", "reactive"),
        default=None,
        help="who guides the walks: expert = the privileged planner (memory, 4 s "
        "lookahead, --expert-side-bias); reactive = ReactiveGuide, which reacts only "
        "to what is in the camera's field (default: expert for grey and grey-zone, "
        "reactive for grey-derotated, grey-zone-derotated, nearness and parallax)",
    )
    h.add_argument(
        "--fits",
        type=int,
        default=1,
        help="networks to fit on the same walks and the same held-out split, initial "
        "weights from seeds SEED, SEED+1, ...; --select picks the one kept (1)",
    )
    h.add_argument(
        "--select",
        choices=("validation", "closed-loop"),
        default="validation",
        help="how --fits picks: validation = lowest validation loss; closed-loop = most "
        "successes in --select-trials aimed trials on training-family arenas the walks "
        "did not use (ties: lower validation loss); the evaluation arenas are never used",
    )
    h.add_argument(
        "--select-trials",
        type=int,
        default=20,
        help="aimed trials per fit for --select closed-loop, 1-100 (20)",
    )
    h.add_argument(
        "--select-gains",
        type=float,
        nargs="+",
        default=None,
        metavar="K",
        help="with --select closed-loop: after choosing the fit, run the same trials with "
        "the kept fit at each LSTM gain K > 1 (bioavoid run --lstm-gain) and report the "
        "gain with the most successes (ties: the lower gain; gain 1 is the fit's own "
        "count); not the seed's method",
    )
    h.add_argument(
        "--camera-hz",
        type=float,
        default=None,
        help="camera / LGMD rate in Hz (default bioavoid.experiments.CAMERA_HZ = 5, "
        "the rate `bioavoid run` uses)",
    )
    # A consistent side for head-on obstacles (which loom alike in both LGMD halves)
    # lets the LSTM learn "looming ahead → turn"; see Expert's docstring.
    h.add_argument(
        "--expert-side-bias",
        type=float,
        default=None,
        help="Expert side_bias (teacher expert only): score margin by which a left turn "
        "must beat a right one "
        "(1.0; 0 lets the geometry choose every time)",
    )
    h.add_argument(
        "--guide-trigger-m",
        type=float,
        default=None,
        help="ReactiveGuide trigger (teacher reactive only): it turns when a hit in "
        "either camera half (with --guide-see-centre: any ray) is nearer than this, m "
        "from the trunk centre (0.75)",
    )
    h.add_argument(
        "--guide-release-m",
        type=float,
        default=None,
        help="ReactiveGuide release (teacher reactive only): it walks straight again "
        "once both halves (with --guide-see-centre: every ray) are clear beyond this, "
        "m (0.9)",
    )
    h.add_argument(
        "--guide-rays",
        type=int,
        default=None,
        help="ReactiveGuide rays over the camera's ±39° (teacher reactive only; 37)",
    )
    h.add_argument(
        "--guide-see-centre",
        action="store_true",
        help="ReactiveGuide also triggers and holds turns on the rays within ±2.9° of "
        "straight ahead (teacher reactive only; by default they count for neither half, so a thin "
        "table leg dead ahead goes unseen)",
    )
    h.add_argument(
        "--guide-margin-m",
        type=float,
        default=None,
        help="ReactiveGuide turns right when the two camera halves' nearest hits are "
        "within this many m of each other (teacher reactive only; 0.1; inf: it always "
        "turns right, a habit the LGMD sum alone can predict)",
    )
    h.add_argument(
        "--guide-side-deg",
        type=float,
        default=None,
        help="ReactiveGuide chooses the side of a turn from rays out to ±this many "
        "degrees, beyond the camera's field, so it does not turn into an obstacle "
        "beside it (teacher reactive only; 0 = off, the default: the camera halves "
        "alone); the trigger and release still come from the camera's field",
    )
    h.add_argument(
        "--guide-side-memory-s",
        type=float,
        default=None,
        help="ReactiveGuide chooses the side of a turn also from what its camera-field "
        "rays hit in the last this many seconds, now possibly beside the robot "
        "(teacher reactive only; 0 = off, the default)",
    )
    h.add_argument("--no-progress", action="store_true", help="hide the progress bars")
    h.set_defaults(func=_train_hexapod)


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


def plot_history(history: Any, path: str, title: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4))
    ax.semilogy(history.loss, label="training")
    if history.val_loss is not None:
        ax.semilogy(history.val_loss, label="validation")
    ax.set_xlabel("iteration")
    ax.set_ylabel("loss")
    ax.set_title(title)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def _train_lstm(args: argparse.Namespace) -> int:
    from bioavoid.train import fit_lstm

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
    from bioavoid.train import leaky_integral_task

    if args.sequences < 1 or args.length < 1:
        raise CliError("--sequences and --length must be ≥ 1")
    inputs, targets = leaky_integral_task([args.length] * args.sequences, seed=args.seed)
    arrays = {f"inputs_{k}": x for k, x in enumerate(inputs)}
    arrays.update({f"targets_{k}": t for k, t in enumerate(targets)})
    try:
        with open(args.out, "wb") as f:
            np.savez(f, **arrays)
    except OSError as exc:
        raise CliError(f"{args.out}: cannot write ({exc.strerror or exc})") from None
    print(f"wrote {args.out}: {args.sequences} sequences of {args.length} samples")
    return 0


def _train_hexapod(args: argparse.Namespace) -> int:
    import json
    import time

    from bioavoid.experiments.collect import arena_seeds, collect, save_trajectories
    from bioavoid.train import HEXAPOD_RECIPE, fit_candidates

    for name, val, low in (
        ("--trajectories", args.trajectories, 1),
        ("--iterations", args.iterations, 1),
        ("--hidden", args.hidden, 1),
    ):
        if val < low:
            raise CliError(f"{name}: must be ≥ {low}, got {val}")
    if args.workers is not None and args.workers < 1:
        raise CliError(f"--workers: must be ≥ 1, got {args.workers}")
    if args.fits < 1:
        raise CliError(f"--fits: must be ≥ 1, got {args.fits}")
    if args.fits > 1 and args.validation <= 0:
        raise CliError("--fits: choosing among fits needs a held-out split (--validation > 0)")
    if not 1 <= args.select_trials <= 100:
        raise CliError(f"--select-trials: expected 1 … 100, got {args.select_trials}")
    if args.select == "closed-loop" and args.fits < 2:
        raise CliError("--select closed-loop: chooses among fits; pass --fits 2 or more")
    if args.select_gains is not None:
        if args.select != "closed-loop":
            raise CliError("--select-gains: needs --select closed-loop")
        bad = [k for k in args.select_gains if not (math.isfinite(k) and k > 1)]
        if bad:
            raise CliError(f"--select-gains: each gain must be a finite number > 1, got {bad[0]}")
    if args.samples < 2 * args.trajectories:
        raise CliError(
            f"--samples: need at least 2 per trajectory ({2 * args.trajectories}), "
            f"got {args.samples}"
        )
    if not 0.0 <= args.validation < 1.0:
        raise CliError(f"--validation: expected a fraction in [0, 1), got {args.validation}")
    if args.validation > 0 and args.trajectories < 2:
        raise CliError("--validation: a held-out split needs --trajectories ≥ 2 (or pass 0)")
    from bioavoid.experiments import camera_rate_or_default

    try:
        camera_hz = camera_rate_or_default(args.camera_hz)
    except ValueError:
        raise CliError(f"--camera-hz: must be > 0, got {args.camera_hz}") from None
    from bioavoid.experiments.perception import DEFAULT_TEACHER, WEIGHTS, perception_label

    teacher = args.teacher or DEFAULT_TEACHER[args.perception]
    side_bias = args.expert_side_bias
    if side_bias is not None and teacher != "expert":
        raise CliError(f"--expert-side-bias: applies to --teacher expert, not {teacher}")
    if side_bias is None:
        side_bias = 1.0
    if not (math.isfinite(side_bias) and side_bias >= 0):
        raise CliError(f"--expert-side-bias: must be ≥ 0, got {side_bias}")
    guide: dict[str, Any] = {}
    guide_flags: list[str] = []
    for flag, key, value in (
        ("--guide-trigger-m", "trigger", args.guide_trigger_m),
        ("--guide-release-m", "release", args.guide_release_m),
        ("--guide-rays", "n_rays", args.guide_rays),
        ("--guide-see-centre", "blind_centre", False if args.guide_see_centre else None),
        ("--guide-margin-m", "margin", args.guide_margin_m),
        ("--guide-side-deg", "side_deg", args.guide_side_deg),
        ("--guide-side-memory-s", "side_memory_s", args.guide_side_memory_s),
    ):
        if value is None:
            continue
        if teacher != "reactive":
            raise CliError(f"{flag}: applies to --teacher reactive, not {teacher}")
        if key in ("trigger", "release") and not (math.isfinite(value) and value > 0):
            raise CliError(f"{flag}: must be > 0 m, got {value}")
        guide[key] = value  # the rest is checked by ReactiveGuide itself, below
        guide_flags.append(flag)
    guide_used: dict[str, Any] | None = None  # every setting of the guide, for the report
    if teacher == "reactive":
        from bioavoid.experiments.expert import ReactiveGuide

        try:
            made = ReactiveGuide(**guide)
        except (ValueError, TypeError) as exc:
            raise CliError(f"{'/'.join(guide_flags)}: {exc}") from None
        # JSON has no infinity: an always-right margin is reported as "inf".
        guide_used = {
            k: "inf" if isinstance(v, float) and math.isinf(v) else v
            for k, v in made.settings().items()
        }
    try:
        arenas = arena_seeds(args.seed, args.trajectories)
    except ValueError as exc:
        raise CliError(f"--seed/--trajectories: {exc}") from None
    try:
        os.makedirs(args.out, exist_ok=True)
    except OSError as exc:
        raise CliError(f"--out: cannot create {args.out} ({exc.strerror or exc})") from None
    weights = args.weights or os.path.join(args.out, WEIGHTS[args.perception])
    t0 = time.perf_counter()
    trajs = collect(
        args.trajectories,
        args.samples,
        seed=args.seed,
        workers=args.workers,
        progress=not args.no_progress,
        camera_rate=camera_hz,
        expert_kwargs={"side_bias": side_bias} if teacher == "expert" else guide or None,
        perception=args.perception,
        teacher=teacher,
        lighting=args.lighting,
    )
    t_collect = time.perf_counter() - t0
    save_trajectories(os.path.join(args.out, "trajectories.npz"), trajs)
    inputs = [tr.inputs for tr in trajs]
    targets = [tr.targets for tr in trajs]
    fit_options = {
        "hidden": args.hidden,
        "iterations": args.iterations,
        "lr": args.lr,
        "head_activation": HEXAPOD_RECIPE["head_activation"],
        "clip_norm": args.clip_norm if args.clip_norm and args.clip_norm > 0 else None,
        "progress": not args.no_progress,
    }
    try:
        fits = fit_candidates(
            inputs, targets, fits=args.fits, seed=args.seed, validation=args.validation,
            **fit_options,
        )  # fmt: skip
        held = set(fits[0][1].val_indices)
    except (ValueError, TypeError, FloatingPointError) as exc:
        raise CliError(str(exc)) from None
    scores = [
        float(h.val_loss.min()) if h.val_loss is not None else float(h.loss[-1]) for _, h in fits
    ]
    chosen = int(np.argmin(scores))
    successes: list[int] | None = None
    gain_successes: dict[float, int] | None = None
    kept_gain = 1.0
    t_select = 0.0
    if len(fits) > 1:
        fit_paths = [os.path.join(args.out, "fits", f"fit{k}.npz") for k in range(len(fits))]
        os.makedirs(os.path.join(args.out, "fits"), exist_ok=True)
        for path, (m, _) in zip(fit_paths, fits, strict=True):
            m.save(path)
        if args.select == "closed-loop":
            from bioavoid.experiments.selection import closed_loop_successes, selection_seed

            t1 = time.perf_counter()
            select_options = {
                "perception": args.perception,
                "lighting": args.lighting,
                "trials": args.select_trials,
                "seed": selection_seed(args.seed),
                "camera_rate": camera_hz,
                "workers": args.workers,
                "progress": not args.no_progress,
            }
            successes = closed_loop_successes(fit_paths, **select_options)
            chosen = max(range(len(fits)), key=lambda k: (successes[k], -scores[k]))
            gain_successes = {1.0: successes[chosen]}
            for gain in sorted(set(args.select_gains or ())):
                gain_successes[gain] = closed_loop_successes(
                    [fit_paths[chosen]], lstm_gain=gain, **select_options
                )[0]
            # Most successes; a tie keeps the lower gain (nearer the seed's controller).
            kept_gain = max(gain_successes, key=lambda g: (gain_successes[g], -g))
            t_select = time.perf_counter() - t1
    model, history = fits[chosen]
    try:
        folder = os.path.dirname(os.path.abspath(weights))
        os.makedirs(folder, exist_ok=True)
        model.save(weights)
    except OSError as exc:
        raise CliError(f"--weights: cannot write {weights} ({exc.strerror or exc})") from None
    n = sum(len(tr) for tr in trajs)
    plot = os.path.join(args.out, "loss.png")
    plot_history(
        history, plot, f"LSTM 2-{args.hidden}-1 (sigmoid), {len(trajs)} trajectories, {n} samples"
    )
    e_all = np.concatenate([tr.arrays["e"] for tr in trajs])
    # The loss of always predicting the mean target, to read the final loss against.
    baseline = float(np.mean((e_all - e_all.mean()) ** 2))
    distance = sum(tr.distance_m for tr in trajs)
    collisions = sum(tr.collisions for tr in trajs)
    report = {
        "command": "bioavoid train hexapod",
        "seed": args.seed,
        "perception": args.perception,
        "lighting": args.lighting,
        "teacher": teacher,
        "camera_hz": camera_hz,
        "expert_side_bias": side_bias if teacher == "expert" else None,
        "guide": guide_used,
        "samples": n,
        "trajectories": [
            {
                "arena_seed": tr.arena_seed,
                "family": tr.family,
                "samples": len(tr),
                "distance_m": round(tr.distance_m, 3),
                "collisions": tr.collisions,
                "turning_fraction": round(float(np.mean(tr.arrays["e"] != 0)), 4),
            }
            for tr in trajs
        ],
        "arenas": arenas,
        "teacher_walks": {
            "distance_m": round(distance, 3),
            "collisions": collisions,
            "collisions_per_100m": round(100.0 * collisions / distance, 3) if distance else None,
        },
        "lstm": {
            "hidden": args.hidden,
            "iterations": args.iterations,
            "lr": args.lr,
            "clip_norm": args.clip_norm,
            "validation_fraction": args.validation,
            "initial_loss": float(history.loss[0]),
            "final_loss": float(history.loss[-1]),
            "best_iteration": history.best_iteration,
            "validation_loss": (
                None if history.val_loss is None else float(history.val_loss.min())
            ),
            "validation_arenas": [arenas[i] for i in sorted(held)],
            "mean_target_baseline_loss": baseline,
            "fits": [
                {
                    "init_seed": args.seed + k,
                    "best_validation_loss": None if h.val_loss is None else float(h.val_loss.min()),
                    "best_iteration": h.best_iteration,
                    "final_loss": float(h.loss[-1]),
                    "closed_loop_successes": None if successes is None else successes[k],
                }
                for k, (_, h) in enumerate(fits)
            ],
            "select": args.select if len(fits) > 1 else None,
            "select_trials": args.select_trials if successes is not None else None,
            "select_trial_seed": selection_seed(args.seed) if successes is not None else None,
            "chosen_fit": chosen,
            "select_gains": (
                None
                if gain_successes is None or len(gain_successes) < 2
                else {
                    "successes": {f"{g:g}": v for g, v in gain_successes.items()},
                    "kept_gain": kept_gain,
                }
            ),
        },
        "weights": os.path.abspath(weights),
        "seconds": {
            "collect": round(t_collect, 1),
            "train": round(sum(h.seconds for _, h in fits), 1),
            "select": round(t_select, 1),
            "total": round(time.perf_counter() - t0, 1),
        },
    }
    with open(os.path.join(args.out, "train_report.json"), "w") as fh:
        json.dump(report, fh, indent=2)
    if len(fits) > 1:
        listed = ", ".join(
            f"{args.seed + k}: {v:.4g}" + ("" if successes is None else f", {successes[k]}/"
                                           f"{args.select_trials} trials")
            for k, v in enumerate(scores)
        )  # fmt: skip
        # Name the kept fit by its init seed, as listed (``chosen_fit`` in the report
        # is its 0-based index).
        print(
            f"per fit (init seed: best validation loss) {listed}; kept init seed "
            f"{args.seed + chosen}"
        )
    if gain_successes is not None and len(gain_successes) > 1:
        listed = ", ".join(f"{g:g}: {v}/{args.select_trials}" for g, v in gain_successes.items())
        print(
            f"kept fit per LSTM gain {listed}; best gain {kept_gain:g} (run it with "
            f"bioavoid run --lstm-gain {kept_gain:g})"
        )
    print(
        f"collected {n} samples on {len(trajs)} training arenas ({distance:.1f} m, "
        f"{collisions} {teacher} collisions; {perception_label(args.perception)}, "
        f"{args.lighting} "
        f"lighting) in {t_collect:.0f} s; "
        f"trained 2-{args.hidden}-1 in {report['seconds']['train']:.0f} s: loss "
        f"{history.loss[0]:.4g} -> {history.loss[-1]:.4g} (mean-target baseline "
        f"{baseline:.4g}); wrote {weights}, {plot} and "
        f"{os.path.join(args.out, 'train_report.json')}"
    )
    return 0
