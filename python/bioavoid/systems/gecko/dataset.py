"""A detection dataset of seed 004's obstacle classes, rendered from the gecko's
head-camera height, in YOLO format (seed 004 §3.2: 1000 frames, 8 classes, about 2.2
labels a frame, split 80/10/10).

Each image is its own seeded scene: a lab floor and walls (half the scenes a room,
half a corridor 1.2–2.4 m wide like the obstacle course's, seen from anywhere across
it and turned by up to 45°), 1–4 props (:mod:`bioavoid.systems.gecko.props`) whose
classes are drawn with the shares of the paper's Table 2, at 0.3–1.6 m and within
±35° of the view, a camera at the head's height (42 mm ± 5 mm) pitched by ±10° (the
gait's sway and the mount), and seeded lighting. Labels come from MuJoCo's segmentation render
(:class:`~bioavoid.perception.detector.GroundTruthDetector`): ``class xc yc w h``,
normalised, one line a visible prop.

:func:`export` writes ``images/{train,val,test}/*.png``, ``labels/{...}/*.txt`` and
``data.yaml`` (the dataset file YOLO trainers read), and returns the counts.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from bioavoid.perception.detector import Box, Frame, GroundTruthDetector, labels_from_bodies
from bioavoid.sim.arena import WORLD_CONAFFINITY, WORLD_CONTYPE, add_material
from bioavoid.sim.base import new_renderer
from bioavoid.systems.gecko.props import CLASS_SHARES, CLASSES, Prop, add_prop

__all__ = [
    "IMAGE_SIZE",
    "SPLITS",
    "export",
    "label_boxes",
    "render_sample",
    "scene_seed",
    "split_indices",
]

#: Rendered images (height, width): the head camera's own frames
#: (:data:`bioavoid.systems.gecko.loop.CAMERA_SIZE`), so that a prop at a given
#: distance spans as many pixels here as in the loop. The paper's frames are square
#: (1080 × 1080); a detector letterboxes either.
IMAGE_SIZE = (200, 320)
#: Train, validation and test shares (seed 004 §3.2).
SPLITS = (("train", 0.8), ("val", 0.1), ("test", 0.1))
#: The head camera's height over the floor (m) and vertical field of view (deg).
CAMERA_HEIGHT_M = 0.042
CAMERA_FOVY_DEG = 58.0


def _scene(seed: int) -> tuple[mujoco.MjSpec, list[Prop]]:
    rng = np.random.default_rng([seed, 2231])
    spec = mujoco.MjSpec()
    spec.compiler.degree = False
    spec.visual.quality.shadowsize = 0
    spec.visual.quality.offsamples = 0
    # The near clip plane is a share of the scene's extent: kept below the camera's
    # 42 mm, so that the floor in front of it is drawn.
    spec.visual.map.znear = 0.002
    world = spec.worldbody
    floor = world.add_geom()
    floor.name = "floor"
    floor.type = mujoco.mjtGeom.mjGEOM_PLANE
    floor.size = [6.0, 6.0, 0.1]
    floor.material = add_material(spec, "floor_mat", rng, str(rng.choice(["photo", "flat"])),
                                  palette="floor")  # fmt: skip
    floor.contype, floor.conaffinity = WORLD_CONTYPE, WORLD_CONAFFINITY
    walls = add_material(spec, "wall_mat", rng, "photo", palette="wall")
    far = float(rng.uniform(2.0, 4.0))
    # Half the scenes are a room (side walls as far as the back wall, the camera
    # along the room), half a corridor like the obstacle course: side walls
    # 0.6–1.2 m from its axis, the camera anywhere across it, turned by up to 45°.
    corridor = bool(rng.random() < 0.5)
    side = float(rng.uniform(0.6, 1.2)) if corridor else far
    cam_y = float(rng.uniform(-side + 0.15, side - 0.15)) if corridor else 0.0
    cam_yaw = math.radians(float(rng.uniform(-45.0, 45.0))) if corridor else 0.0
    for name, pos, size in (("wall_back", (far, 0.0, 0.6), (0.02, 4.0, 0.6)),
                            ("wall_left", (0.0, side, 0.6), (4.0, 0.02, 0.6)),
                            ("wall_right", (0.0, -side, 0.6), (4.0, 0.02, 0.6))):  # fmt: skip
        g = world.add_geom()
        g.name = name
        g.type = mujoco.mjtGeom.mjGEOM_BOX
        g.pos, g.size, g.material = list(pos), list(size), walls
    lamp = world.add_light()
    lamp.type = mujoco.mjtLightType.mjLIGHT_DIRECTIONAL
    lamp.dir = [float(rng.uniform(-0.7, 0.7)), float(rng.uniform(-0.7, 0.7)), -1.0]
    lamp.diffuse = [float(rng.uniform(0.4, 0.95))] * 3
    lamp.ambient = [float(rng.uniform(0.1, 0.45))] * 3
    lamp.castshadow = False
    cam = world.add_camera()
    cam.name = "cam"
    pitch = math.radians(float(rng.uniform(-10.0, 10.0)))
    height = CAMERA_HEIGHT_M + float(rng.uniform(-0.005, 0.005))
    cam.pos = [0.0, cam_y, height]
    # Looking along (cos yaw, sin yaw, 0), pitched: MuJoCo cameras look along their
    # −z, +y up; x (the image's right) is the heading turned by −90°.
    cy, sy = math.cos(cam_yaw), math.sin(cam_yaw)
    cam.alt.type = mujoco.mjtOrientation.mjORIENTATION_XYAXES
    sp, cp = math.sin(pitch), math.cos(pitch)
    cam.alt.xyaxes = [sy, -cy, 0.0, sp * cy, sp * sy, cp]
    cam.fovy = CAMERA_FOVY_DEG
    shares = np.array([CLASS_SHARES[c] for c in CLASSES])
    props: list[Prop] = []
    for k in range(int(rng.choice([1, 2, 3, 4], p=[0.2, 0.4, 0.25, 0.15]))):
        cls = str(rng.choice(CLASSES, p=shares / shares.sum()))
        yaw = float(rng.uniform(0, 2 * math.pi))
        for _ in range(20):  # a place clear of the others and inside the walls
            dist = float(rng.uniform(0.3, 1.6))
            bearing = cam_yaw + math.radians(float(rng.uniform(-35.0, 35.0)))
            x, y = dist * math.cos(bearing), cam_y + dist * math.sin(bearing)
            if all(math.hypot(x - p.x, y - p.y) > p.radius + 0.3 for p in props) and (
                abs(y) < side - 0.25 and x < far - 0.25
            ):
                break
        else:
            continue
        props.append(add_prop(spec, cls, k, x, y, yaw, rng))
    return spec, props


def render_sample(seed: int) -> tuple[np.ndarray, list[tuple[int, float, float, float, float]]]:
    """Image ``seed``: its RGB frame (H, W, 3) and YOLO labels (class id, xc, yc, w,
    h; normalised) of the props it shows."""
    spec, props = _scene(seed)
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    renderer = new_renderer(model, *IMAGE_SIZE)
    try:
        renderer.update_scene(data, "cam")
        rgb = renderer.render().copy()
        renderer.enable_segmentation_rendering()
        renderer.update_scene(data, "cam")
        seg = renderer.render().copy()
    finally:
        renderer.close()
    labels = labels_from_bodies(model, [(p.body, p.cls) for p in props])
    boxes = GroundTruthDetector(labels, min_pixels=20).detect(Frame(None, segmentation=seg))
    h, w = IMAGE_SIZE
    out = [(CLASSES.index(b.cls), (b.x0 + b.x1) / 2 / w, (b.y0 + b.y1) / 2 / h,
            (b.x1 - b.x0) / w, (b.y1 - b.y0) / h) for b in boxes]  # fmt: skip
    return rgb, out


def label_boxes(
    labels: list[tuple[int, float, float, float, float]], size: tuple[int, int] = IMAGE_SIZE
) -> list[Box]:
    """YOLO labels (class id, xc, yc, w, h; normalised) of an image of ``size``
    (height, width) as pixel :class:`~bioavoid.perception.detector.Box` es of
    confidence 1."""
    h, w = size
    return [Box(CLASSES[c], 1.0, (xc - bw / 2) * w, (yc - bh / 2) * h, (xc + bw / 2) * w,
                (yc + bh / 2) * h) for c, xc, yc, bw, bh in labels]  # fmt: skip


def split_indices(images: int, seed: int = 0) -> dict[str, list[int]]:
    """The image numbers k of each split of an ``images``-image dataset of ``seed``
    (:func:`export`): a seeded shuffle cut 80/10/10, the test split taking the
    rounding's rest."""
    if isinstance(images, bool) or not isinstance(images, int) or images < 1:
        raise ValueError(f"images: expected an integer >= 1, got {images!r}")
    order = np.random.default_rng([seed, 7]).permutation(images)
    n_train = round(SPLITS[0][1] * images)
    n_val = round(SPLITS[1][1] * images)
    cuts = {"train": order[:n_train], "val": order[n_train : n_train + n_val],
            "test": order[n_train + n_val :]}  # fmt: skip
    return {name: sorted(int(k) for k in ks) for name, ks in cuts.items()}


def scene_seed(k: int, seed: int = 0) -> int:
    """The scene of image ``k`` of dataset ``seed`` (:func:`render_sample`'s argument)."""
    return seed * 1_000_000 + k


def export(out: str | Path, images: int, *, seed: int = 0, progress: bool = True) -> dict[str, Any]:
    """Write ``images`` rendered images with their YOLO labels into ``out`` (module
    docstring); image k is scene ``seed·10⁶ + k``. Returns the counts per split and
    class."""
    import cv2
    from tqdm import tqdm

    if isinstance(images, bool) or not isinstance(images, int) or images < 1:
        raise ValueError(f"images: expected an integer >= 1, got {images!r}")
    root = Path(out)
    split_of = {k: name for name, ks in split_indices(images, seed).items() for k in ks}
    for name, _ in SPLITS:
        (root / "images" / name).mkdir(parents=True, exist_ok=True)
        (root / "labels" / name).mkdir(parents=True, exist_ok=True)
    counts: dict[str, Any] = {name: {"images": 0, "labels": 0} for name, _ in SPLITS}
    per_class = dict.fromkeys(CLASSES, 0)
    for k in tqdm(range(images), desc="dataset", unit="image", disable=not progress):
        rgb, labels = render_sample(scene_seed(k, seed))
        split = split_of[k]
        stem = f"gecko_{seed:03d}_{k:06d}"
        cv2.imwrite(
            str(root / "images" / split / f"{stem}.png"), cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR)
        )
        with open(root / "labels" / split / f"{stem}.txt", "w") as fh:
            for c, xc, yc, bw, bh in labels:
                fh.write(f"{c} {xc:.6f} {yc:.6f} {bw:.6f} {bh:.6f}\n")
                per_class[CLASSES[c]] += 1
        counts[split]["images"] += 1
        counts[split]["labels"] += len(labels)
    with open(root / "data.yaml", "w") as fh:
        fh.write(f"path: {root.resolve()}\ntrain: images/train\nval: images/val\n"
                 f"test: images/test\nnc: {len(CLASSES)}\nnames: {list(CLASSES)}\n")  # fmt: skip
    return {"splits": counts, "classes": per_class, "images": images}
