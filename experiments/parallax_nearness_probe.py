"""Probe: nearness from the grey camera's motion parallax, into the seed's LGMD.

The nearness perception (``--perception nearness``) renders depth; seed 000's
robot had only a grey camera. A walking robot's camera translates between frames,
so what is near moves more in the image than what is far (motion parallax): with
the rotation removed (a gyro) and the translation known (leg odometry), the
residual image motion gives each pixel's inverse depth. This probe builds that
estimate from the grey frame and feeds it to the same derotated LGMD as the
rendered nearness image (``perception.py``), so the question is whether a grey
camera, a gyro and odometry can stand in for the depth render.

Per frame (:class:`ParallaxNearness`, since the fourteenth session the
package's :class:`bioavoid.parallax.ParallaxNearness` with the same arithmetic;
seed 000 eqs. (1)–(8) are untouched and run on its output):

1. the previous grey frame is registered to the current camera orientation by
   the rotation homography (``bioavoid.lgmd.rotation_homography``);
2. dense Farneback flow from the current frame to the registered previous one;
3. for the camera's translation t between the frames (camera coordinates:
   x right, y up, looking along −z; focal length F pixels), a point at depth D
   moves by g/D pixels with g = (−F(x·t_z + t_x), F(y·t_z + t_y)) (to first
   order; D is strictly the previous frame's depth); the inverse depth is the
   windowed least squares w = ⟨v·g⟩ / (⟨g·g⟩ + λ), v the flow and ⟨·⟩ the mean
   over a 9×9 window (``cv2.boxFilter``), λ = 0.2 px²·m², with the last frame's
   means added at weight 0.7 (``memory``), sampled at the flow's end point;
4. pixels whose w is not 1.3× above the ground plane's (the camera's height and
   orientation are known) are floor: 0, as the rendered nearness image removes it;
5. the image is 255·min(1, 0.25 m · w), the scaling of the rendered one;
6. pixels within 20 px of what the previous frame did not see are then filled
   in from their neighbours (Telea inpainting): the flow there is meaningless.

The last frame's means sit on the previous frame's own pixel grid, and the flow
ends on the *registered* previous frame, so the end point is mapped through the
rotation homography before the means are sampled (twelfth session). The
eleventh session's runs sampled it without that step, off by the rotation
during turns; ``rotate_carry=False`` (``PARALLAX_CARRY=registered``,
``--registered-carry``) reproduces them. Left alone: ``install_gate`` restarts
the estimate only when the camera jumps by more than 0.1 m, not on a large turn
alone; no measured run had such a set-back.

Rotation and translation are read exactly from the simulation (``cam_xmat``,
``cam_xpos``), as the derotation already does, unless ``gyro_noise_deg`` and
``odometry_noise`` add a real gyro's and leg odometry's errors per frame
interval (``PARALLAX_GYRO_DEG``, ``PARALLAX_ODOMETRY``).

Modes (training-family arenas only; ≈ 1 min each)::

    MUJOCO_GL=egl python experiments/parallax_nearness_probe.py walk
    MUJOCO_GL=egl python experiments/parallax_nearness_probe.py headon
    MUJOCO_GL=egl python experiments/parallax_nearness_probe.py noise
    MUJOCO_GL=egl python experiments/parallax_nearness_probe.py targets [KIND]

(``--registered-carry`` after any mode: the eleventh session's carry-over.)

- ``walk``: the shipped nearness command's guide walks training arenas 0–1 for
  300 frames each; the estimate against the rendered nearness image (pixels and
  half-image means), and the LGMD outputs on it against those on the rendered
  image, beside those of the derotated grey LGMD;
- ``headon``: 12 trial starts (training arenas 0–11, trial seed 500) walked
  straight at their targets; the centre's nearness and u_left + u_right by
  distance to the target;
- ``noise``: the ``walk`` frames with gyro and odometry errors; per error
  level, the area of each camera half the estimate puts within 1 m against the
  rendered image's, and their left − right difference;
- ``targets``: 40 such head-on starts (training arenas 0–39); per target kind
  and distance, the share of the rendered image's 1 m area the estimate also
  marks, and both areas (``targets KIND``, e.g. ``barrier``: up to 12 starts,
  arenas 0–11, aimed at that kind; arenas without one are skipped).

The closed-loop runs use the package's commands with the ``grey-derotated``
perception replaced by this estimate (``install()``, loaded in every worker by
``experiments/parallax_nearness/sitecustomize.py``; the weights file is
``lstm_grey_derotated_seed000.npz``, and the variable has to be set for
``bioavoid run`` too)::

    PARALLAX_NEARNESS=1 PYTHONPATH=experiments/parallax_nearness MUJOCO_GL=egl \\
        bioavoid train hexapod --perception grey-derotated ... (the nearness command)
    PARALLAX_NEARNESS=1 PYTHONPATH=experiments/parallax_nearness MUJOCO_GL=egl \\
        bioavoid run --perception grey-derotated --weights DIR/lstm_grey_derotated_seed000.npz

The same patch, with ``NEAR_GATE=depth`` or ``NEAR_GATE=parallax`` instead
(``NEAR_GATE_M``, 1.0 m), makes the ``grey`` perception (only that one) the
derotated grey LGMD with S' counted only where the depth render (an oracle) or
this estimate says nearer than 1 m (:func:`install_gate`); then ``bioavoid
train hexapod --perception grey --teacher reactive ...`` and ``bioavoid run
--weights DIR/lstm_seed000.npz``, both with the variable set.
``NEAR_GATE_AREA=S`` (with either gate) replaces S' by the constant S on the
masked pixels, so that u carries only the mask's area: the control for what
the grey differences inside the mask add.

Measured values are in ``sims/README.md`` ("Nearness from the grey camera's
motion parallax").
"""

from __future__ import annotations

import math
import sys
from typing import Any

import numpy as np
from bioavoid.parallax import NEARNESS_RANGE_M
from bioavoid.parallax import ParallaxNearness as _PackageParallaxNearness

WIDTH = 176
#: A nearness value at or above this is nearer than 1 m (install_gate's default mask).
NEAR_1M = 255.0 * NEARNESS_RANGE_M / 1.0
#: The read-outs' carry-over; ``--registered-carry`` gives the eleventh session's.
ROTATE_CARRY = True


class ParallaxNearness(_PackageParallaxNearness):
    """The package's estimate (:class:`bioavoid.parallax.ParallaxNearness`, moved
    there from this probe in the fourteenth session, the same arithmetic), with the
    eleventh session's carry-over as an option: ``rotate_carry=False`` samples the
    last frame's sums at the flow's end point on the registered frame, without the
    rotation homography."""

    def __init__(self, fovy_deg: float = 67.0, *, rotate_carry: bool = True, **kwargs: Any):
        #: False: the eleventh session's carry-over (sampled without the rotation).
        self.rotate_carry = rotate_carry
        super().__init__(fovy_deg, **kwargs)

    def _carry_map(self, back: np.ndarray, hom: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        if self.rotate_carry:
            return super()._carry_map(back, hom)
        return self._columns + back[..., 0], self._rows + back[..., 1]


def install(rotate_carry: bool = True, **noise: float) -> None:
    """Replace the ``grey-derotated`` perception by this estimate, in this process:
    ``BinocularEye("grey-derotated")`` feeds the derotated LGMD with
    :class:`ParallaxNearness` of the grey frame (``info["camera_position"]``, in
    the env's info since the fourteenth session, was patched in before)."""
    from bioavoid.experiments import perception as P

    init, reset, step = P.BinocularEye.__init__, P.BinocularEye.reset, P.BinocularEye.step

    def eye_init(
        self: Any, perception: str = "grey", *, fovy_deg: float = 67.0, **kwargs: Any
    ) -> None:
        init(self, perception, fovy_deg=fovy_deg, **kwargs)
        # Not ``self.parallax``: that is the package's own parallax perception.
        self.probe_parallax = (
            ParallaxNearness(fovy_deg, rotate_carry=rotate_carry, **noise)
            if perception == "grey-derotated"
            else None
        )

    def eye_reset(self: Any) -> None:
        reset(self)
        if self.probe_parallax is not None:
            self.probe_parallax.reset()

    def eye_step(self: Any, obs: np.ndarray, info: dict[str, Any]) -> tuple[float, float]:
        if self.probe_parallax is not None:
            obs = self.probe_parallax.step(obs, info["camera_rotation"], info["camera_position"])
        return step(self, obs, info)

    P.BinocularEye.__init__ = eye_init
    P.BinocularEye.reset = eye_reset
    P.BinocularEye.step = eye_step


def install_gate(
    source: str,
    near_m: float = 1.0,
    area_s: float | None = None,
    rotate_carry: bool = True,
    **noise: float,
) -> None:
    """Replace the ``grey`` perception, in this process, by the grey LGMD with the
    camera's rotation removed and S' (eq. (6)) counted only on pixels judged nearer
    than ``near_m``: by the depth render, floor left out (``source="depth"``, an
    oracle: ``experiments/derotated_lgmd_probe.py``'s ``nearmask``), or by
    :class:`ParallaxNearness` of the grey frames (``source="parallax"``: what a
    grey camera, a gyro and odometry can do). The LGMD is that probe's NumPy one
    (eqs. (1)–(8), derotated), which reads the mask per frame. With ``area_s``,
    S' is that constant on every masked pixel (the mask's area alone)."""
    if source not in ("depth", "parallax"):
        raise ValueError(f"source: expected 'depth' or 'parallax', got {source!r}")
    if not (math.isfinite(near_m) and near_m > 0):
        raise ValueError(f"near_m: must be a finite number > 0, got {near_m}")
    import derotated_lgmd_probe as D  # its MODE is read from argv only under __main__

    D.NEAR_MASK_M = near_m
    D.INPUT = "nearmask"
    D.patch()  # env._observe records the mask and rotation; the eye gets its LGMD
    if area_s is not None:
        if not math.isfinite(area_s):
            raise ValueError(f"area_s: must be a finite number, got {area_s}")
        constant = float(area_s)

        def constant_halves(
            p: np.ndarray, p_prev: np.ndarray, kernel: np.ndarray, w_i: float, t_r: float,
            half_width: int,
        ) -> list[np.ndarray]:  # fmt: skip
            return [np.full((p.shape[0], half_width), constant) for _side in range(2)]

        D.thresholded_halves = constant_halves
    if source == "depth":
        return
    gate = 255.0 * min(1.0, NEARNESS_RANGE_M / near_m)
    plain_observe = D._observe  # the env's own grey frame

    def observe_gated(self: Any) -> np.ndarray:
        frame = plain_observe(self)
        rotation = self.data.cam_xmat[self._camera_id].reshape(3, 3).copy()
        position = self.data.cam_xpos[self._camera_id].copy()
        estimate = getattr(self, "_parallax", None)
        if estimate is None:
            estimate = self._parallax = ParallaxNearness(
                self.camera_fovy_deg, rotate_carry=rotate_carry, **noise
            )
        last = estimate.previous_position
        if last is not None and np.linalg.norm(position - last) > 0.1:
            estimate.reset()  # a reset or a set-back moved the robot: no parallax across it
        D._MASK[:] = [estimate.step(frame, rotation, position) >= gate]
        D._CAM[:] = [rotation]
        return frame

    D.H.HexapodArenaEnv._observe = observe_gated


def _record(env: Any, obs: np.ndarray, info: dict[str, Any], rec: dict[str, list]) -> None:
    from nearness_lgmd_probe import _nearness_observe

    rec["near"].append(_nearness_observe(env))
    rec["grey"].append(obs)
    rec["rotation"].append(info["camera_rotation"])
    rec["position"].append(env.data.cam_xpos[env._camera_id].copy())


def _outputs(walks: list[dict[str, np.ndarray]]) -> dict[str, np.ndarray]:
    """Per frame: the estimate, and (u_left, u_right) on the rendered nearness
    image, on the estimate and on the derotated grey frame (first 3 frames of
    each walk dropped: the LGMDs start)."""
    from bioavoid.experiments.perception import BinocularEye

    out: dict[str, list] = {k: [] for k in ("estimate", "near", "u_true", "u_parallax", "u_grey")}
    for w in walks:
        parallax = ParallaxNearness(rotate_carry=ROTATE_CARRY)
        eyes = [BinocularEye("nearness"), BinocularEye("nearness"), BinocularEye("grey-derotated")]
        for i, (grey, near, rot, pos) in enumerate(
            zip(w["grey"], w["near"], w["rotation"], w["position"], strict=True)
        ):
            est = parallax.step(grey, rot, pos)
            info = {"camera_rotation": rot}
            u = [eye.step(img, info) for eye, img in zip(eyes, (near, est, grey), strict=True)]
            if i >= 3:
                out["estimate"].append(est)
                out["near"].append(near)
                for key, val in zip(("u_true", "u_parallax", "u_grey"), u, strict=True):
                    out[key].append(val)
    return {k: np.asarray(v, float) for k, v in out.items()}


def _guide_walks() -> list[dict[str, np.ndarray]]:
    """The shipped nearness command's guide on training arenas 0–1, 300 frames each."""
    from bioavoid.envs.hexapod import HexapodArenaEnv
    from bioavoid.experiments.expert import make_teacher

    walks = []
    for arena in (0, 1):
        env = HexapodArenaEnv(
            family="train", arena_seed=arena, camera_rate=5.0, max_episode_steps=302, camera="grey"
        )
        obs, info = env.reset(seed=0)
        guide = make_teacher("reactive", trigger=0.9, release=1.05, n_rays=79, blind_centre=False)
        guide.reset()
        rec: dict[str, list] = {k: [] for k in ("grey", "near", "rotation", "position")}
        action = np.zeros(1, np.float32)
        for _ in range(300):
            _record(env, obs, info, rec)
            action[0] = guide.steering(guide.step(env))
            obs, _, _, _, info = env.step(action)
        env.close()
        walks.append({k: np.asarray(v) for k, v in rec.items()})
    return walks


def _camera_halves() -> tuple[slice, slice]:
    """BinocularLgmd's left and right halves of the frame (they overlap)."""
    from bioavoid.experiments.perception import OVERLAP

    half_width = round(WIDTH * (1.0 + OVERLAP) / 2.0)
    return slice(0, half_width), slice(WIDTH - half_width, WIDTH)


def _walk() -> None:
    o = _outputs(_guide_walks())
    est, near = o["estimate"], o["near"]
    pixels = np.corrcoef(est.ravel(), near.ravel())[0, 1]
    print(f"{len(est)} frames; pixel correlation estimate/rendered {pixels:.3f}")
    half = dict(zip(("left", "right"), _camera_halves(), strict=True))
    means = {s: (near[:, :, c].mean((1, 2)), est[:, :, c].mean((1, 2))) for s, c in half.items()}
    for s, (a, b) in means.items():
        print(f"  {s} half mean: correlation {np.corrcoef(a, b)[0, 1]:.3f}")
    for s, c in half.items():
        true_area = (near[:, :, c] >= NEAR_1M).mean((1, 2))
        est_area = (est[:, :, c] >= NEAR_1M).mean((1, 2))
        print(
            f"  {s} half, area nearer than 1 m: correlation "
            f"{np.corrcoef(true_area, est_area)[0, 1]:.3f}; mean {est_area.mean():.4f} "
            f"(rendered {true_area.mean():.4f})"
        )
    print("LGMD outputs against those on the rendered nearness image (correlation):")
    ut = o["u_true"]
    for key in ("u_parallax", "u_grey"):
        u = o[key]
        cors = [np.corrcoef(ut[:, j], u[:, j])[0, 1] for j in (0, 1)]
        diff = np.corrcoef(ut[:, 0] - ut[:, 1], u[:, 0] - u[:, 1])[0, 1]
        print(
            f"  {key}: u_left {cors[0]:.3f}, u_right {cors[1]:.3f}, u_left − u_right "
            f"{diff:.3f}; mean u {u.mean():.3f} (rendered {ut.mean():.3f})"
        )


def _noise() -> None:
    """The 1 m mask's area per camera half against the rendered one's, with the
    gyro's and the odometry's errors per frame interval (``ParallaxNearness``)."""
    walks = _guide_walks()
    halves = _camera_halves()
    true = np.concatenate(
        [[(w["near"][3:, :, c] >= NEAR_1M).mean((1, 2)) for c in halves] for w in walks], 1
    )
    print(
        "gyro σ per axis per frame | odometry σ / step | area correlation left, right | "
        "mean area left, right (rendered "
        f"{true[0].mean():.4f}, {true[1].mean():.4f}) | correlation of left − right"
    )
    for gyro_deg, odometry in (
        (0, 0),
        (0.05, 0),
        (0.1, 0),
        (0.2, 0),
        (0.5, 0),
        (0, 0.05),
        (0, 0.1),
        (0, 0.2),
        (0.1, 0.1),
        (0.2, 0.2),
    ):
        areas = []
        for w in walks:
            est = ParallaxNearness(
                rotate_carry=ROTATE_CARRY, gyro_noise_deg=gyro_deg, odometry_noise=odometry
            )
            frames = [
                est.step(g, r, p)
                for g, r, p in zip(w["grey"], w["rotation"], w["position"], strict=True)
            ]
            frames = np.asarray(frames[3:])
            areas.append([(frames[:, :, c] >= NEAR_1M).mean((1, 2)) for c in halves])
        area = np.concatenate(areas, 1)
        cors = [np.corrcoef(true[j], area[j])[0, 1] for j in (0, 1)]
        diff = np.corrcoef(true[0] - true[1], area[0] - area[1])[0, 1]
        print(
            f"{gyro_deg:.2f}° | {odometry:.2f} | {cors[0]:.3f}, {cors[1]:.3f} | "
            f"{area[0].mean():.4f}, {area[1].mean():.4f} | {diff:.3f}"
        )


def _aimed_start(env: Any, index: int, kind: str | None) -> Any:
    """Trial seed 500's start ``index`` on the env's arena; with ``kind``, the
    first of starts 0–49 aimed at that kind (None if there is none)."""
    from bioavoid.experiments import trials as T

    if kind is None:
        return T.trial_start(env, 500, index)
    for candidate in range(50):
        try:
            start = T.trial_start(env, 500, candidate)
        except RuntimeError:
            return None
        if start.target_kind == kind:
            return start
    return None


def _headon_walks(
    count: int, kind: str | None = None
) -> tuple[list[dict[str, np.ndarray]], np.ndarray, list[str]]:
    """Training arenas 0..count−1, trial seed 500's start on each (with ``kind``,
    the first of trial indices 0–49 aimed at that kind, arenas without one
    skipped), walked straight at its target for up to 45 frames. Per frame after
    the first 3: the distance to the target's footprint and its kind."""
    from bioavoid.envs.hexapod import HexapodArenaEnv

    walks, dist, kinds = [], [], []
    for i in range(count):
        env = HexapodArenaEnv(
            family="train", arena_seed=i, camera_rate=5.0, max_episode_steps=200, camera="grey"
        )
        env.reset(seed=0)
        st = _aimed_start(env, i, kind)
        if st is None:
            env.close()
            continue
        obs, info = env.reset(seed=0, options={"start_pose": (st.x, st.y, st.yaw)})
        rec: dict[str, list] = {k: [] for k in ("grey", "near", "rotation", "position")}
        for t in range(45):
            _record(env, obs, info, rec)
            x, y, _ = info["pose"]
            if t >= 3:
                dist.append(math.hypot(st.target_x - x, st.target_y - y) - st.target_radius)
                kinds.append(st.target_kind)
            obs, _, terminated, _, info = env.step(np.zeros(1, np.float32))
            if info["collision"] or terminated:
                break
        env.close()
        walks.append({k: np.asarray(v) for k, v in rec.items()})
    return walks, np.asarray(dist), kinds


def _headon() -> None:
    walks, d, _ = _headon_walks(12)
    o = _outputs(walks)
    centre = slice(60, 116)
    print(
        "distance to target | centre nearness: rendered, estimate | "
        "u_left + u_right: rendered, estimate, derotated grey"
    )
    for lo, hi in ((1.0, math.inf), (0.6, 1.0), (0.3, 0.6), (0.0, 0.3)):
        m = (d >= lo) & (d < hi)
        print(
            f"{lo:.1f}–{hi:.1f} m (n = {m.sum():3d}) | {o['near'][m][:, :, centre].mean():5.1f}, "
            f"{o['estimate'][m][:, :, centre].mean():5.1f} | {o['u_true'][m].sum(1).mean():.3f}, "
            f"{o['u_parallax'][m].sum(1).mean():.3f}, {o['u_grey'][m].sum(1).mean():.3f}"
        )


def _targets() -> None:
    """Per target kind, walked head-on: how much of what the rendered image puts
    within 1 m the estimate also puts there (recall), and the two areas. With a
    kind as an argument, the starts aimed at that kind on arenas 0–11 (see _headon_walks)."""
    words = [a for a in sys.argv[2:] if not a.startswith("-")]
    kind = words[0] if words else None
    walks, d, kinds = _headon_walks(40) if kind is None else _headon_walks(12, kind)
    o = _outputs(walks)
    true_near, est_near = o["near"] >= NEAR_1M, o["estimate"] >= NEAR_1M
    frame_kind = np.asarray(kinds)
    print(
        "target kind, distance to it | frames | recall of the rendered 1 m area | "
        "area within 1 m: rendered, estimate"
    )
    for k in sorted(set(kinds)):
        for lo, hi in ((0.6, 1.0), (0.3, 0.6)):
            m = (frame_kind == k) & (d >= lo) & (d < hi)
            if not m.any():
                continue
            t, e = true_near[m], est_near[m]
            recall = (t & e).sum() / max(t.sum(), 1)
            print(
                f"{k} {lo:.1f}–{hi:.1f} m | {m.sum():3d} | {recall:.3f} | "
                f"{t.mean():.4f}, {e.mean():.4f}"
            )


if __name__ == "__main__":
    mode = sys.argv[1] if len(sys.argv) > 1 else "walk"
    ROTATE_CARRY = "--registered-carry" not in sys.argv
    {"walk": _walk, "headon": _headon, "noise": _noise, "targets": _targets}[mode]()
