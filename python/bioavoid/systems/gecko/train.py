"""``bioavoid train gecko``: seed 004's obstacle detector (§3.2, Table 4) trained on
bioavoid's rendered dataset, exported to ONNX, and measured on the held-out split.

:class:`TrainConfig` is the recipe (a TOML table ``[gecko]``; ``recipes/detector.toml``
made the shipped model). :func:`train`:

1. renders the dataset (:func:`bioavoid.systems.gecko.dataset.export`), or reads
   ``dataset`` if given;
2. builds the YOLO architecture file the trainer ships (``architecture``, e.g. its
   ``yolov5.yaml``) at the recipe's depth and width for the eight classes, and
   trains it from random weights — nothing pretrained can be fetched here, and the
   paper fine-tuned COCO weights;
3. exports the best epoch's weights to ONNX at ``export_size`` (YOLOv8 output layout,
   read by :class:`bioavoid.perception.detector.OnnxDetector`);
4. runs the exported file through :class:`~bioavoid.perception.detector.OnnxDetector`
   on the test split and measures it with
   :func:`bioavoid.perception.detection_metrics.evaluate_detections`: mAP@0.5,
   mAP@0.5:0.95, per-class AP, the best-F1 confidence and the latency per frame;
5. writes ``gecko_detector.onnx``, its model card ``gecko_detector.md`` and the
   manifest ``gecko_detector.json`` (the recipe, the trainer's version, the metrics,
   the epochs' validation curve) into ``weights`` (default ``out``).

The trainer is Ultralytics (``pip install 'bioavoid[yolo]'``; AGPL-3.0), an optional
extra used by this command only: the package runs the exported model with
onnxruntime or OpenCV and never imports the trainer. This module imports nothing
heavy at import time.
"""

from __future__ import annotations

import json
import os
import shutil
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from bioavoid.config import config_to_mapping, option
from bioavoid.errors import ConfigError

__all__ = [
    "DETECTOR_FILE",
    "EVAL_CONFIDENCE",
    "EVAL_IOU",
    "MANIFEST_FILE",
    "DetectorMeter",
    "TrainConfig",
    "evaluate_model",
    "read_labels",
    "train",
]

#: The exported model and its manifest (``weights/`` holds the shipped pair).
DETECTOR_FILE = "gecko_detector.onnx"
MANIFEST_FILE = "gecko_detector.json"
#: The evaluation's NMS thresholds: every box down to a confidence of 0.001, so that
#: the precision–recall curves reach low confidences (as YOLO's validation does).
EVAL_CONFIDENCE = 0.001
EVAL_IOU = 0.6
#: The trainer's package, its licence and the extra that installs it.
TRAINER = "ultralytics"
TRAINER_LICENCE = "AGPL-3.0"


def _check(name: str, ok: bool, message: str) -> None:
    if not ok:
        raise ConfigError(name, message)


@dataclass(frozen=True)
class TrainConfig:
    """Seed 004's detector (Table 4: Adam, learning rate 0.01, momentum 0.937, batch
    16, 100 epochs) on ``images`` rendered frames of dataset ``dataset_seed``, from
    the trainer's ``architecture`` file at ``depth`` × ``width`` without pretrained
    weights. The defaults are Table 4's; ``recipes/detector.toml`` is the recipe of
    the shipped model."""

    images: int = option(2000, "dataset images to render (split 80/10/10)", metavar="N")
    dataset_seed: int = option(0, "seed of the rendered dataset", metavar="SEED")
    dataset: str = option("", "an exported dataset folder to train on (default: render one)",
                          metavar="DIR")  # fmt: skip
    architecture: str = option("yolov5.yaml", "the trainer's architecture file", metavar="FILE")
    init: str = option("", "the trainer's weights (.pt) of an earlier stage to start from "
                       "(default: random weights)", metavar="FILE")  # fmt: skip
    depth: float = option(0.33, "depth multiple of the architecture")
    width: float = option(0.25, "width multiple of the architecture")
    imgsz: int = option(320, "training image size (px, square mosaics)", metavar="PX")
    export_size: tuple[int, ...] = option(
        (224, 320), "the ONNX model's input (height, width; multiples of 32)", metavar="PX"
    )
    epochs: int = option(100, "training epochs", metavar="N")
    batch: int = option(16, "images per batch", metavar="N")
    optimizer: str = option("Adam", "optimiser", choices=("Adam", "AdamW", "SGD"))
    lr0: float = option(0.01, "initial learning rate")
    momentum: float = option(0.937, "momentum (Adam's beta1)")
    seed: int = option(0, "training seed", metavar="SEED")

    def __post_init__(self) -> None:
        _check("images", self.images >= 10, f"must be >= 10, got {self.images}")
        _check("epochs", self.epochs >= 1, f"must be >= 1, got {self.epochs}")
        _check("batch", self.batch >= 1, f"must be >= 1, got {self.batch}")
        _check("imgsz", self.imgsz >= 32 and self.imgsz % 32 == 0,
               f"must be a multiple of 32, got {self.imgsz}")  # fmt: skip
        _check("export_size", len(self.export_size) == 2
               and all(v >= 32 and v % 32 == 0 for v in self.export_size),
               f"expected (height, width), multiples of 32, got {self.export_size}")  # fmt: skip
        _check("depth", 0.0 < self.depth <= 2.0, f"must be in (0, 2], got {self.depth}")
        _check("width", 0.0 < self.width <= 2.0, f"must be in (0, 2], got {self.width}")
        _check("lr0", 0.0 < self.lr0 < 1.0, f"must be in (0, 1), got {self.lr0}")
        _check("momentum", 0.0 <= self.momentum < 1.0, f"must be in [0, 1), got {self.momentum}")


def read_labels(path: str | os.PathLike[str], size: tuple[int, int]) -> list[Any]:
    """The boxes of a YOLO label file (``class xc yc w h``, normalised) of an image
    of ``size`` (height, width), as :class:`~bioavoid.perception.detector.Box` of
    confidence 1 (ValueError naming the file for a malformed line)."""
    from bioavoid.systems.gecko.dataset import label_boxes
    from bioavoid.systems.gecko.props import CLASSES

    labels = []
    for n, line in enumerate(Path(path).read_text().splitlines(), 1):
        if not line.strip():
            continue
        parts = line.split()
        try:
            if len(parts) != 5:
                raise ValueError
            c, xc, yc, bw, bh = int(parts[0]), *(float(v) for v in parts[1:])
            if not 0 <= c < len(CLASSES):
                raise ValueError
        except ValueError:
            raise ValueError(f"{path}:{n}: expected 'class xc yc w h', got {line!r}") from None
        labels.append((c, xc, yc, bw, bh))
    return label_boxes(labels, size)


class DetectorMeter:
    """An ONNX model's boxes for the metrics (every box down to
    :data:`EVAL_CONFIDENCE`) and its time per frame at the loop's operating point
    (letterbox, inference and NMS at confidence 0.573, one thread)."""

    def __init__(self, model: str | os.PathLike[str], backend: str = "auto") -> None:
        from bioavoid.perception.detector import OnnxDetector
        from bioavoid.systems.gecko.avoidance import AvoidanceConfig
        from bioavoid.systems.gecko.props import CLASSES

        self.full = OnnxDetector(model, CLASSES, confidence=EVAL_CONFIDENCE, iou=EVAL_IOU,
                                 backend=backend)  # fmt: skip
        self.operating = OnnxDetector(model, CLASSES, confidence=AvoidanceConfig().threshold,
                                      backend=backend)  # fmt: skip
        self.seconds: list[float] = []

    def __call__(self, frame: Any) -> list[Any]:
        """The frame's boxes for the metrics; times the operating point's detection."""
        boxes = self.full.detect(frame)
        t = time.perf_counter()
        self.operating.detect(frame)
        self.seconds.append(time.perf_counter() - t)
        return boxes


def evaluate_model(
    model: str | os.PathLike[str],
    dataset: str | os.PathLike[str],
    split: str = "test",
    *,
    backend: str = "auto",
    progress: bool = False,
) -> dict[str, Any]:
    """Run the ONNX ``model`` on the ``split`` images of an exported ``dataset``
    folder (:func:`bioavoid.systems.gecko.dataset.export`) and measure it
    (:func:`~bioavoid.perception.detection_metrics.evaluate_detections`), with its
    median latency per frame (:class:`DetectorMeter`)."""
    import cv2
    import numpy as np
    from tqdm import tqdm

    from bioavoid.perception.detection_metrics import evaluate_detections
    from bioavoid.perception.detector import Frame
    from bioavoid.systems.gecko.props import CLASSES

    root = Path(dataset)
    images = sorted((root / "images" / split).glob("*.png"))
    if not images:
        raise FileNotFoundError(f"dataset: no images in {root / 'images' / split}")
    meter = DetectorMeter(model, backend)
    detections, truths = [], []
    for path in tqdm(images, desc=f"evaluate {split}", unit="image", disable=not progress):
        bgr = cv2.imread(str(path), cv2.IMREAD_COLOR)
        if bgr is None:
            raise ValueError(f"dataset: {path} is not a readable image")
        frame = Frame(np.ascontiguousarray(bgr[:, :, ::-1]))
        detections.append(meter(frame))
        truths.append(read_labels(root / "labels" / split / f"{path.stem}.txt", frame.size))
    metrics = evaluate_detections(detections, truths, CLASSES).to_dict()
    metrics["latency_ms"] = round(1000 * float(np.median(meter.seconds)), 2)
    metrics["backend"] = meter.operating.backend
    metrics["input_size"] = list(meter.operating.input_size)
    return metrics


def _architecture(config: TrainConfig, folder: Path) -> Path:
    """The trainer's architecture file at the recipe's scale and eight classes."""
    import yaml
    from ultralytics.cfg import ROOT as cfg_root

    from bioavoid.systems.gecko.props import CLASSES

    found = sorted(Path(cfg_root, "cfg", "models").rglob(config.architecture))
    _check("architecture", bool(found), f"no file {config.architecture!r} in the trainer")
    spec = yaml.safe_load(found[0].read_text())
    spec["nc"] = len(CLASSES)
    spec["scales"] = {"g": [config.depth, config.width, 1024]}
    spec["scale"] = "g"
    path = folder / f"gecko_{Path(config.architecture).stem}.yaml"
    path.write_text(yaml.safe_dump(spec, sort_keys=False))
    return path


def _sha256(path: str) -> str:
    import hashlib

    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def model_card(manifest: dict[str, Any]) -> str:
    """The model card (Markdown) of the exported detector."""
    m, r = manifest["test"], manifest["recipe"]
    ap = "\n".join(f"| {c} | {manifest['test']['truths'][c]} | {m['ap50'][c]} | "
                   f"{m['ap50_95'][c]} |" for c in m["ap50"])  # fmt: skip
    return (
        f"# `{DETECTOR_FILE}` — seed 004's obstacle detector (xiang2026 §3.2)\n\n"
        f"**What it is.** A YOLO ({r['architecture']} at depth {r['depth']}, width "
        f"{r['width']}; {manifest['parameters']:,} parameters) for the eight classes "
        "chair, door, cabinet, toolbox, desk, screen, guardrail, vehicle, trained from "
        + (
            f"the weights of an earlier stage (sha256 {manifest['init_sha256'][:12]}…) "
            if r.get("init")
            else "random weights "
        )
        + f"on {r['images']} rendered frames of `bioavoid gecko dataset` "
        f"(seed {r['dataset_seed']}) for {r['epochs']} epochs in "
        f"{manifest['train_s'] / 60:.0f} min on {manifest['threads']} CPU threads with "
        f"{manifest['trainer']} {manifest['trainer_version']} ({TRAINER_LICENCE}). "
        f"Input {m['input_size'][0]} × {m['input_size'][1]} RGB, letterboxed; output in "
        "YOLOv8's layout (1, 4 + 8, N). Run it with "
        "`bioavoid.perception.detector.OnnxDetector`.\n\n"
        f"**Held-out test split** ({m['images']} images, never trained or validated on): "
        f"mAP@0.5 {m['map50']}, mAP@0.5:0.95 {m['map50_95']}, best mean F1 "
        f"{m['best_f1']} at confidence {m['best_f1_conf']} (precision {m['precision']}, "
        f"recall {m['recall']}); {m['latency_ms']} ms per frame on one thread "
        f"({m['backend']}).\n\n"
        "| class | boxes | AP@0.5 | AP@0.5:0.95 |\n|---|---|---|---|\n" + ap + "\n\n"
        "**Limits.** Simulated frames only: MuJoCo's props, floor and lighting; it has "
        "never seen a camera image.\n\n"
        "**Recipe.**\n\n```bash\npip install 'bioavoid[yolo]'\n" + _commands(r) + "\n```\n"
    )


def _commands(recipe: dict[str, Any]) -> str:
    """The command that made a model of ``recipe`` (the shipped recipe's, with
    ``--init FILE`` if it started from earlier weights)."""
    command = ("bioavoid train gecko --config python/bioavoid/systems/gecko/recipes/"
               "detector.toml --out DIR")  # fmt: skip
    return command + " --init EARLIER/trainer/weights/best.pt" if recipe.get("init") else command


def train(
    config: TrainConfig,
    out: Path,
    *,
    workers: int | None = None,
    progress: bool = True,
    weights: str | Path | None = None,
) -> dict[str, Any]:
    """Train, export and measure the detector (module docstring)."""
    init = Path(config.init).resolve() if config.init else None
    _check("init", init is None or init.is_file(), f"no such file {init}")
    try:
        import torch
        from ultralytics import YOLO
        from ultralytics import __version__ as trainer_version
    except ImportError as exc:
        raise ImportError(
            f"bioavoid train gecko needs the trainer ({exc.name}): "
            f"pip install 'bioavoid[yolo]' (Ultralytics, {TRAINER_LICENCE})"
        ) from None
    from bioavoid.systems.gecko.dataset import export
    from bioavoid.systems.gecko.props import CLASSES

    out = Path(out).resolve()
    folder = Path(weights).resolve() if weights is not None else out
    out.mkdir(parents=True, exist_ok=True)
    folder.mkdir(parents=True, exist_ok=True)
    threads = max(1, workers or os.cpu_count() or 1)
    # The trainer keeps one core free for its data loaders (its NUM_THREADS =
    # cores − 1) and sets torch's threads from it when it selects the CPU.
    import ultralytics.utils.torch_utils as trainer_torch

    trainer_torch.NUM_THREADS = threads
    torch.set_num_threads(threads)
    if config.dataset:
        dataset = Path(config.dataset).resolve()
        _check("dataset", (dataset / "data.yaml").is_file(), f"no data.yaml in {dataset}")
    else:
        dataset = out / "dataset"
        export(dataset, config.images, seed=config.dataset_seed, progress=progress)
    if init is not None:
        model = YOLO(str(init))
        nc = len(getattr(model, "names", None) or {})
        _check("init", nc == len(CLASSES), f"{init} has {nc} classes, expected {len(CLASSES)}")
    else:
        model = YOLO(str(_architecture(config, out)))
    started = time.perf_counter()
    model.train(
        data=str(dataset / "data.yaml"), epochs=config.epochs, imgsz=config.imgsz,
        batch=config.batch, optimizer=config.optimizer, lr0=config.lr0,
        momentum=config.momentum, seed=config.seed, deterministic=True, device="cpu",
        workers=min(threads, 2), pretrained=bool(config.init), amp=False, plots=False,
        project=str(out), name="trainer", exist_ok=True, verbose=progress,
    )  # fmt: skip
    train_s = time.perf_counter() - started
    run = out / "trainer"
    best = YOLO(str(run / "weights" / "best.pt"))
    exported = best.export(format="onnx", imgsz=list(config.export_size), simplify=True,
                           dynamic=False, device="cpu")  # fmt: skip
    target = folder / DETECTOR_FILE
    shutil.copyfile(exported, target)
    curve = []
    if (run / "results.csv").is_file():
        import csv

        with open(run / "results.csv") as fh:
            for row in csv.DictReader(fh):
                row = {k.strip(): v.strip() for k, v in row.items()}
                curve.append([int(float(row["epoch"])), float(row["metrics/mAP50(B)"]),
                              float(row["metrics/mAP50-95(B)"])])  # fmt: skip
    test = evaluate_model(target, dataset, "test", progress=progress)
    manifest = {
        "recipe": config_to_mapping(config),
        "command": _commands(config_to_mapping(config)),
        "trainer": TRAINER,
        "trainer_version": trainer_version,
        "trainer_licence": TRAINER_LICENCE,
        "init_sha256": _sha256(config.init) if config.init else None,
        "parameters": int(sum(p.numel() for p in best.model.parameters())),
        "threads": threads,
        "train_s": round(train_s, 1),
        "bytes": target.stat().st_size,
        "test": test,
        "curve_fields": ["epoch", "val_map50", "val_map50_95"],
        "curve": curve,
    }
    with open(folder / MANIFEST_FILE, "w") as fh:
        json.dump(manifest, fh, indent=1)
    (folder / DETECTOR_FILE).with_suffix(".md").write_text(model_card(manifest))
    summary = (
        f"trained {config.epochs} epochs in {train_s / 60:.1f} min; test split "
        f"({test['images']} images): mAP@0.5 {test['map50']}, mAP@0.5:0.95 "
        f"{test['map50_95']}, best F1 {test['best_f1']} at {test['best_f1_conf']}, "
        f"{test['latency_ms']} ms/frame; wrote {DETECTOR_FILE}, {MANIFEST_FILE} and the "
        f"model card to {folder}"
    )
    return {"summary": summary, **manifest}
