"""One trial of seed 004's closed loop on the obstacle course: the head camera at
5 Hz → a detector → (d, ρ) → eqs. (8)–(11) on the Hopf network at 1 ms → the servos
(spec 004 §7.3).

:func:`run_trial` builds the course of ``seed`` and ``layout``
(:mod:`~bioavoid.systems.gecko.course`), starts the gecko at x = 0 heading +x (a
seeded jitter of ±2 cm and ±3°), and runs until the shoulder girdle crosses the goal
line, the trunk tilts past 45° (a fall), or ``t_max_s`` passes. ``mode`` is
``"open"`` (no modulation: the paper's demonstrated capability) or one of
:data:`~bioavoid.systems.gecko.avoidance.MODES`.

The detector is ``"ground_truth"`` (boxes from the segmentation render, through a
:class:`~bioavoid.perception.detector.NoiseModel` if ``noise``) or ``"onnx"`` (a YOLO
ONNX model on the RGB render: ``model``, default the shipped
``weights/gecko_detector.onnx``); either way, ρ comes from the depth render. With a
noise model or the learned detector, the kept boxes are matched to the ground truth
of every frame (IoU ≥ 0.5) for the detector's precision and recall in the trial.
``video`` writes the head camera's frames with the kept boxes drawn on them.

Success: the goal line within ``t_max_s`` without touching an obstacle. Measured
besides: collisions (a new one after 0.5 s without contact), contact samples (every
5 ms) with obstacles and with the walls, the minimum clearance between the robot's
outline and an obstacle's footprint, the time to the goal, the path length, falls,
and the perception's cost per frame.
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass, field
from typing import Any

import mujoco
import numpy as np

from bioavoid.perception.detector import (
    Frame,
    GroundTruthDetector,
    NoiseModel,
    labels_from_bodies,
    match_boxes,
)
from bioavoid.sim.base import new_renderer, render_segmentation_and_depth
from bioavoid.systems.gecko.avoidance import Avoidance, AvoidanceConfig
from bioavoid.systems.gecko.course import GOAL_X_M, WALL_Y_M, build_course
from bioavoid.systems.gecko.drive import FALL_TILT_DEG, GeckoDrive

__all__ = ["CAMERA_HZ", "CAMERA_SIZE", "DETECTORS", "TrialConfig", "run_trial", "shipped_model"]

#: The trial's detectors.
DETECTORS = ("ground_truth", "onnx")

#: The head camera's frames (height, width) and rate (Hz): 16:10 at the model's 58°
#: vertical field of view, 82° horizontal (the D405's depth field is 87° × 58°).
CAMERA_SIZE = (200, 320)
CAMERA_HZ = 5.0
#: A new contact counts as a new collision after this long without any (s).
COLLISION_GAP_S = 0.5
#: Perception frames after a change of turn side before the frequency check.
SETTLE_FRAMES = 5
#: Contacts are read every this many physics steps (5 ms).
CONTACT_EVERY = 5
#: Points of the robot for the clearance (body name, offset in its frame, m).
_OUTLINE = (("gecko", (0.15, 0.0)), ("gecko", (0.0, 0.16)), ("gecko", (0.0, -0.16)),
            ("gecko", (0.21, 0.03)), ("gecko", (0.21, -0.03)), ("pelvis", (-0.03, 0.16)),
            ("pelvis", (-0.03, -0.16)), ("pelvis", (-0.27, 0.0)))  # fmt: skip


@dataclass(frozen=True)
class TrialConfig:
    """A trial: the course (``seed``, ``layout``), the controller (``mode``, its
    ``avoidance`` parameters), the detector (``"ground_truth"``, with ``noise`` or
    not; or ``"onnx"``, the YOLO file ``model``, default :func:`shipped_model`), the
    time limit, whether to keep the time series (``record``), whether the trial ends
    at its first collision (``stop_at_collision``: its outcome is then known; the
    contact counts of such trials stop there), and an MP4 file to write the head
    camera's frames to, boxes drawn (``video``)."""

    seed: int
    layout: str = "single"
    mode: str = "paper"
    detector: str = "ground_truth"
    noise: NoiseModel | None = None
    model: str | None = None
    t_max_s: float = 70.0
    wall_y: float = WALL_Y_M
    avoidance: AvoidanceConfig = field(default_factory=AvoidanceConfig)
    record: bool = False
    stop_at_collision: bool = False
    video: str | None = None


def shipped_model() -> str:
    """The shipped detector, ``bioavoid/systems/gecko/weights/gecko_detector.onnx``."""
    from pathlib import Path

    return str(Path(__file__).with_name("weights") / "gecko_detector.onnx")


#: Box colours of the video, BGR, a class each.
_COLOURS = ((40, 40, 230), (230, 120, 30), (40, 180, 40), (0, 200, 230), (200, 40, 200),
            (230, 230, 40), (120, 60, 200), (30, 130, 255))  # fmt: skip


def _overlay(rgb: np.ndarray, boxes: list[Any], text: str) -> np.ndarray:
    """A BGR copy of ``rgb`` with ``boxes`` (class and confidence) and ``text`` drawn."""
    import cv2

    from bioavoid.systems.gecko.props import CLASSES as classes

    img = np.ascontiguousarray(rgb[:, :, ::-1])
    for b in boxes:
        colour = _COLOURS[classes.index(b.cls) % len(_COLOURS)] if b.cls in classes else (255,) * 3
        cv2.rectangle(img, (round(b.x0), round(b.y0)), (round(b.x1) - 1, round(b.y1) - 1),
                      colour, 1)  # fmt: skip
        cv2.putText(img, f"{b.cls} {b.confidence:.2f}", (round(b.x0) + 2, max(10, round(b.y0) - 3)),
                    cv2.FONT_HERSHEY_SIMPLEX, 0.35, colour, 1, cv2.LINE_AA)  # fmt: skip
    cv2.putText(img, text, (4, img.shape[0] - 6), cv2.FONT_HERSHEY_SIMPLEX, 0.35,
                (255, 255, 255), 1, cv2.LINE_AA)  # fmt: skip
    return img


def _yaw(q: np.ndarray) -> float:
    w, x, y, z = q
    return math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


def _rect_distance(px: float, py: float, prop: Any, cx: float, cy: float) -> float:
    """Distance from (px, py) to the prop's footprint rectangle centred at (cx, cy)."""
    c, s = math.cos(prop.yaw), math.sin(prop.yaw)
    dx, dy = px - cx, py - cy
    lx, ly = abs(c * dx + s * dy) - prop.half_x, abs(-s * dx + c * dy) - prop.half_y
    return math.hypot(max(lx, 0.0), max(ly, 0.0)) + min(max(lx, ly), 0.0)


def _modulation_checks(
    f: list[float], commanded: list[float], measured: list[float], turn: list[str],
    amp: list[tuple[float, float]],
) -> dict[str, Any]:  # fmt: skip
    """Eqs. (8)–(9) as the network ran them, near obstacles (f(ρ) > 0.1): the largest
    relative error of the frequency measured from the LF knee's phase over each frame
    against the one eq. (9) set (frames after ``SETTLE_FRAMES`` frames with the same
    turn side: a changed phase offset pulls the knees' phases for about a second),
    and of spine joint 1's amplitude against eq. (8)'s target once the target has
    held within 1 % for three frames (the network's filter settled)."""
    settle = SETTLE_FRAMES
    freq_err = [abs(measured[k] / commanded[k] - 1.0) for k in range(settle, len(measured))
                if f[k] > 0.1 and len(set(turn[k - settle:k + 2])) == 1]  # fmt: skip
    amp_err = [abs(a / t - 1.0) for k, (a, t) in enumerate(amp) if k >= 3 and f[k] > 0.1
               and all(abs(amp[j][1] / t - 1.0) < 0.01 for j in range(k - 3, k))]  # fmt: skip
    return {
        "frames_near": sum(v > 0.1 for v in f),
        "frequency_median_error": float(np.median(freq_err)) if freq_err else math.nan,
        "frequency_frames": len(freq_err),
        "frequency_max_error": max(freq_err) if freq_err else math.nan,
        "amplitude_frames": len(amp_err),
        "amplitude_max_error": max(amp_err) if amp_err else math.nan,
    }


def run_trial(config: TrialConfig) -> dict[str, Any]:
    """Run one trial (module docstring); its outcome and measurements."""
    if config.mode != "open":
        AvoidanceConfig(**{**asdict(config.avoidance), "mode": config.mode})  # validates
    if config.detector not in DETECTORS:
        raise ValueError(f"detector: expected one of {DETECTORS}, got {config.detector!r}")
    if config.detector == "onnx" and config.noise is not None:
        raise ValueError("noise: applies to the ground-truth detector only")
    if not (config.t_max_s > 0 and math.isfinite(config.t_max_s)):
        raise ValueError(f"t_max_s: must be > 0, got {config.t_max_s}")
    course = build_course(config.seed, config.layout, wall_y=config.wall_y)
    model = course.spec.compile()
    data = mujoco.MjData(model)
    rng = np.random.default_rng([config.seed, 4004])
    drive = GeckoDrive(model, seed=int(rng.integers(2**31)))
    y0, yaw0 = float(rng.uniform(-0.02, 0.02)), math.radians(float(rng.uniform(-3.0, 3.0)))
    data.qpos[1] = y0
    data.qpos[3:7] = [math.cos(yaw0 / 2), 0.0, 0.0, math.sin(yaw0 / 2)]
    drive.pose(data)
    mujoco.mj_forward(model, data)
    # Geoms: the robot's (the root's subtree) and each prop's.
    root = model.body("gecko").id
    robot = np.zeros(model.ngeom, dtype=bool)
    robot[list(labels_from_bodies(model, [("gecko", "robot")]))] = True
    labels = labels_from_bodies(model, [(p.body, p.cls) for p in course.props])
    obstacle = np.zeros(model.ngeom, dtype=bool)
    obstacle[list(labels)] = True
    wall = np.zeros(model.ngeom, dtype=bool)
    wall[[model.geom("wall_left").id, model.geom("wall_right").id]] = True
    mover = None
    if course.layout == "moving":
        mover = int(model.body_mocapid[model.body(course.props[0].body).id])
    outline = [(model.body(b).id, np.array([dx, dy, 0.0])) for b, (dx, dy) in _OUTLINE]
    closed = config.mode != "open"
    truth = GroundTruthDetector(labels)
    detector: Any = GroundTruthDetector(labels, noise=config.noise, seed=config.seed)
    learned = config.detector == "onnx"
    if learned and closed:
        from bioavoid.perception.detector import OnnxDetector
        from bioavoid.systems.gecko.props import CLASSES

        detector = OnnxDetector(config.model or shipped_model(), CLASSES)
    scored = learned or config.noise is not None
    writer = None
    if config.video and closed:
        from bioavoid.evaluation.report import mp4_writer

        writer = mp4_writer(config.video, CAMERA_HZ, CAMERA_SIZE[1], CAMERA_SIZE[0])
    renderer = None
    avoid = None
    if closed:
        renderer = new_renderer(model, *CAMERA_SIZE)
        half_v = math.radians(float(model.cam_fovy[model.camera("head").id])) / 2
        hfov = 2 * math.degrees(math.atan(math.tan(half_v) * CAMERA_SIZE[1] / CAMERA_SIZE[0]))
        avoid = Avoidance(AvoidanceConfig(**{**asdict(config.avoidance), "mode": config.mode}),
                          width=CAMERA_SIZE[1], hfov_deg=hfov, dt_s=1.0 / CAMERA_HZ)  # fmt: skip
    dt = float(model.opt.timestep)
    every = round(1.0 / (CAMERA_HZ * dt))
    steps = round(config.t_max_s / dt)
    collisions, contact_steps, wall_steps, since = 0, 0, 0, math.inf
    clearance = math.inf
    path = 0.0
    prev_xy = data.qpos[:2].copy()
    outcome, t_goal = "timeout", math.nan
    perception_s: list[float] = []
    series: dict[str, list[float]] = {k: [] for k in ("t", "x", "y", "f", "rho", "frequency",
                                                      "spine_amplitude")}  # fmt: skip
    tp = fp = fn = 0
    first_contact: tuple[float, float, float] | None = None
    frames_phase: list[float] = []
    frames_measured: list[float] = []
    frames_f: list[float] = []
    frames_cmd: list[float] = []
    frames_turn: list[str] = []
    frames_amp: list[tuple[float, float]] = []
    for k in range(steps):
        if closed and k % every == 0:
            t0 = time.perf_counter()
            assert renderer is not None and avoid is not None
            rgb = None
            if learned or config.video:
                renderer.update_scene(data, "head")
                rgb = renderer.render().copy()
            seg, depth = render_segmentation_and_depth(renderer, data, "head")
            frame = Frame(rgb, depth, seg)
            boxes = detector.detect(frame)
            d = avoid.update(boxes, depth)
            net = drive.network
            phase = float(net.phases[1])  # the LF knee's oscillator
            if frames_f:
                # The frequency the network ran at over the last frame, against the one
                # eq. (9) set at its start (measured only while no phase offset moved).
                step = (phase - frames_phase[-1]) % (2 * math.pi)
                frames_measured.append(step / (2 * math.pi * every * dt))
            frames_phase.append(phase)
            avoid.apply(d, net, drive)
            frames_f.append(d.f)
            frames_cmd.append(net.frequency)
            frames_turn.append(d.turn or "")
            frames_amp.append((float(net.amplitudes[8]), float(net.target_amplitudes[8])))
            perception_s.append(time.perf_counter() - t0)
            if scored or config.video:
                kept = [b for b in boxes if b.confidence >= avoid.config.threshold]
            if scored:
                hit, miss_fp, miss_fn = match_boxes(kept, truth.true_boxes(frame))
                tp, fp, fn = tp + hit, fp + miss_fp, fn + miss_fn
            if writer is not None:
                side = f", turn {d.turn}" if d.turn else ""
                text = (f"t {data.time:4.1f} s  f(rho) {d.f:.2f}  "
                        f"{net.frequency:.2f} Hz{side}")  # fmt: skip
                writer.write(_overlay(np.asarray(rgb), kept, text))
            if config.record:
                series["f"].append(d.f)
                series["rho"].append(d.rho)
                series["frequency"].append(drive.network.frequency)
                series["spine_amplitude"].append(float(np.degrees(drive.network.amplitudes[8])))
        if config.record and k % every == 0:
            series["t"].append(data.time)
            series["x"].append(float(data.qpos[0]))
            series["y"].append(float(data.qpos[1]))
        if mover is not None:
            data.mocap_pos[mover, 1] += course.mover_velocity * dt
        data.ctrl[:] = drive.step()
        mujoco.mj_step(model, data)
        if k % CONTACT_EVERY == 0:  # contacts every 5 ms, as arrays
            g1, g2 = data.contact.geom1, data.contact.geom2
            touching = bool(np.any((robot[g1] & obstacle[g2]) | (robot[g2] & obstacle[g1])))
            if np.any((robot[g1] & wall[g2]) | (robot[g2] & wall[g1])):
                wall_steps += 1
            if touching:
                if since >= COLLISION_GAP_S:
                    collisions += 1
                    if first_contact is None:
                        first_contact = (float(data.time), float(data.qpos[0]), float(data.qpos[1]))
                    if config.stop_at_collision:
                        outcome = "collision"
                        break
                since = 0.0
                contact_steps += 1
            else:
                since += CONTACT_EVERY * dt
        if k % 20 == 0:
            xy = data.qpos[:2]
            path += float(np.hypot(*(xy - prev_xy)))
            prev_xy = xy.copy()
            for p_i, prop in enumerate(course.props):
                cx, cy = (data.mocap_pos[mover, :2] if mover is not None and p_i == 0
                          else (prop.x, prop.y))  # fmt: skip
                for body, offset in outline:
                    pt = data.xpos[body] + data.xmat[body].reshape(3, 3) @ offset
                    clearance = min(clearance, _rect_distance(pt[0], pt[1], prop, cx, cy))
            if math.degrees(math.acos(min(1.0, float(data.xmat[root, 8])))) > FALL_TILT_DEG:
                outcome = "fell"
                break
            if data.qpos[0] >= GOAL_X_M:
                outcome, t_goal = "goal", float(data.time)
                break
    if renderer is not None:
        renderer.close()
    if writer is not None:
        writer.release()
    result: dict[str, Any] = {
        "seed": config.seed,
        "layout": config.layout,
        "mode": config.mode,
        "classes": [p.cls for p in course.props],
        "outcome": outcome,
        "success": outcome == "goal" and collisions == 0,
        "collisions": collisions,
        "contact_steps": contact_steps,
        "wall_contact_steps": wall_steps,
        "min_clearance_m": clearance if course.props else math.nan,
        "first_contact": first_contact,
        "time_to_goal_s": t_goal,
        "path_m": path,
        "end": [float(data.qpos[0]), float(data.qpos[1]), _yaw(data.qpos[3:7])],
        "perception_ms": 1000 * float(np.median(perception_s)) if perception_s else math.nan,
        "frames": len(perception_s),
    }
    result["modulation"] = _modulation_checks(frames_f, frames_cmd, frames_measured,
                                              frames_turn, frames_amp)  # fmt: skip
    if scored:
        result["detector"] = {"true_positive": tp, "false_positive": fp, "false_negative": fn}
    if config.record:
        result["series"] = series
    return result
