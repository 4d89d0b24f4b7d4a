"""bioavoid.perception.detection_metrics: the 101-point AP against a plain reference
on random curves, and mAP@0.5, mAP@0.5:0.95 and the best-F1 confidence on detections
built to have known values."""

from __future__ import annotations

import numpy as np
import pytest
from bioavoid.perception.detection_metrics import (
    IOU_THRESHOLDS,
    average_precision,
    evaluate_detections,
)
from bioavoid.perception.detector import Box

CLASSES = ("chair", "door")


def reference_ap(recall: np.ndarray, precision: np.ndarray) -> float:
    """COCO's 101-point AP written out: at each recall level r, the best precision of
    any point whose recall reaches r (0 when none does)."""
    total = 0.0
    for r in np.linspace(0, 1, 101):
        reached = [p for rr, p in zip(recall, precision, strict=True) if rr >= r]
        total += max(reached) if reached else 0.0
    return total / 101


@pytest.mark.parametrize("seed", range(6))
def test_average_precision_matches_the_reference_on_random_curves(seed):
    rng = np.random.default_rng(seed)
    n_truth = int(rng.integers(1, 30))
    tp = rng.random(int(rng.integers(1, 60))) < rng.uniform(0.2, 0.9)
    ctp = np.cumsum(tp)
    recall = np.minimum(ctp / n_truth, 1.0)
    precision = ctp / np.arange(1, len(tp) + 1)
    assert average_precision(recall, precision) == pytest.approx(
        reference_ap(recall, precision), abs=1e-12
    )


def test_average_precision_structured_cases():
    assert average_precision(np.array([1.0]), np.array([1.0])) == 1.0
    assert average_precision(np.array([]), np.array([])) == 0.0
    # Half the truths found, all correct: 51 of the 101 levels (0 … 0.5).
    assert average_precision(np.array([0.5]), np.array([1.0])) == pytest.approx(51 / 101)
    with pytest.raises(ValueError, match="recall"):
        average_precision(np.array([0.5, 0.2]), np.array([1.0, 1.0]))
    with pytest.raises(ValueError, match="recall, precision"):
        average_precision(np.array([0.5]), np.array([1.0, 1.0]))


def box(cls, x0, y0, x1, y1, conf=1.0):
    return Box(cls, conf, x0, y0, x1, y1)


def test_perfect_detections_score_one():
    truths = [
        [box("chair", 10, 10, 50, 60), box("door", 100, 5, 140, 90)],
        [box("chair", 0, 0, 20, 20)],
    ]
    dets = [[box(b.cls, b.x0, b.y0, b.x1, b.y1, 0.9) for b in image] for image in truths]
    m = evaluate_detections(dets, truths, CLASSES)
    assert m.map50 == 1.0 and m.map50_95 == 1.0 and m.best_f1 == 1.0
    assert m.ap50 == {"chair": 1.0, "door": 1.0}
    assert m.truths == {"chair": 2, "door": 1} and m.images == 2
    # Every confidence up to the detections' keeps them all.
    assert 0.0 <= m.best_f1_conf <= 0.9
    assert m.precision == 1.0 and m.recall == 1.0


def test_a_box_of_iou_half_counts_at_the_first_threshold_only():
    truth = box("chair", 0, 0, 100, 100)
    # IoU = 0.52 (overlap 52 × 100 over 100 × 100): a hit at 0.50, a miss from 0.55 on.
    shifted = box("chair", 0, 0, 52, 100, 0.8)
    m = evaluate_detections([[shifted]], [[truth]], ("chair",))
    assert m.map50 == 1.0
    assert m.map50_95 == pytest.approx(1 / len(IOU_THRESHOLDS))


def test_a_confident_false_positive_halves_the_precision():
    truths = [[box("chair", 0, 0, 10, 10)], [box("chair", 0, 0, 10, 10)]]
    # Image 0: a wrong box above the right one; image 1: a miss, then the hit.
    dets = [
        [box("chair", 50, 50, 60, 60, 0.9), box("chair", 0, 0, 10, 10, 0.8)],
        [box("chair", 0, 0, 10, 10, 0.3)],
    ]
    m = evaluate_detections(dets, truths, ("chair",))
    # Points (recall, precision): (0, 0), (0.5, 0.5), (1, 2/3): the envelope is 2/3.
    assert m.ap50["chair"] == pytest.approx(2 / 3)
    # Confidences above 0.3 keep 1 of 2 boxes right, and miss a truth: F1 = 0.5;
    # down to 0.3, P = 2/3, R = 1: F1 = 0.8.
    assert m.best_f1 == pytest.approx(0.8)
    assert m.best_f1_conf <= 0.3


def test_duplicates_and_wrong_classes_are_false_positives():
    truths = [[box("chair", 0, 0, 10, 10)]]
    dets = [[box("chair", 0, 0, 10, 10, 0.9), box("chair", 0, 0, 10, 10, 0.8),
             box("door", 0, 0, 10, 10, 0.95)]]  # fmt: skip
    m = evaluate_detections(dets, truths, CLASSES)
    assert m.ap50["chair"] == 1.0  # the duplicate comes after the hit
    assert m.ap50["door"] is None  # no door in the truth: not in the mean
    assert m.map50 == 1.0
    # Above 0.8 the chair is 1/1; the duplicate from 0.8 down costs precision.
    assert 0.8 < m.best_f1_conf <= 0.9


def test_a_best_f1_confidence_separates_true_from_false():
    rng = np.random.default_rng(3)
    truths, dets = [], []
    for _ in range(20):
        x = float(rng.uniform(0, 200))
        truths.append([box("chair", x, 10, x + 30, 50)])
        right = box("chair", x, 10, x + 30, 50, float(rng.uniform(0.6, 0.95)))
        wrong = box("chair", x + 100, 10, x + 130, 50, float(rng.uniform(0.05, 0.4)))
        dets.append([right, wrong])
    m = evaluate_detections(dets, truths, ("chair",))
    assert m.map50 == 1.0 and m.best_f1 == 1.0
    top_false = max(b.confidence for image in dets for b in image[1:])
    low_true = min(image[0].confidence for image in dets)
    assert top_false < m.best_f1_conf <= low_true


def test_bad_input_raises_naming_the_argument():
    t = [[box("chair", 0, 0, 1, 1)]]
    with pytest.raises(ValueError, match="detections, truths"):
        evaluate_detections([], t, CLASSES)
    with pytest.raises(ValueError, match="class 'sofa'"):
        evaluate_detections([[box("sofa", 0, 0, 1, 1)]], t, CLASSES)
    with pytest.raises(TypeError, match="truths"):
        evaluate_detections([[]], [[(0, 0, 1, 1)]], CLASSES)
    with pytest.raises(ValueError, match="truths: no ground-truth"):
        evaluate_detections([[]], [[]], CLASSES)
    with pytest.raises(ValueError, match="classes"):
        evaluate_detections([[]], [[]], ())


def test_to_dict_is_json_ready():
    import json

    t = [[box("chair", 0, 0, 10, 10)]]
    d = evaluate_detections([[box("chair", 0, 0, 10, 10, 0.7)]], t, CLASSES).to_dict()
    assert json.loads(json.dumps(d)) == d
    assert set(d) >= {"map50", "map50_95", "best_f1", "best_f1_conf", "ap50", "ap50_95"}
