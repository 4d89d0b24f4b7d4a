"""``bioavoid run``: the seed 000 experiment (§4.2) on the hexapod's evaluation arenas.

With no arguments: 20 aimed trials each for the LSTM controller (§3.3, the
shipped weights) and the direct mapping (eq. (9), [3]), plus a 140 m continuous
crawl with the LSTM; prints this run's numbers beside the paper's (17/20
successes; ≈ 140 m with 8 collisions, 5.7 per 100 m; the direct mapping "unable
to operate" in clutter) and writes the report folder (see
:mod:`bioavoid.experiments.runner`).

``--perception nearness`` runs the same experiment on the depth-aware LGMD
(:mod:`bioavoid.experiments.perception`; not seed 000's perception) with its own
shipped weights; ``--perception grey-derotated`` on the grey frames with the
camera's rotation removed (no shipped weights: pass ``--weights``);
``--perception parallax`` on a range cue from the grey camera's motion parallax
(:mod:`bioavoid.parallax`; no LGMD), with its own shipped weights;
``--gyro-error-deg`` and ``--odometry-error`` give its gyro and odometry
Gaussian errors per frame interval, a model of real sensors' (default: exact);
the gyro's also applies to the derotated perceptions (``grey-derotated``,
``grey-zone-derotated``, ``nearness``), which read the camera's rotation.
``--lighting room`` lights the rooms by their lamps instead of mostly by a lamp
on the camera (:func:`bioavoid.envs.arena.build_arena`). ``--lstm-gain K`` scales
the LSTM's estimate of e before eq. (9) (:class:`bioavoid.control.LstmController`).
"""

from __future__ import annotations

import argparse
import math
import os
import sys
from pathlib import Path

from bioavoid.commands import CliError, add_lighting_option, add_perception_option

CONTROLLER_CHOICES = ("lstm", "direct", "expert", "all")


def shipped_weights(perception: str = "grey") -> Path:
    """Where the package's trained LSTM weights for ``perception`` live."""
    from bioavoid.experiments.perception import WEIGHTS
    from bioavoid.experiments.weights import weights_path

    return weights_path(WEIGHTS[perception], must_exist=False)


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "run",
        help="run the seed 000 experiment (trials + crawl) and write a report",
        description=(
            "Seed 000 §4.2 on the MuJoCo hexapod: aimed trials (start 1-1.5 m from an "
            "obstacle, success = 4 m of path without touching anything, 75 s timeout) "
            "for the LSTM and the direct mapping on evaluation arenas, and a continuous "
            "crawl with back-off after each collision. Writes results.json, trials.csv, "
            "crawl.csv, frames.npz and PNG plots to --out."
        ),
    )
    p.add_argument("--seed", type=int, default=0, help="experiment seed (default 0)")
    p.add_argument("--trials", type=int, default=20, help="trials per controller (default 20)")
    p.add_argument("--no-crawl", action="store_true", help="skip the continuous crawl")
    p.add_argument("--crawl-m", type=float, default=140.0, help="crawl distance in m (default 140)")
    p.add_argument("--out", default="report", metavar="DIR", help="report folder (report/)")
    p.add_argument(
        "--controller",
        choices=CONTROLLER_CHOICES,
        default=None,
        help=(
            "controller for trials and crawl (default: lstm and direct, both measured "
            "the same way; 'all' adds expert if installed)"
        ),
    )
    p.add_argument(
        "--workers", type=int, default=None, help="worker processes (default: all cores)"
    )
    p.add_argument("--video", action="store_true", help="write trial_video.mp4 of one trial")
    p.add_argument(
        "--weights",
        default=None,
        metavar="PATH",
        help="LSTM weights .npz (default: the shipped weights of --perception: "
        "lstm_seed000.npz for grey, lstm_nearness_seed000.npz for nearness, "
        "lstm_parallax_seed000.npz for parallax; none is shipped for grey-derotated, "
        "grey-zone and grey-zone-derotated)",
    )
    add_perception_option(
        p,
        " (all five extensions, not the seed's perception; see bioavoid.experiments.perception)",
    )
    add_lighting_option(p)
    p.add_argument("--path-m", type=float, default=4.0, help="trial path length in m (4)")
    p.add_argument(
        "--timeout-s", type=float, default=75.0, help="trial timeout in simulated s (75)"
    )
    p.add_argument(
        "--camera-hz",
        type=float,
        default=None,
        help="camera / LGMD / controller rate in Hz (default: the rate the shipped weights "
        "were trained at, bioavoid.experiments.CAMERA_HZ = 5)",
    )
    p.add_argument(
        "--gyro-error-deg",
        type=float,
        default=0.0,
        metavar="DEG",
        help="with --perception parallax, nearness, grey-derotated or grey-zone-derotated: "
        "the gyro's error per frame interval, σ in degrees about each camera axis "
        "(default 0: exact)",
    )
    p.add_argument(
        "--odometry-error",
        type=float,
        default=0.0,
        metavar="SHARE",
        help="with --perception parallax: the leg odometry's error per frame interval, "
        "σ per axis as a share of the step (e.g. 0.1; default 0: exact)",
    )
    p.add_argument(
        "--lstm-gain",
        type=float,
        default=1.0,
        metavar="K",
        help="scale the LSTM's e by K before eq. (9), limited to ±0.5 (default 1: seed 000's "
        "controller; not the seed's method, see sims/README.md, 'A gain on the network's "
        "estimate')",
    )
    p.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    p.add_argument("--no-plots", action="store_true", help="skip the PNG plots")
    p.set_defaults(func=_run)


def _resolve_weights(arg: str | None, perception: str = "grey") -> str:
    from bioavoid._core import Lstm

    if arg is None:
        path = shipped_weights(perception)
        from bioavoid.experiments.perception import SHIPPED_PERCEPTIONS, WEIGHTS

        if perception not in SHIPPED_PERCEPTIONS and not path.is_file():
            raise CliError(
                f"--weights: no weights are shipped for --perception {perception}; train "
                f"them with `bioavoid train hexapod --perception {perception} --out DIR` "
                f"and pass --weights DIR/{WEIGHTS[perception]}"
            )
        if not path.is_file():
            raise CliError(
                f"no trained LSTM weights at {path}; run `bioavoid train hexapod "
                f"--perception {perception}` first (or pass --weights PATH)"
            )
    else:
        path = Path(arg)
        if not path.is_file():
            raise CliError(f"--weights: {arg}: no such file")
    try:
        model = Lstm.load(path)
    except (OSError, ValueError) as exc:
        raise CliError(f"--weights: {path}: not a valid LSTM weights file ({exc})") from None
    if model.input_size != 2 or model.output_size != 1:
        raise CliError(
            f"--weights: {path}: expected a 2-input, 1-output LSTM (seed 000 §3.3), got "
            f"{model.input_size}-{model.hidden_size}-{model.output_size}"
        )
    return str(path)


def _run(args: argparse.Namespace) -> int:
    from bioavoid.experiments import runner
    from bioavoid.experiments.trials import expert_available

    if args.trials < 0:
        raise CliError(f"--trials: must be ≥ 0, got {args.trials}")
    if not args.crawl_m >= 0:
        raise CliError(f"--crawl-m: must be ≥ 0, got {args.crawl_m}")
    if args.workers is not None and args.workers < 1:
        raise CliError(f"--workers: must be ≥ 1, got {args.workers}")
    if not args.path_m > 0:
        raise CliError(f"--path-m: must be > 0, got {args.path_m}")
    if not args.timeout_s > 0:
        raise CliError(f"--timeout-s: must be > 0, got {args.timeout_s}")
    if args.camera_hz is not None and not (math.isfinite(args.camera_hz) and args.camera_hz > 0):
        raise CliError(f"--camera-hz: must be > 0, got {args.camera_hz}")
    if not 0 <= args.seed < 1000:
        raise CliError(f"--seed: expected 0 ≤ seed < 1000, got {args.seed}")
    from bioavoid.experiments.perception import check_sensor_errors

    try:
        sensor_errors = check_sensor_errors(
            (args.gyro_error_deg, args.odometry_error), args.perception
        )
    except ValueError as exc:
        raise CliError(f"--gyro-error-deg, --odometry-error: {exc}") from None
    from bioavoid.control import check_gain

    try:
        check_gain(args.lstm_gain, "--lstm-gain")
    except ValueError as exc:
        raise CliError(str(exc)) from None
    weights = _resolve_weights(args.weights, args.perception)
    if args.controller is None:
        controllers, crawl = ["lstm", "direct"], ["lstm", "direct"]
    elif args.controller == "all":
        controllers = ["lstm", "direct"]
        if expert_available():
            controllers.append("expert")
        else:
            print(
                "bioavoid run: no bioavoid.experiments.expert with ExpertController(env)"
                ".step(info) -> turn_mm; skipping expert",
                file=sys.stderr,
            )
        crawl = list(controllers)
    elif args.controller == "expert" and not expert_available():
        raise CliError(
            "--controller expert: no bioavoid.experiments.expert with "
            "ExpertController(env).step(info) -> turn_mm is installed"
        )
    else:
        controllers, crawl = [args.controller], [args.controller]
    crawl_m = 0.0 if args.no_crawl else args.crawl_m
    if args.trials == 0 and crawl_m == 0:
        raise CliError("nothing to run: --trials 0 with --no-crawl (or --crawl-m 0)")
    os.environ.setdefault("MUJOCO_GL", "egl")
    try:
        results = runner.run_experiment(
            args.out,
            weights=weights,
            controllers=controllers,
            crawl_controllers=crawl,
            trials=args.trials,
            crawl_m=crawl_m,
            seed=args.seed,
            workers=args.workers,
            video=args.video,
            path_m=args.path_m,
            timeout_s=args.timeout_s,
            progress=not args.no_progress,
            plots=not args.no_plots,
            camera_rate=args.camera_hz,
            perception=args.perception,
            lighting=args.lighting,
            sensor_errors=sensor_errors,
            lstm_gain=args.lstm_gain,
        )
    except OSError as exc:
        raise CliError(f"--out: {args.out}: {exc.strerror or exc}") from None
    print(runner.format_table(results))
    print(f"report: {Path(args.out) / 'results.json'}")
    for name, path in sorted(results["files"].items()):
        print(f"  {name}: {path}")
    return 0
