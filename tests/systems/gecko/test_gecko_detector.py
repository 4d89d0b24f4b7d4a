"""The shipped YOLO detector (weights/gecko_detector.onnx) through the package's own
ONNX path, without the trainer: its size and manifest, held-out frames rendered
anew and measured, both backends' boxes, and a closed-loop trial with it."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from bioavoid.config import config_from_mapping
from bioavoid.perception.detection_metrics import evaluate_detections
from bioavoid.perception.detector import Frame, OnnxDetector
from bioavoid.systems.gecko.dataset import label_boxes, render_sample, scene_seed, split_indices
from bioavoid.systems.gecko.loop import TrialConfig, run_trial, shipped_model
from bioavoid.systems.gecko.props import CLASSES
from bioavoid.systems.gecko.train import EVAL_CONFIDENCE, EVAL_IOU, TrainConfig

pytest.importorskip("onnxruntime")

MODEL = Path(shipped_model())
MANIFEST = MODEL.with_suffix(".json")
#: Held-out images rendered here (of the 200 of the test split).
IMAGES = 40


@pytest.fixture(scope="module")
def held_out():
    """(frames, true boxes) of the first IMAGES test-split images of the model's dataset."""
    recipe = json.loads(MANIFEST.read_text())["recipe"]
    test = split_indices(recipe["images"], recipe["dataset_seed"])["test"][:IMAGES]
    frames, truths = [], []
    for k in test:
        rgb, labels = render_sample(scene_seed(k, recipe["dataset_seed"]))
        frames.append(Frame(rgb))
        truths.append(label_boxes(labels))
    return frames, truths


def test_the_shipped_model_and_its_manifest():
    assert MODEL.stat().st_size <= 20 * 2**20
    m = json.loads(MANIFEST.read_text())
    assert m["bytes"] == MODEL.stat().st_size
    assert m["trainer_licence"] == "AGPL-3.0"
    recipe = config_from_mapping(TrainConfig, m["recipe"])
    assert recipe.export_size == (224, 320)
    assert set(m["test"]["ap50"]) == set(CLASSES)
    assert (MODEL.with_suffix(".md")).read_text().startswith("# `gecko_detector.onnx`")
    det = OnnxDetector(MODEL, CLASSES)
    assert det.backend == "onnxruntime" and det.input_size == (224, 320)


def test_the_onnx_path_detects_on_held_out_frames_rendered_anew(held_out):
    # A floor that a broken path (colour order, letterbox, output layout) falls far
    # below: such a model scores near 0. The gates (mAP@0.5 ≥ 0.95,
    # mAP@0.5:0.95 ≥ 0.75) are measured by `bioavoid run gecko` on all 200 images and
    # reported in results.json, not asserted here.
    frames, truths = held_out
    det = OnnxDetector(MODEL, CLASSES, confidence=EVAL_CONFIDENCE, iou=EVAL_IOU)
    metrics = evaluate_detections([det.detect(f) for f in frames], truths, CLASSES)
    assert metrics.map50 >= 0.7
    assert metrics.map50_95 >= 0.55
    assert 0.2 < metrics.best_f1_conf < 0.95


def test_opencv_and_onnxruntime_find_the_same_boxes(held_out):
    frames, _ = held_out
    ort = OnnxDetector(MODEL, CLASSES, confidence=0.573, backend="onnxruntime")
    cv = OnnxDetector(MODEL, CLASSES, confidence=0.573, backend="opencv", input_size=(224, 320))
    found = 0
    for f in frames[:15]:
        a, b = ort.detect(f), cv.detect(f)
        assert [x.cls for x in a] == [y.cls for y in b]
        for x, y in zip(a, b, strict=True):
            assert (x.x0, x.y0, x.x1, x.y1) == pytest.approx((y.x0, y.y0, y.x1, y.y1), abs=0.5)
            assert x.confidence == pytest.approx(y.confidence, abs=1e-3)
        found += len(a)
    assert found > 0


def test_a_trial_with_the_learned_detector_scores_its_boxes():
    r = run_trial(TrialConfig(seed=2, detector="onnx", t_max_s=12.0))
    d = r["detector"]
    assert r["frames"] == 60 and d["true_positive"] > 0
    assert d["true_positive"] / (d["true_positive"] + d["false_negative"]) > 0.5
    with pytest.raises(ValueError, match="noise"):
        from bioavoid.perception.detector import NoiseModel

        run_trial(TrialConfig(seed=2, detector="onnx", noise=NoiseModel()))
    with pytest.raises(ValueError, match="detector"):
        run_trial(TrialConfig(seed=2, detector="yolo"))
