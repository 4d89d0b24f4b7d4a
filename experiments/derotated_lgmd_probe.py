"""Probe: the seed's LGMD with the camera's own rotation removed before differencing.

Frame differencing (seed 000 eq. 1) cannot tell the image motion caused by the
robot's rotation — its turns and the gait's roll, pitch and yaw — from the motion
caused by its translation. Only the second depends on depth: an edge at depth d
moves by v·sin(θ)/d, so near obstacles move more than far clutter; a rotation
moves every edge by the same angle whatever its depth. The information probe
found the LGMD outputs dominated by the robot's own turning. Here the previous
frame (and the previous P, which the inhibition of eq. 2 reads) is warped into
the current camera orientation by the rotation homography K·R·K⁻¹ before eqs.
(1)–(8) run, with R from the camera's orientation at the two frames — what a
gyro on the trunk (or an efference copy of the turn plus the gait's known
sway) gives a real robot; here it is read exactly from the simulation. Pixels
whose ray falls outside the previous frame get P = 0. Everything else — kernel
of eq. (3), W_I, T_r, eq. (8) per half, overlap 0.10 — is as shipped.

Variants, from the environment (defaults = the plain derotated grey LGMD):
``DEROT_OFF=1`` (no derotation), ``DEROT_INPUT=grey|nearness|nearmask``,
``DEROT_NEAR_M`` (the mask's range, 1.0 m), ``DEROT_NORM=G0`` (contrast
normalisation), ``DEROT_TR`` (T_r, 10), ``DEROT_INTERP=linear|cubic``,
``DEROT_SAVE`` (where ``lstm``/``expert`` save the weights),
``DEROT_GUIDE_MARGIN`` (the guide's MARGIN_M; ``inf``: it always turns right),
``DEROT_LIGHTING=room`` (arenas lit by their lamps, every mode),
``FIT_SEEDS`` (``0,1,2,3``: one fit per seed on the same walks for ``lstm``,
``expert`` and ``rulelabels``; default ``0``, as shipped). Modes::

    MUJOCO_GL=egl python experiments/derotated_lgmd_probe.py MODE

- ``warp``: the warp on rendered frames of a camera rotated about its own centre
  (pure rotation: what remains is interpolation error);
- ``check``: mean |P| per frame walking straight and turning, with and without
  the derotation;
- ``depth``: excitation per pixel by the depth it comes from, the expert walking
  training arenas 0–2 for 30 s each, with and without the derotation;
- ``info``: the read-outs of ``experiments/lgmd_information_probe.py``
  (``INFO_LIGHTING=room``: under room lamps);
- ``direct``: eq. (9) on this LGMD, the 20 trials of ``bioavoid run``;
- ``rule THETA HOLD_S right|lgmd``: the sum-rise reference rule of
  ``experiments/lgmd_detector_ceiling.py`` on this LGMD;
- ``rulelabels``: the expert's walks relabelled with that rule, the 2-16-1 LSTM
  fitted on them (``experiments/lstm_learnability_probe.py`` on this LGMD);
- ``lstm``: the 2-16-1 LSTM trained on ``ReactiveGuide`` (reactive_teacher_probe);
- ``expert``: the 2-16-1 LSTM trained on the shipped expert, as ``bioavoid train
  hexapod`` does;
- ``crawl WEIGHTS …``: the first 14 ten-metre segments of ``bioavoid run``'s
  crawl (seed 0) with the LSTM weights that ``lstm``/``expert`` saved.

Known small effect, left as measured: with ``DEROT_NORM`` the warped previous
frame is 0 outside the seen pixels, so the gradient there has a false edge that
suppresses P within about 2 px of that border.

Trial reports add, for the successes, the mean start-to-end distance and the
share of frames turning (|steering| ≥ 0.5), so a success by circling shows.
Exploratory; measured values are in ``sims/README.md`` ("Removing the camera's
own rotation").
"""

from __future__ import annotations

import functools
import math
import multiprocessing as mp
import os
import sys

import bioavoid
import cv2
import mujoco
import numpy as np
from bioavoid import LgmdParams
from bioavoid.envs import hexapod as H
from bioavoid.experiments import perception as P
from bioavoid.experiments import trials as T
from nearness_lgmd_probe import _nearness_observe, depth_and_geoms

MODE = sys.argv[1] if len(sys.argv) > 1 else "check"
FOVY_DEG = 67.0  # hexapod.xml, camera "forward"
#: T_r of eq. (6) (seed 000 gives no value; the shipped preset has 10) and the
#: warp's interpolation, from the environment so the modes can be rerun with them.
THRESHOLD = float(os.environ.get("DEROT_TR", "10"))
INTERPOLATION = os.environ.get("DEROT_INTERP", "linear")
#: "grey" (the camera, as shipped), "nearness" (experiments/nearness_lgmd_probe.py)
#: or "nearmask" (grey, but S counted only on pixels nearer than NEAR_MASK_M and
#: not floor: an oracle that removes the far clutter seed 000 §1 blames).
INPUT = os.environ.get("DEROT_INPUT", "grey")
NEAR_MASK_M = float(os.environ.get("DEROT_NEAR_M", "1.0"))
#: DEROT_OFF=1 keeps the plain eq. (1) (for the oracle mask alone).
DEROTATE = os.environ.get("DEROT_OFF", "0") != "1"
_MASK: list[np.ndarray] = []
#: DEROT_NORM=G0 divides P by the local contrast max(|∇L|, G0) (grey levels per
#: pixel) and scales it by 10, so S is image speed in 0.1 px per frame: after the
#: derotation, translation only, i.e. nearness × sin(angle from the heading).
NORM_G0 = float(os.environ.get("DEROT_NORM", "0"))
#: DEROT_LIGHTING=room: every mode's arenas lit by their lamps (build_arena).
LIGHTING = os.environ.get("DEROT_LIGHTING", "headlight")
_CAM: list[np.ndarray] = []
_observe = H.HexapodArenaEnv._observe


def _observe_and_remember(self: H.HexapodArenaEnv) -> np.ndarray:
    frame = _nearness_observe(self) if INPUT == "nearness" else _observe(self)
    if INPUT == "nearmask":
        depth, seg = depth_and_geoms(self)
        floor = self.model.geom("floor").id
        _MASK[:] = [(depth < NEAR_MASK_M) & (seg != floor) & (seg >= 0)]
    cam = self.model.camera("forward").id
    _CAM[:] = [self.data.cam_xmat[cam].reshape(3, 3).copy()]
    return frame


def _correlate(image: np.ndarray, kernel: np.ndarray) -> np.ndarray:
    """Eq. (2)'s sum with zero padding (cv2.filter2D correlates, it does not flip)."""
    return cv2.filter2D(image, -1, kernel, borderType=cv2.BORDER_CONSTANT)


def thresholded_halves(
    p: np.ndarray, p_prev: np.ndarray, kernel: np.ndarray, w_i: float, t_r: float, half_width: int
) -> list[np.ndarray]:
    """S'_f of the left and right halves (eqs. (2)–(6)): |P_f| − W_I·|I_f| where it
    is ≥ T_r, else 0; the halves are the first and last ``half_width`` columns."""
    width = p.shape[1]
    halves = []
    for cols in (slice(0, half_width), slice(width - half_width, width)):
        inh = _correlate(p_prev[:, cols], kernel)
        s = np.abs(p[:, cols]) - np.abs(inh) * w_i
        halves.append(np.where(s >= t_r, s, 0.0))
    return halves


class DerotatedBinocularLgmd:
    """Drop-in for ``BinocularLgmd``: ``step(frame) -> (u_left, u_right)``."""

    derotate = DEROTATE

    def __init__(
        self, height: int, width: int, params: LgmdParams | None = None, overlap: float = 0.10
    ) -> None:
        params = params or LgmdParams.cizek2017()
        self.kernel = np.asarray(params.kernel, dtype=np.float64)
        self.w_i, self.t_r = float(params.w_i), THRESHOLD
        self.h, self.w = height, width
        self.hw = round(width * (1.0 + overlap) / 2.0)
        self.f = (height / 2.0) / math.tan(math.radians(FOVY_DEG) / 2.0)
        self.cx, self.cy = (width - 1) / 2.0, (height - 1) / 2.0
        v, u = np.mgrid[0:height, 0:width].astype(np.float64)
        # Ray of each pixel in camera coordinates (x right, y up, looking along −z).
        self.rays = np.stack(
            [(u - self.cx) / self.f, -(v - self.cy) / self.f, -np.ones_like(u)]
        ).reshape(3, -1)
        self.mean_abs_p = 0.0
        self.reset()

    def reset(self) -> None:
        self.prev: np.ndarray | None = None
        self.p_prev = np.zeros((self.h, self.w))
        self.rot_prev: np.ndarray | None = None
        #: Pixels the previous frame saw (P is 0 elsewhere); the checks average over them.
        self.valid = np.ones((self.h, self.w), dtype=bool)

    def _sampler(self, rot: np.ndarray, rot_prev: np.ndarray):
        d = rot_prev.T @ (rot @ self.rays)  # current pixel's ray in the previous camera
        z = -d[2]
        ok = z > 1e-6
        z = np.where(ok, z, 1.0)
        up = self.cx + self.f * d[0] / z
        vp = self.cy - self.f * d[1] / z
        ok &= (up >= 0) & (up <= self.w - 1) & (vp >= 0) & (vp <= self.h - 1)
        interp = {"linear": cv2.INTER_LINEAR, "cubic": cv2.INTER_CUBIC}[INTERPOLATION]
        map_u = up.reshape(self.h, self.w).astype(np.float32)
        map_v = vp.reshape(self.h, self.w).astype(np.float32)
        ok = ok.reshape(self.h, self.w)

        def sample(img: np.ndarray) -> np.ndarray:
            out = cv2.remap(img.astype(np.float32), map_u, map_v, interp)
            return np.where(ok, out.astype(np.float64), 0.0)

        return sample, ok

    def step(self, frame: np.ndarray) -> tuple[float, float]:
        lum = np.asarray(frame, dtype=np.float64)
        rot = _CAM[0] if (self.derotate and _CAM) else np.eye(3)
        if self.prev is None:
            self.prev, self.rot_prev = lum, rot
            return 0.5, 0.5
        assert self.rot_prev is not None
        if self.derotate:
            sample, ok = self._sampler(rot, self.rot_prev)
            prev = sample(self.prev)
            p = np.where(ok, lum - prev, 0.0)
            p_prev = sample(self.p_prev)
        else:
            prev, p_prev = self.prev, self.p_prev
            p = lum - prev
            ok = np.ones(lum.shape, dtype=bool)
        self.valid = ok
        if NORM_G0 > 0:
            both = 0.5 * (lum + prev)
            gy, gx = np.gradient(cv2.blur(both, (3, 3)))
            p = 10.0 * p / np.maximum(np.hypot(gx, gy), NORM_G0)
        self.prev, self.p_prev, self.rot_prev = lum, p, rot
        self.mean_abs_p = float(np.abs(p[ok]).mean())
        out = []
        halves = thresholded_halves(p, p_prev, self.kernel, self.w_i, self.t_r, self.hw)
        for s, cols in zip(
            halves, (slice(0, self.hw), slice(self.w - self.hw, self.w)), strict=True
        ):
            if INPUT == "nearmask" and _MASK:
                s = np.where(_MASK[0][:, cols], s, 0.0)
            out.append(1.0 / (1.0 + math.exp(-s.sum() / s.size)))
        return out[0], out[1]


def patch() -> None:
    H.HexapodArenaEnv._observe = _observe_and_remember  # type: ignore[method-assign]
    P.BinocularLgmd = DerotatedBinocularLgmd  # type: ignore[misc,assignment]  (trials, collect)
    bioavoid.BinocularLgmd = DerotatedBinocularLgmd  # type: ignore[misc,assignment]  (info mode)


def _collect_expert(arena: int):
    from bioavoid.experiments import collect as C

    return C.run_expert(
        arena, 2253, camera_rate=5.0, expert_kwargs={"side_bias": 1.0}, lighting=LIGHTING
    )


def _trial(args: tuple[str, str, int]) -> dict:
    from bioavoid import Lstm

    controller, weights, index = args
    env = T.make_env(camera_rate=5.0, lighting=LIGHTING)
    lstm = Lstm.load(weights) if weights else Lstm(2, 16, 1, seed=0)
    rec = T.run_trial(env, controller, lstm, seed=0, index=index)
    frames = rec["frames"]
    turning = np.abs(frames[:, T.FRAME_KEYS.index("steering")]) >= 0.5
    start = rec["start"]
    return {
        "kind": start["target_kind"],
        "outcome": rec["outcome"],
        "path_m": rec["path_m"],
        "net_m": float(
            np.hypot(rec["final_pose"][0] - start["x"], rec["final_pose"][1] - start["y"])
        ),
        "turning": float(turning.mean()),
    }


def _crawl_segment(args: tuple[str, int]) -> dict:
    """One 10 m segment of ``bioavoid run``'s crawl (seed 0) with these weights."""
    from bioavoid import Lstm

    weights, segment = args
    env = T.make_env(camera_rate=5.0, lighting=LIGHTING)
    rec = T.run_crawl_segment(
        env, "lstm", Lstm.load(weights), seed=0, segment=segment, distance_m=10.0
    )
    return {"distance_m": rec["distance_m"], "collisions": rec["collisions"]}


def _crawl(weights: list[str]) -> None:
    """The crawl's first 14 segments (140 m when none is capped; a capped segment
    is reported, not made up as ``bioavoid run`` does)."""
    for path in weights:
        with mp.get_context("fork").Pool(os.cpu_count() or 1) as pool:
            segs = pool.map(_crawl_segment, [(path, k) for k in range(14)])
        dist = sum(r["distance_m"] for r in segs)
        hits = sum(r["collisions"] for r in segs)
        capped = sum(r["distance_m"] < 10.0 - 1e-6 for r in segs)
        print(
            f"{INPUT} LGMD, derotated {DEROTATE} -> LSTM {path}: crawl {dist:.1f} m, "
            f"{hits} collisions ({100 * hits / dist:.1f} per 100 m), {capped} capped segments",
            flush=True,
        )


def _report(name: str, runs: list[dict]) -> None:
    ok = [r for r in runs if r["outcome"] == "success"]
    kinds = ", ".join(
        f"{k} {sum(r['outcome'] == 'success' for r in runs if r['kind'] == k)}"
        f"/{sum(r['kind'] == k for r in runs)}"
        for k in sorted({r["kind"] for r in runs})
    )
    print(
        f"{name}: {len(ok)}/{len(runs)} trials ({kinds}), mean path "
        f"{np.mean([r['path_m'] for r in runs]):.2f} m; successes: mean start-to-end "
        f"{np.mean([r['net_m'] for r in ok]) if ok else float('nan'):.2f} m, frames turning "
        f"{np.mean([r['turning'] for r in ok]) if ok else float('nan'):.0%}; all trials: frames "
        f"turning {np.mean([r['turning'] for r in runs]):.0%}"
    )


def _train_and_trial(mode: str) -> None:
    """Collect 10 guided walks (ReactiveGuide for ``lstm``, the shipped expert for
    ``expert`` and ``rulelabels``), fit the 2-16-1 LSTM as shipped (for
    ``rulelabels`` on the sum-rise rule's labels computed from the walks' own
    u_left, u_right), save it, run the 20 trials."""
    import dataclasses

    import range_input_probe as R
    import reactive_teacher_probe as RT
    from lstm_learnability_probe import reference_labels

    if "DEROT_GUIDE_MARGIN" in os.environ:  # inf: the guide always turns right
        RT.MARGIN_M = float(os.environ["DEROT_GUIDE_MARGIN"])
    seeds = R.fit_seeds()
    ctx = mp.get_context("fork")
    with ctx.Pool(os.cpu_count() or 1) as pool:
        guided = functools.partial(RT.collect_one, lighting=LIGHTING)
        trajs = pool.map(guided if mode == "lstm" else _collect_expert, range(10))
    if mode == "rulelabels":
        trajs = [
            dataclasses.replace(t, arrays={**t.arrays, "e": reference_labels(t.inputs)})
            for t in trajs
        ]
    for fit_seed in seeds:
        model, history, baseline = R.fit_as_shipped(trajs, seed=fit_seed)
        print(
            f"{mode}, fit seed {fit_seed}: {sum(len(t) for t in trajs)} samples, "
            f"{sum(t.collisions for t in trajs)} teacher collisions; training loss "
            f"{history.loss[0]:.4f} -> {history.loss[-1]:.4f}, best validation "
            f"{R.best_validation(history):.4f}, mean-target baseline {baseline:.4f}"
        )
        path = os.environ.get("DEROT_SAVE", f"/tmp/derotated_{INPUT}_{mode}.npz")
        if fit_seed:  # seed 0 keeps the name it always had
            stem, ext = os.path.splitext(path)
            path = f"{stem}_fit{fit_seed}{ext or '.npz'}"
        model.save(path)
        with ctx.Pool(os.cpu_count() or 1) as pool:
            runs = pool.map(_trial, [("lstm", path, i) for i in range(20)])
        _report(f"{INPUT} LGMD, derotated {DEROTATE} -> LSTM ({mode}); weights {path}", runs)


def _warp_check() -> None:
    env = T.make_env(camera_rate=5.0, lighting=LIGHTING).unwrapped
    env.reset(seed=0, options={"arena_seed": 0})
    m, d = env.model, env.data
    cam = m.camera("forward").id
    mount = m.cam_quat[cam].copy()

    def render(axis: tuple[float, float, float], deg: float) -> tuple[np.ndarray, np.ndarray]:
        """The frame with the camera turned about a trunk axis through its own centre."""
        half = math.radians(deg) / 2
        turn = np.array([math.cos(half), *(math.sin(half) * np.asarray(axis))])
        turned = np.zeros(4)
        mujoco.mju_mulQuat(turned, turn, mount)
        m.cam_quat[cam] = turned
        mujoco.mj_kinematics(m, d)
        mujoco.mj_camlight(m, d)
        frame = env._observe().astype(np.float64)
        m.cam_quat[cam] = mount
        return frame, _CAM[0].copy()

    cases = [("yaw", (0, 0, 1), 1.0), ("yaw", (0, 0, 1), 4.0), ("pitch", (0, 1, 0), 2.0)]
    cases += [("roll", (1, 0, 0), 2.0), ("yaw+pitch+roll", tuple(np.ones(3) / 3**0.5), 4.0)]
    for name, axis, deg in cases:
        f0, r0 = render((0, 0, 1), 0.0)
        f1, r1 = render(axis, deg)
        sample, ok = DerotatedBinocularLgmd(144, 176)._sampler(r1, r0)
        raw, derotated = np.abs(f1 - f0), np.abs(f1 - sample(f0))[ok]
        print(
            f"camera turned {deg:.0f}° ({name}) about its centre: mean |P| {raw.mean():.2f} -> "
            f"{derotated.mean():.2f}; cells >= 10 grey levels {np.mean(raw >= 10):.2%} -> "
            f"{np.mean(derotated >= 10):.2%}"
        )


def _depth_check() -> None:
    from bioavoid.experiments.expert import Expert

    env = T.make_env(camera_rate=5.0, lighting=LIGHTING)
    raw = env.unwrapped
    floor = raw.model.geom("floor").id
    bands = (0.0, 0.5, 1.0, 2.0, math.inf)
    for derotate in (False, True):
        excitation, pixels = np.zeros(4), np.zeros(4)
        for arena in range(3):
            obs, _ = env.reset(seed=0, options={"arena_seed": arena})
            expert = Expert(side_bias=1.0)
            expert.reset()
            lgmd = DerotatedBinocularLgmd(144, 176)
            lgmd.derotate = derotate
            lgmd.step(obs)
            for _ in range(150):
                obs, *_ = env.step(np.array([expert.step(env)], np.float32))
                lgmd.step(obs)
                s = np.abs(lgmd.p_prev)
                s = np.where(s >= lgmd.t_r, s, 0.0)
                depth, geoms = depth_and_geoms(raw)
                depth[(geoms == floor) | ~lgmd.valid] = -1.0  # no floor, nothing unseen
                for k in range(4):
                    band = (depth >= bands[k]) & (depth < bands[k + 1])
                    excitation[k] += s[band].sum()
                    pixels[k] += band.sum()
        per_pixel = " / ".join(f"{v:.2f}" for v in excitation / pixels)
        print(
            f"derotate {derotate}: |P| >= T_r per pixel at depth < 0.5 / 0.5-1 / 1-2 / > 2 m: "
            f"{per_pixel} (pixel shares {' / '.join(f'{v:.2f}' for v in pixels / pixels.sum())})"
        )


def _check() -> None:
    env = T.make_env(camera_rate=5.0, lighting=LIGHTING)
    for steering in (0.0, 1.0):
        for derotate in (False, True):
            lg = DerotatedBinocularLgmd(144, 176)
            lg.derotate = derotate
            obs, _ = env.reset(seed=0, options={"arena_seed": 0})
            lg.step(obs)
            ps, us = [], []
            for _ in range(25):
                obs, *_ = env.step(np.array([steering], np.float32))
                us.append(sum(lg.step(obs)))
                ps.append(lg.mean_abs_p)
            print(
                f"steering {steering:+.1f}, derotate {derotate}: mean |P| {np.mean(ps[3:]):.2f}, "
                f"mean u_left + u_right {np.mean(us[3:]):.3f}"
            )


if __name__ == "__main__":
    os.environ.setdefault("MUJOCO_GL", "egl")
    here = os.path.dirname(os.path.abspath(__file__))
    sys.path.insert(0, here)
    patch()
    import runpy

    if MODE == "warp":
        _warp_check()
    elif MODE == "depth":
        _depth_check()
    elif MODE == "check":
        _check()
    elif MODE == "info":
        os.environ.setdefault("INFO_LIGHTING", LIGHTING)
        sys.argv = [os.path.join(here, "lgmd_information_probe.py")]
        runpy.run_path(sys.argv[0], run_name="__main__")
    elif MODE == "direct":
        with mp.get_context("fork").Pool(os.cpu_count() or 1) as pool:
            runs = pool.map(_trial, [("direct", "", i) for i in range(20)])
        _report(f"{INPUT} LGMD, derotated {DEROTATE} -> eq. (9)", runs)
    elif MODE == "rule":  # rule THETA HOLD_S right|lgmd: lgmd_detector_ceiling.py's rule
        os.environ.setdefault("CEILING_LIGHTING", LIGHTING)
        sys.argv = [os.path.join(here, "lgmd_detector_ceiling.py"), "5", *sys.argv[2:]]
        runpy.run_path(sys.argv[0], run_name="__main__")
    elif MODE in ("lstm", "expert", "rulelabels"):
        _train_and_trial(MODE)
    elif MODE == "crawl":  # crawl WEIGHTS [WEIGHTS ...]: the LSTM crawl with these weights
        _crawl(sys.argv[2:])
    else:
        raise SystemExit(f"mode: expected one of the modes in the docstring, got {MODE!r}")
