"""Obstacle detectors: frames in, boxes (class, confidence, pixel box) out.

A :class:`Frame` holds what a camera gives: the RGB image and, where the camera has
them, a depth image (m) and MuJoCo's segmentation (object id and type per pixel). A
detector's ``detect(frame)`` returns :class:`Box` es, best first.

- :class:`GroundTruthDetector` reads the boxes off the segmentation: the pixel
  extent of each labelled body's visible geoms (spec 004 §7.1 path A), dropping
  instances under ``min_pixels`` pixels. An object cut by the image border keeps the
  box of its visible part, as YOLO and COCO labels do (the loop must avoid it all
  the same). An optional :class:`NoiseModel` misses true boxes, adds false ones and
  jitters corners, calibrated to a detector's recall and precision.

- :class:`OnnxDetector` runs any YOLO-format ONNX model (the YOLOv5 output layout
  (1, N, 5 + classes) or the YOLOv8 one (1, 4 + classes, N)): the frame letterboxed
  to the model's input, one forward pass on one thread (onnxruntime, or OpenCV's
  dnn module), confidences, class-aware NMS, boxes mapped back to the frame.

:func:`box_distance` is the near (10th-percentile) depth over the central half of a
box: the obstacle's distance ρ of seed 004 eqs. (8)–(11).
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol

import numpy as np
import numpy.typing as npt

if TYPE_CHECKING:
    import mujoco

__all__ = [
    "Box",
    "Detector",
    "Frame",
    "GroundTruthDetector",
    "NoiseModel",
    "OnnxDetector",
    "letterbox",
    "nms",
    "box_distance",
    "labels_from_bodies",
]

#: MuJoCo's object type of a geom in a segmentation render (``mjtObj.mjOBJ_GEOM``).
_OBJ_GEOM = 5


@dataclass(frozen=True)
class Box:
    """A detection: ``cls`` (class name), ``confidence`` in [0, 1] and the pixel box
    ``x0, y0, x1, y1`` (x0 ≤ x1, y0 ≤ y1; x right, y down; pixel edges, so a one-pixel
    box is 1 wide)."""

    cls: str
    confidence: float
    x0: float
    y0: float
    x1: float
    y1: float

    def __post_init__(self) -> None:
        if not (0.0 <= self.confidence <= 1.0):
            raise ValueError(f"confidence: must be in [0, 1], got {self.confidence}")
        coords = (self.x0, self.y0, self.x1, self.y1)
        if not all(math.isfinite(c) for c in coords):
            raise ValueError(f"box: corners must be finite, got {coords}")
        if self.x1 < self.x0 or self.y1 < self.y0:
            raise ValueError(f"box: expected x0 ≤ x1 and y0 ≤ y1, got {coords}")

    @property
    def centre(self) -> tuple[float, float]:
        return (self.x0 + self.x1) / 2, (self.y0 + self.y1) / 2

    @property
    def area(self) -> float:
        return (self.x1 - self.x0) * (self.y1 - self.y0)


@dataclass(frozen=True)
class Frame:
    """One camera frame: ``rgb`` (H, W, 3) uint8, ``depth`` (H, W) metres or None,
    ``segmentation`` (H, W, 2) int32 (MuJoCo's object id, object type) or None."""

    rgb: npt.NDArray[np.uint8] | None
    depth: npt.NDArray[np.float32] | None = None
    segmentation: npt.NDArray[np.int32] | None = None

    def __post_init__(self) -> None:
        shapes = []
        if self.rgb is not None:
            a = np.asarray(self.rgb)
            if a.ndim != 3 or a.shape[2] != 3 or a.dtype != np.uint8:
                raise ValueError(f"rgb: expected (H, W, 3) uint8, got {a.shape} {a.dtype}")
            shapes.append(a.shape[:2])
        if self.depth is not None:
            a = np.asarray(self.depth)
            if a.ndim != 2 or not np.issubdtype(a.dtype, np.floating):
                raise ValueError(f"depth: expected (H, W) floats, got {a.shape} {a.dtype}")
            if np.isnan(a).any():
                raise ValueError("depth: contains NaN")
            shapes.append(a.shape)
        if self.segmentation is not None:
            a = np.asarray(self.segmentation)
            if a.ndim != 3 or a.shape[2] != 2 or not np.issubdtype(a.dtype, np.integer):
                raise ValueError(
                    f"segmentation: expected (H, W, 2) integers, got {a.shape} {a.dtype}"
                )
            shapes.append(a.shape[:2])
        if not shapes:
            raise ValueError("frame: needs rgb, depth or segmentation")
        if len(set(shapes)) > 1:
            raise ValueError(f"frame: rgb, depth and segmentation sizes differ: {shapes}")

    @property
    def size(self) -> tuple[int, int]:
        """(H, W)."""
        for a in (self.rgb, self.depth, self.segmentation):
            if a is not None:
                return int(a.shape[0]), int(a.shape[1])
        raise AssertionError("unreachable: __post_init__ requires one image")


class Detector(Protocol):
    """Anything with ``detect(frame) -> list[Box]``."""

    def detect(self, frame: Frame) -> list[Box]: ...


@dataclass(frozen=True)
class NoiseModel:
    """A detector's errors around the ground truth: each true box is kept with
    probability ``recall``; false boxes (a random class, size and place) are added so
    that on average a share ``precision`` of the boxes returned is true; corners move
    by a normal jitter of ``jitter`` times the box's size (spec 004 §7.1: recall
    0.95–0.98, precision 0.915–0.947 at the paper's operating point, jitter 2 %)."""

    recall: float = 0.96
    precision: float = 0.93
    jitter: float = 0.02

    def __post_init__(self) -> None:
        for name in ("recall", "precision"):
            v = getattr(self, name)
            if not (0.0 < v <= 1.0):
                raise ValueError(f"{name}: must be in (0, 1], got {v}")
        if not (0.0 <= self.jitter < 0.5):
            raise ValueError(f"jitter: must be in [0, 0.5), got {self.jitter}")


class GroundTruthDetector:
    """Boxes from MuJoCo's segmentation (module docstring).

    ``labels`` maps a geom id to its object's class and instance key (e.g. the prop's
    body name): geoms sharing an instance make one box. Confidence is 1 for a true
    box; with ``noise``, true boxes carry confidences drawn above ``threshold`` and
    false ones below and above it, and everything random comes from ``seed``.
    """

    def __init__(
        self,
        labels: Mapping[int, tuple[str, str]],
        *,
        min_pixels: int = 20,
        noise: NoiseModel | None = None,
        threshold: float = 0.573,
        seed: int = 0,
    ) -> None:
        if min_pixels < 1:
            raise ValueError(f"min_pixels: must be >= 1, got {min_pixels}")
        self._labels = dict(labels)
        self._classes = sorted({c for c, _ in self._labels.values()})
        self.min_pixels = int(min_pixels)
        self.noise = noise
        self.threshold = float(threshold)
        self._rng = np.random.default_rng(seed)
        size = max(self._labels, default=-1) + 2
        self._instance = np.full(size, -1, dtype=np.int64)  # geom id + 1 → instance
        keys = sorted({k for _, k in self._labels.values()})
        self._keys = keys
        self._key_class = {k: c for c, k in self._labels.values()}
        for g, (_, k) in self._labels.items():
            self._instance[g + 1] = keys.index(k)

    def true_boxes(self, frame: Frame) -> list[Box]:
        """The noiseless boxes of ``frame`` (largest first)."""
        if frame.segmentation is None:
            raise ValueError("frame: the ground-truth detector needs a segmentation image")
        seg = np.asarray(frame.segmentation)
        h, w = seg.shape[:2]
        ids = np.where(seg[..., 1] == _OBJ_GEOM, seg[..., 0], -1)
        ids = np.where((ids >= 0) & (ids + 1 < len(self._instance)), ids, -1)
        inst = self._instance[ids + 1]
        boxes = []
        for k in np.unique(inst[inst >= 0]):
            ys, xs = np.nonzero(inst == k)
            if len(xs) < self.min_pixels:
                continue
            x0, x1, y0, y1 = int(xs.min()), int(xs.max()) + 1, int(ys.min()), int(ys.max()) + 1
            key = self._keys[int(k)]
            boxes.append(Box(self._key_class[key], 1.0, float(x0), float(y0), float(x1),
                             float(y1)))  # fmt: skip
        boxes.sort(key=lambda b: -b.area)
        return boxes

    @staticmethod
    def _clipped_share(mask: npt.NDArray[np.bool_], x0: int, x1: int, y0: int, y1: int) -> float:
        """Share of the instance's visible outline on the image border: its pixels in
        the border rows and columns against its box's perimeter."""
        h, w = mask.shape
        on_border = 0
        if x0 == 0:
            on_border += int(mask[:, 0].sum())
        if x1 == w:
            on_border += int(mask[:, -1].sum())
        if y0 == 0:
            on_border += int(mask[0, :].sum())
        if y1 == h:
            on_border += int(mask[-1, :].sum())
        perimeter = 2 * ((x1 - x0) + (y1 - y0))
        return 2 * on_border / perimeter

    def detect(self, frame: Frame) -> list[Box]:
        """The boxes of ``frame``, through the noise model if there is one."""
        boxes = self.true_boxes(frame)
        if self.noise is None:
            return boxes
        n, rng = self.noise, self._rng
        h, w = frame.size
        out = []
        for b in boxes:
            if rng.random() >= n.recall:
                continue
            bw, bh = b.x1 - b.x0, b.y1 - b.y0
            x0, x1 = sorted(
                float(np.clip(v, 0, w))
                for v in (b.x0 + rng.normal(0, n.jitter * bw), b.x1 + rng.normal(0, n.jitter * bw))
            )
            y0, y1 = sorted(
                float(np.clip(v, 0, h))
                for v in (b.y0 + rng.normal(0, n.jitter * bh), b.y1 + rng.normal(0, n.jitter * bh))
            )
            conf = float(rng.uniform(self.threshold, 1.0))
            out.append(Box(b.cls, conf, x0, y0, x1, y1))
        # False positives: Poisson with mean kept·(1 − P)/P, so that P of the boxes are
        # true on average (a frame with no true box gets none: the paper's precision is
        # per box).
        mean_false = len(out) * (1.0 - n.precision) / n.precision
        for _ in range(int(rng.poisson(mean_false))):
            bw, bh = rng.uniform(0.05, 0.3) * w, rng.uniform(0.05, 0.3) * h
            x0, y0 = rng.uniform(0, w - bw), rng.uniform(0, h - bh)
            cls = (
                self._classes[int(rng.integers(len(self._classes)))]
                if self._classes
                else "obstacle"
            )
            out.append(Box(cls, float(rng.uniform(self.threshold, 1.0)), float(x0), float(y0),
                           float(x0 + bw), float(y0 + bh)))  # fmt: skip
        out.sort(key=lambda b: -b.confidence)
        return out


def iou(a: Box, b: Box) -> float:
    """Intersection over union of two boxes (0 when both are empty)."""
    w = max(0.0, min(a.x1, b.x1) - max(a.x0, b.x0))
    h = max(0.0, min(a.y1, b.y1) - max(a.y0, b.y0))
    union = a.area + b.area - w * h
    return w * h / union if union > 0 else 0.0


def match_boxes(
    predicted: Sequence[Box], truth: Sequence[Box], *, threshold: float = 0.5
) -> tuple[int, int, int]:
    """(true positives, false positives, false negatives) of ``predicted`` against
    ``truth``: each prediction, best confidence first, takes the unmatched true box of
    its class it overlaps most, if by IoU ≥ ``threshold`` (the mAP@0.5 rule)."""
    free = list(truth)
    tp = fp = 0
    for p in sorted(predicted, key=lambda b: -b.confidence):
        best, best_iou = None, threshold
        for t in free:
            v = iou(p, t)
            if t.cls == p.cls and v >= best_iou:
                best, best_iou = t, v
        if best is None:
            fp += 1
        else:
            tp += 1
            free.remove(best)
    return tp, fp, len(free)


def box_distance(
    box: Box, depth: npt.NDArray[np.floating], *, central: float = 0.5, percentile: float = 10.0
) -> float:
    """The obstacle's distance (m): the ``percentile`` of the depth over the central
    ``central`` share (per axis) of ``box``; ``inf`` if that region is empty. Spec
    004 §7.2 proposes the median; a low percentile is used because the box of an
    open object (a chair, a guardrail) is mostly the room seen through it."""
    d = np.asarray(depth)
    if d.ndim != 2:
        raise ValueError(f"depth: expected (H, W), got shape {d.shape}")
    if not (0.0 < central <= 1.0):
        raise ValueError(f"central: must be in (0, 1], got {central}")
    if not (0.0 <= percentile <= 100.0):
        raise ValueError(f"percentile: must be in [0, 100], got {percentile}")
    cx, cy = box.centre
    hw, hh = central * (box.x1 - box.x0) / 2, central * (box.y1 - box.y0) / 2
    x0, x1 = max(0, int(math.floor(cx - hw))), min(d.shape[1], int(math.ceil(cx + hw)))
    y0, y1 = max(0, int(math.floor(cy - hh))), min(d.shape[0], int(math.ceil(cy + hh)))
    region = d[y0:y1, x0:x1]
    return float(np.percentile(region, percentile)) if region.size else math.inf


def labels_from_bodies(
    model: mujoco.MjModel, bodies: Sequence[tuple[str, str]]
) -> dict[int, tuple[str, str]]:
    """``GroundTruthDetector`` labels for a MuJoCo ``model``: every geom of each
    named body (and its descendants) as (class, body name); ``bodies`` lists
    (body name, class)."""
    m = model
    out: dict[int, tuple[str, str]] = {}
    for name, cls in bodies:
        root = m.body(name).id
        for g in range(m.ngeom):
            b = int(m.geom_bodyid[g])
            while b > 0 and b != root:
                b = int(m.body_parentid[b])
            if b == root:
                out[g] = (cls, name)
    return out


# -- YOLO-format ONNX models ---------------------------------------------------------

#: The grey YOLO letterboxes pad with (114 of 255).
LETTERBOX_PAD = 114


def letterbox(
    rgb: npt.NDArray[np.uint8], size: tuple[int, int]
) -> tuple[npt.NDArray[np.float32], float, tuple[float, float]]:
    """``rgb`` (H, W, 3) scaled to fit ``size`` (height, width) with its aspect kept and
    padded evenly with grey: the (1, 3, h, w) float32 input in [0, 1], the scale and the
    (x, y) padding, so that a model's pixel p maps back to (p − pad) / scale."""
    import cv2

    h, w = rgb.shape[:2]
    th, tw = size
    scale = min(th / h, tw / w)
    nh, nw = max(1, round(h * scale)), max(1, round(w * scale))
    resized = cv2.resize(rgb, (nw, nh), interpolation=cv2.INTER_LINEAR)
    canvas = np.full((th, tw, 3), LETTERBOX_PAD, dtype=np.uint8)
    py, px = (th - nh) // 2, (tw - nw) // 2
    canvas[py : py + nh, px : px + nw] = resized
    tensor = canvas.transpose(2, 0, 1)[None].astype(np.float32) / 255.0
    return tensor, scale, (float(px), float(py))


def nms(boxes: npt.NDArray[np.float64], scores: npt.NDArray[np.float64], iou: float) -> list[int]:
    """Greedy non-maximum suppression: indices of ``boxes`` (n, 4: x0, y0, x1, y1) kept,
    best score first, dropping any box overlapping a kept one by IoU > ``iou``."""
    order = np.argsort(-scores, kind="stable")
    area = (boxes[:, 2] - boxes[:, 0]) * (boxes[:, 3] - boxes[:, 1])
    keep: list[int] = []
    while order.size:
        i = int(order[0])
        keep.append(i)
        rest = order[1:]
        xx0 = np.maximum(boxes[i, 0], boxes[rest, 0])
        yy0 = np.maximum(boxes[i, 1], boxes[rest, 1])
        xx1 = np.minimum(boxes[i, 2], boxes[rest, 2])
        yy1 = np.minimum(boxes[i, 3], boxes[rest, 3])
        inter = np.maximum(xx1 - xx0, 0.0) * np.maximum(yy1 - yy0, 0.0)
        union = area[i] + area[rest] - inter
        overlap = np.divide(inter, union, out=np.zeros_like(inter), where=union > 0)
        order = rest[overlap <= iou]
    return keep


class OnnxDetector:
    """A YOLO-format ONNX model as a :class:`Detector` (module docstring).

    ``path``: the .onnx file; ``classes``: its class names in id order;
    ``input_size`` (height, width): the model's input, read from the model by
    onnxruntime when its shape is static (OpenCV's backend needs it given);
    ``confidence`` and ``iou``: the NMS thresholds (YOLOv5's defaults 0.25 and 0.45);
    ``backend``: "onnxruntime", "opencv" or "auto" (onnxruntime if installed).
    Inference runs on one thread. A missing file raises FileNotFoundError; a file that
    is no ONNX model, or whose output does not fit ``classes``, ValueError naming ``model``.
    """

    def __init__(
        self,
        path: str | os.PathLike[str],
        classes: Sequence[str],
        *,
        input_size: tuple[int, int] | None = None,
        confidence: float = 0.25,
        iou: float = 0.45,
        backend: str = "auto",
    ) -> None:
        from pathlib import Path

        self.path = Path(path)
        if not self.path.is_file():
            raise FileNotFoundError(f"model: no such file {self.path}")
        if not classes:
            raise ValueError("classes: expected at least one class name")
        if not (0.0 <= confidence <= 1.0) or not (0.0 <= iou <= 1.0):
            raise ValueError(f"confidence, iou: must be in [0, 1], got {confidence}, {iou}")
        if backend not in ("auto", "onnxruntime", "opencv"):
            raise ValueError(f"backend: expected auto, onnxruntime or opencv, got {backend!r}")
        self.classes = tuple(classes)
        self.confidence, self.iou = float(confidence), float(iou)
        if backend == "auto":
            try:
                import onnxruntime  # noqa: F401

                backend = "onnxruntime"
            except ImportError:
                backend = "opencv"
        self.backend = backend
        shape: Sequence[object]
        if backend == "onnxruntime":
            import onnxruntime as ort

            options = ort.SessionOptions()
            options.intra_op_num_threads = 1
            options.inter_op_num_threads = 1
            # A spinning thread would take the core the simulation runs on.
            options.add_session_config_entry("session.intra_op.allow_spinning", "0")
            try:
                self._runtime = ort.InferenceSession(
                    str(self.path), options, providers=["CPUExecutionProvider"]
                )
            except Exception as exc:  # onnxruntime raises its own exception types
                raise ValueError(f"model: {self.path} is not a usable ONNX model ({exc})") from exc
            inp = self._runtime.get_inputs()[0]
            self._input_name, shape = inp.name, inp.shape
        else:
            import cv2

            try:
                self._net = cv2.dnn.readNetFromONNX(str(self.path))
            except cv2.error as exc:
                raise ValueError(f"model: {self.path} is not a usable ONNX model ({exc})") from exc
            self._net.setPreferableBackend(cv2.dnn.DNN_BACKEND_OPENCV)
            cv2.setNumThreads(1)
            shape = [None, 3, None, None]
        static = [d if isinstance(d, int) else None for d in shape[2:4]]
        if input_size is None:
            if None in static:
                raise ValueError("input_size: the model's input is dynamic; give (height, width)")
            input_size = (int(static[0]), int(static[1]))  # type: ignore[arg-type]
        self.input_size = (int(input_size[0]), int(input_size[1]))

    def _forward(self, tensor: npt.NDArray[np.float32]) -> npt.NDArray[np.float32]:
        if self.backend == "onnxruntime":
            out = self._runtime.run(None, {self._input_name: tensor})[0]
        else:
            self._net.setInput(tensor)
            out = self._net.forward()
        return np.asarray(out, dtype=np.float32)

    def _decode(self, out: npt.NDArray[np.float32]) -> tuple[npt.NDArray[np.float64], ...]:
        """(boxes (n, 4) x0 y0 x1 y1 in model pixels, scores, class ids) of the output."""
        nc = len(self.classes)
        pred = out[0] if out.ndim == 3 else out
        if pred.ndim != 2:
            raise ValueError(
                f"model: expected a (1, N, 5 + C) or (1, 4 + C, N) output, got {out.shape}"
            )
        if pred.shape[1] == 5 + nc:  # YOLOv5: cx, cy, w, h, objectness, class scores
            xywh, scores_all = pred[:, :4], pred[:, 5:] * pred[:, 4:5]
        elif pred.shape[0] == 4 + nc:  # YOLOv8: (4 + C, N), no objectness
            pred = pred.T
            xywh, scores_all = pred[:, :4], pred[:, 4:]
        elif pred.shape[1] == 4 + nc:
            xywh, scores_all = pred[:, :4], pred[:, 4:]
        else:
            raise ValueError(
                f"model: its output {out.shape} fits neither YOLO layout for {nc} classes"
            )
        cls = scores_all.argmax(axis=1)
        score = scores_all[np.arange(len(cls)), cls].astype(np.float64)
        cx, cy, w, h = (xywh[:, k].astype(np.float64) for k in range(4))
        boxes = np.stack([cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2], axis=1)
        return boxes, score, cls

    def detect(self, frame: Frame) -> list[Box]:
        """Boxes of ``frame``'s RGB image above ``confidence``, after NMS."""
        if frame.rgb is None:
            raise ValueError("frame: the ONNX detector needs an RGB image")
        tensor, scale, (px, py) = letterbox(np.asarray(frame.rgb), self.input_size)
        boxes, score, cls = self._decode(self._forward(tensor))
        keep = score >= self.confidence
        boxes, score, cls = boxes[keep], score[keep], cls[keep]
        h, w = frame.size
        out: list[Box] = []
        # Class-aware NMS: offset each class's boxes so that classes never overlap.
        offset = cls[:, None] * (max(self.input_size) + 1.0)
        for i in nms(boxes + offset, score, self.iou):
            x0, y0, x1, y1 = boxes[i]
            x0, x1 = (float(np.clip((v - px) / scale, 0, w)) for v in (x0, x1))
            y0, y1 = (float(np.clip((v - py) / scale, 0, h)) for v in (y0, y1))
            out.append(Box(self.classes[int(cls[i])], float(min(score[i], 1.0)), x0, y0,
                           max(x0, x1), max(y0, y1)))  # fmt: skip
        return out
