"""Side-by-side timings of seed 004's learned obstacle detector (the shipped YOLO
ONNX model, or ``--model FILE``) on the gecko's head-camera frames.

    python benches/compare_detector.py            # median of 200 frames per backend
    python benches/compare_detector.py --quick    # median of 40

Each backend runs :class:`bioavoid.perception.detector.OnnxDetector` — letterbox,
inference and class-aware NMS at the loop's confidence 0.573 — on one thread:

* onnxruntime (spinning off: a spinning thread would take the simulation's core);
* OpenCV's dnn module;
* onnxruntime on two threads, spinning on and off (the other core is the one the
  physics runs on during the loop).

Frames are rendered once, up front, from the held-out test split of the dataset
(``bioavoid gecko dataset``'s scenes); all backends are measured in the same run on
the same frames, reported as ms per frame (median and 90th percentile) and the ratio
to onnxruntime on one thread. The boxes of the backends are compared too.
"""

from __future__ import annotations

import argparse
import json
import os
import time

import numpy as np
from bioavoid.perception.detector import Frame, OnnxDetector
from bioavoid.systems.gecko.avoidance import AvoidanceConfig
from bioavoid.systems.gecko.dataset import render_sample, scene_seed, split_indices
from bioavoid.systems.gecko.loop import shipped_model
from bioavoid.systems.gecko.props import CLASSES


def ort_detector(model: str, threads: int, spinning: bool) -> OnnxDetector:
    """An onnxruntime detector on ``threads`` threads (OnnxDetector's own is one thread,
    spinning off)."""
    import onnxruntime as ort

    det = OnnxDetector(model, CLASSES, confidence=AvoidanceConfig().threshold,
                       backend="onnxruntime")  # fmt: skip
    if threads != 1 or spinning:
        options = ort.SessionOptions()
        options.intra_op_num_threads = threads
        options.inter_op_num_threads = 1
        options.add_session_config_entry(
            "session.intra_op.allow_spinning", "1" if spinning else "0"
        )
        det._runtime = ort.InferenceSession(model, options, providers=["CPUExecutionProvider"])
    return det


def time_frames(det: OnnxDetector, frames: list[Frame]) -> tuple[np.ndarray, list]:
    """Seconds per frame (after 5 warm-up frames) and the boxes."""
    for f in frames[:5]:
        det.detect(f)
    seconds, boxes = [], []
    for f in frames:
        t = time.perf_counter()
        boxes.append(det.detect(f))
        seconds.append(time.perf_counter() - t)
    return np.array(seconds), boxes


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--model", default=shipped_model(), help="YOLO ONNX file (default: shipped)")
    ap.add_argument("--quick", action="store_true", help="40 frames instead of 200")
    ap.add_argument("--json", metavar="FILE", help="also write the numbers as JSON")
    args = ap.parse_args()
    n = 40 if args.quick else 200
    frames = [Frame(render_sample(scene_seed(k))[0]) for k in split_indices(2000)["test"][:n]]
    h, w = frames[0].size
    ort1 = OnnxDetector(args.model, CLASSES, confidence=AvoidanceConfig().threshold,
                        backend="onnxruntime")  # fmt: skip
    variants = {
        "onnxruntime, 1 thread": ort1,
        "opencv dnn, 1 thread": OnnxDetector(
            args.model, CLASSES, confidence=AvoidanceConfig().threshold, backend="opencv",
            input_size=ort1.input_size,
        ),
        "onnxruntime, 2 threads, spinning off": ort_detector(args.model, 2, False),
        "onnxruntime, 2 threads, spinning on": ort_detector(args.model, 2, True),
    }  # fmt: skip
    rows, boxes = {}, {}
    for name, det in variants.items():
        s, b = time_frames(det, frames)
        rows[name] = {"median_ms": 1000 * float(np.median(s)),
                      "p90_ms": 1000 * float(np.percentile(s, 90))}  # fmt: skip
        boxes[name] = b
    base = rows["onnxruntime, 1 thread"]["median_ms"]
    print(f"{os.path.basename(args.model)}, input {ort1.input_size[0]}×{ort1.input_size[1]}, "
          f"{n} frames of {w}×{h}, confidence {AvoidanceConfig().threshold}")  # fmt: skip
    for name, r in rows.items():
        r["ratio_to_ort_1_thread"] = r["median_ms"] / base
        print(f"  {name:<38} {r['median_ms']:6.2f} ms (p90 {r['p90_ms']:6.2f})  "
              f"× {r['ratio_to_ort_1_thread']:.2f}")  # fmt: skip
    # The backends' boxes: same count per frame and corners within 0.5 px.
    a, b = boxes["onnxruntime, 1 thread"], boxes["opencv dnn, 1 thread"]
    same = sum(len(x) == len(y) and all(p.cls == q.cls and max(abs(p.x0 - q.x0), abs(p.y0 - q.y0),
               abs(p.x1 - q.x1), abs(p.y1 - q.y1)) < 0.5 for p, q in zip(x, y, strict=True))
               for x, y in zip(a, b, strict=True))  # fmt: skip
    print(f"  onnxruntime and OpenCV agree on {same}/{n} frames (boxes within 0.5 px)")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump({"frames": n, "rows": rows, "agree_frames": same}, fh, indent=1)


if __name__ == "__main__":
    main()
