"""Detection metrics of a detector against labelled images: the average precision of
each class at IoU thresholds, mAP@0.5 and mAP@0.5:0.95, and the confidence of the
best mean F1 — the numbers of seed 004's Tables 5–7 and Fig. 11.

The conventions are the ones YOLO trainers and COCO report, so that the numbers
compare with the paper's:

- a detection is a true positive at IoU threshold t when it overlaps an unmatched
  ground-truth box of its class in its image by IoU ≥ t; detections are matched in
  order of falling confidence, each to the unmatched truth it overlaps most;
- AP is the area under the precision envelope (precision made non-increasing in
  recall), sampled at 101 recall points (COCO);
- mAP@0.5:0.95 averages the AP over t = 0.50, 0.55, …, 0.95; mAPs average over the
  classes that have ground truth;
- the F1 curve: at each confidence c of a grid of 1001, each class's precision and
  recall of the detections with confidence ≥ c at IoU 0.5, its F1, and their mean
  over the classes; ``best_f1_conf`` is the c of its maximum (the paper's 0.573).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from bioavoid.perception.detector import Box, iou

__all__ = ["IOU_THRESHOLDS", "DetectionMetrics", "average_precision", "evaluate_detections"]

#: The IoU thresholds of mAP@0.5:0.95.
IOU_THRESHOLDS = tuple(round(0.5 + 0.05 * k, 2) for k in range(10))
_RECALL_POINTS = np.linspace(0.0, 1.0, 101)
_CONF_GRID = np.linspace(0.0, 1.0, 1001)


def average_precision(recall: np.ndarray, precision: np.ndarray) -> float:
    """The 101-point area under the precision envelope of a precision–recall curve
    (detections in order of falling confidence: ``recall`` non-decreasing)."""
    r = np.asarray(recall, dtype=np.float64)
    p = np.asarray(precision, dtype=np.float64)
    if r.shape != p.shape or r.ndim != 1:
        raise ValueError(f"recall, precision: expected two 1-D arrays of one length, got "
                         f"{r.shape} and {p.shape}")  # fmt: skip
    if r.size == 0:
        return 0.0
    if np.any(np.diff(r) < 0):
        raise ValueError("recall: must not decrease (detections in order of falling confidence)")
    # The envelope: the best precision at any recall at least this one.
    envelope = np.maximum.accumulate(p[::-1])[::-1]
    at = np.searchsorted(r, _RECALL_POINTS, side="left")
    sampled = np.where(at < r.size, envelope[np.minimum(at, r.size - 1)], 0.0)
    return float(sampled.mean())


@dataclass(frozen=True)
class DetectionMetrics:
    """What :func:`evaluate_detections` measured. ``ap50`` and ``ap50_95`` are per
    class (``None`` for a class without ground truth); ``precision`` and ``recall``
    are the class means at ``best_f1_conf``."""

    map50: float
    map50_95: float
    best_f1: float
    best_f1_conf: float
    precision: float
    recall: float
    ap50: dict[str, float | None]
    ap50_95: dict[str, float | None]
    images: int
    truths: dict[str, int]

    def to_dict(self) -> dict[str, Any]:
        """The fields as a JSON-ready dict (floats rounded to 4 places)."""

        def r(x: float | None) -> float | None:
            return None if x is None else round(float(x), 4)

        return {
            "map50": r(self.map50),
            "map50_95": r(self.map50_95),
            "best_f1": r(self.best_f1),
            "best_f1_conf": r(self.best_f1_conf),
            "precision": r(self.precision),
            "recall": r(self.recall),
            "ap50": {k: r(v) for k, v in self.ap50.items()},
            "ap50_95": {k: r(v) for k, v in self.ap50_95.items()},
            "images": self.images,
            "truths": dict(self.truths),
        }


def _match(
    detections: Sequence[Sequence[Box]], truths: Sequence[Sequence[Box]], cls: str, t: float
) -> tuple[np.ndarray, np.ndarray, int]:
    """Confidences (falling) and true-positive flags of class ``cls``'s detections at
    IoU threshold ``t``, and its number of truths."""
    records = []
    for image, dets in enumerate(detections):
        for d in dets:
            if d.cls == cls:
                records.append((d.confidence, image, d))
    records.sort(key=lambda rec: -rec[0])
    gts = [[g for g in image if g.cls == cls] for image in truths]
    used = [np.zeros(len(g), dtype=bool) for g in gts]
    conf = np.array([rec[0] for rec in records], dtype=np.float64)
    tp = np.zeros(len(records), dtype=bool)
    for k, (_, image, d) in enumerate(records):
        best, best_j = t, -1
        for j, g in enumerate(gts[image]):
            if not used[image][j]:
                o = iou(d, g)
                if o >= best:
                    best, best_j = o, j
        if best_j >= 0:
            used[image][best_j] = True
            tp[k] = True
    return conf, tp, sum(len(g) for g in gts)


def evaluate_detections(
    detections: Sequence[Sequence[Box]],
    truths: Sequence[Sequence[Box]],
    classes: Sequence[str],
) -> DetectionMetrics:
    """The metrics (module docstring) of ``detections[i]`` against ``truths[i]``, the
    boxes of image i, for ``classes``. Detections should be kept down to a low
    confidence (a YOLO evaluation's 0.001), or the curves end early."""
    if len(detections) != len(truths):
        raise ValueError(f"detections, truths: expected one list per image each, got "
                         f"{len(detections)} and {len(truths)}")  # fmt: skip
    if not classes:
        raise ValueError("classes: expected at least one class")
    for name, images in (("detections", detections), ("truths", truths)):
        for image in images:
            for b in image:
                if not isinstance(b, Box):
                    raise TypeError(f"{name}: expected lists of Box, got {type(b).__name__}")
                if b.cls not in classes:
                    raise ValueError(f"{name}: class {b.cls!r} is not one of {list(classes)}")
    ap50: dict[str, float | None] = {}
    ap50_95: dict[str, float | None] = {}
    counts: dict[str, int] = {}
    f1_curves, p_curves, r_curves = [], [], []
    for cls in classes:
        aps = []
        for t in IOU_THRESHOLDS:
            conf, tp, n = _match(detections, truths, cls, t)
            counts[cls] = n
            if n == 0:
                break
            ctp = np.cumsum(tp)
            recall = ctp / n
            precision = ctp / np.arange(1, len(tp) + 1)
            aps.append(average_precision(recall, precision))
            if t == IOU_THRESHOLDS[0]:
                # Precision and recall of the detections with confidence ≥ c.
                kept = np.searchsorted(-conf, -_CONF_GRID, side="right")
                tp_at = np.concatenate([[0], ctp])[kept]
                r_c = tp_at / n
                p_c = np.where(kept > 0, tp_at / np.maximum(kept, 1), 1.0)
                f1 = np.where(p_c + r_c > 0, 2 * p_c * r_c / np.maximum(p_c + r_c, 1e-12), 0.0)
                f1_curves.append(f1)
                p_curves.append(p_c)
                r_curves.append(r_c)
        ap50[cls] = aps[0] if aps else None
        ap50_95[cls] = float(np.mean(aps)) if aps else None
    present = [c for c in classes if ap50[c] is not None]
    if not present:
        raise ValueError("truths: no ground-truth boxes of any class")
    mean_f1 = np.mean(f1_curves, axis=0)
    k = int(np.argmax(mean_f1))
    return DetectionMetrics(
        map50=float(np.mean(np.array([ap50[c] for c in present], dtype=np.float64))),
        map50_95=float(np.mean(np.array([ap50_95[c] for c in present], dtype=np.float64))),
        best_f1=float(mean_f1[k]),
        best_f1_conf=float(_CONF_GRID[k]),
        precision=float(np.mean(p_curves, axis=0)[k]),
        recall=float(np.mean(r_curves, axis=0)[k]),
        ap50=ap50,
        ap50_95=ap50_95,
        images=len(truths),
        truths=counts,
    )
