"""Time one LGMD step (seed 000 eqs. 1–8, preset cizek2017) three ways, one thread:

* bioavoid's Rust pipeline, called from Python (``Lgmd.step``),
* a vectorised NumPy pipeline (float32, preallocated buffers, taps summed by weight),
* the OpenCV pipeline a user would write (``cv2.filter2D`` + OpenCV arithmetic,
  preallocated destinations).

All three are checked to agree on U_f before timing. Prints µs per frame, frames/s
and the ratios, at 176×144, 640×480 and 1920×1080.

    python benches/compare_lgmd.py [--quick] [--json OUT.json]
"""

from __future__ import annotations

import os

# One thread for everyone (set before numpy / OpenCV load their pools).
for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "RAYON_NUM_THREADS"):
    os.environ[var] = "1"

import argparse  # noqa: E402
import json  # noqa: E402
import platform  # noqa: E402
import time  # noqa: E402
from collections.abc import Callable  # noqa: E402

import cv2  # noqa: E402
import numpy as np  # noqa: E402
from bioavoid import Lgmd, LgmdBatch, LgmdParams  # noqa: E402

cv2.setNumThreads(1)

SIZES = [(144, 176), (480, 640), (1080, 1920)]


class NumpyLgmd:
    """Seed 000 eqs. (1)–(8) in NumPy, written for speed: float32, no per-frame
    allocation beyond what NumPy ufuncs with ``out=`` avoid, taps grouped by weight."""

    def __init__(self, h: int, w: int, params: LgmdParams) -> None:
        self.kernel = np.asarray(params.kernel, np.float32)
        self.n = self.kernel.shape[0] // 2
        self.w_i = np.float32(params.w_i)
        self.t_r = np.float32(params.threshold)
        n = self.n
        self.prev = np.zeros((h, w), np.float32)
        self.p = np.zeros((h + 2 * n, w + 2 * n), np.float32)
        self.p_old = np.zeros_like(self.p)
        self.cur = np.zeros((h, w), np.float32)
        self.inh = np.zeros((h, w), np.float32)
        self.acc = np.zeros((h, w), np.float32)
        self.s = np.zeros((h, w), np.float32)
        self.h, self.w = h, w
        self.first = True
        self.excitation = 0.0
        groups: dict[float, list[tuple[int, int]]] = {}
        for i in range(self.kernel.shape[0]):
            for j in range(self.kernel.shape[1]):
                if self.kernel[i, j] != 0:
                    groups.setdefault(float(self.kernel[i, j]), []).append((i, j))
        self.groups = [(np.float32(wt), taps) for wt, taps in groups.items()]

    def step(self, frame: np.ndarray) -> float:
        h, w, n = self.h, self.w, self.n
        np.copyto(self.cur, frame, casting="unsafe")
        if self.first:
            self.first = False
            np.copyto(self.prev, self.cur)
            return 0.5
        self.p, self.p_old = self.p_old, self.p  # p_old is now P_{f-1}
        interior = self.p[n : n + h, n : n + w]
        np.subtract(self.cur, self.prev, out=interior)
        self.prev, self.cur = self.cur, self.prev
        self.inh.fill(0.0)
        for weight, taps in self.groups:
            self.acc.fill(0.0)
            for i, j in taps:
                self.acc += self.p_old[i : i + h, j : j + w]
            self.acc *= weight
            self.inh += self.acc
        np.abs(self.inh, out=self.inh)
        self.inh *= self.w_i
        np.abs(interior, out=self.s)
        self.s -= self.inh
        self.s[self.s < self.t_r] = 0.0
        excitation = float(self.s.sum(dtype=np.float64))
        self.excitation = excitation
        return 1.0 / (1.0 + np.exp(-excitation / (h * w)))


class OpenCvLgmd:
    """The same equations with OpenCV: filter2D for eq. (2), OpenCV arithmetic for the rest."""

    def __init__(self, h: int, w: int, params: LgmdParams) -> None:
        self.kernel = np.asarray(params.kernel, np.float32)
        self.w_i = float(params.w_i)
        # THRESH_TOZERO keeps S > thresh; eq. (6) keeps S ≥ T_r. For float32 S the two
        # agree when thresh is the float32 just below T_r.
        self.t_r = float(np.nextafter(np.float32(params.threshold), np.float32(-np.inf)))
        self.prev = np.zeros((h, w), np.float32)
        self.cur = np.zeros((h, w), np.float32)
        self.p = np.zeros((h, w), np.float32)
        self.p_old = np.zeros((h, w), np.float32)
        self.inh = np.zeros((h, w), np.float32)
        self.abs_p = np.zeros((h, w), np.float32)
        self.s = np.zeros((h, w), np.float32)
        self.zero = np.zeros((h, w), np.float32)
        self.n_cell = h * w
        self.first = True
        self.excitation = 0.0

    def step(self, frame: np.ndarray) -> float:
        self.cur[...] = frame  # uint8 → float32
        if self.first:
            self.first = False
            self.prev[...] = self.cur
            return 0.5
        self.p, self.p_old = self.p_old, self.p
        cv2.subtract(self.cur, self.prev, dst=self.p)
        self.prev, self.cur = self.cur, self.prev
        cv2.filter2D(
            self.p_old, cv2.CV_32F, self.kernel, dst=self.inh, borderType=cv2.BORDER_CONSTANT
        )
        cv2.absdiff(self.inh, self.zero, dst=self.inh)
        cv2.absdiff(self.p, self.zero, dst=self.abs_p)
        cv2.scaleAdd(self.inh, -self.w_i, self.abs_p, dst=self.s)
        cv2.threshold(self.s, self.t_r, 0.0, cv2.THRESH_TOZERO, dst=self.s)
        excitation = cv2.sumElems(self.s)[0]
        self.excitation = excitation
        return 1.0 / (1.0 + np.exp(-excitation / self.n_cell))


def time_per_frame(
    step: Callable[[np.ndarray], float], frames: np.ndarray, seconds: float
) -> float:
    """Median over repeats of the mean time per frame, in seconds."""
    step(frames[0])
    k = 0
    t0 = time.perf_counter()
    while time.perf_counter() - t0 < 0.05 * seconds:  # warm-up
        step(frames[k % len(frames)])
        k += 1
    per_repeat = max(10, int(k / (0.05 * seconds) * seconds / 5))
    samples = []
    for _ in range(5):
        t = time.perf_counter()
        for i in range(per_repeat):
            step(frames[i % len(frames)])
        samples.append((time.perf_counter() - t) / per_repeat)
    return float(np.median(samples))


def looming_frames(h: int, w: int, count: int = 8, seed: int = 0) -> np.ndarray:
    """A textured background with a growing dark square: every layer does work."""
    rng = np.random.default_rng(seed)
    base = cv2.GaussianBlur(rng.uniform(0, 255, (h, w)).astype(np.float32), (0, 0), 2.0)
    out = np.empty((count, h, w), np.uint8)
    for k in range(count):
        img = base.copy()
        half = int(min(h, w) * (0.1 + 0.04 * k))
        img[h // 2 - half : h // 2 + half, w // 2 - half : w // 2 + half] = 20
        out[k] = np.clip(img + rng.normal(0, 2, (h, w)), 0, 255).astype(np.uint8)
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="shorter timing (noisier)")
    ap.add_argument("--json", help="write the results here")
    args = ap.parse_args()
    seconds = 0.5 if args.quick else 2.0
    params = LgmdParams.cizek2017()
    cpu = platform.processor() or platform.machine()
    print(f"machine: {cpu}, {os.cpu_count()} cores; one thread")
    print(f"numpy {np.__version__}, opencv {cv2.__version__}; preset cizek2017 (5×5 kernel)\n")
    results = []
    header = f"{'size':>10} {'bioavoid µs':>12} {'fps':>7} {'numpy µs':>10} {'opencv µs':>10}"
    print(header + f" {'×numpy':>7} {'×opencv':>8}")
    for h, w in SIZES:
        frames = looming_frames(h, w)
        impls = {
            "bioavoid": Lgmd(h, w, params),
            "numpy": NumpyLgmd(h, w, params),
            "opencv": OpenCvLgmd(h, w, params),
        }
        for frame in frames:  # agreement check before timing
            us = {name: d.step(frame) for name, d in impls.items()}
            e = {name: d.excitation for name, d in impls.items()}
            ref = max(e["bioavoid"], 1.0)
            assert abs(e["numpy"] - e["bioavoid"]) <= 1e-3 * ref, e
            assert abs(e["opencv"] - e["bioavoid"]) <= 1e-3 * ref, e
            assert abs(us["numpy"] - us["bioavoid"]) < 1e-6
        times = {
            name: time_per_frame(Lgmd(h, w, params).step, frames, seconds)
            if name == "bioavoid"
            else time_per_frame(type(d)(h, w, params).step, frames, seconds)
            for name, d in impls.items()
        }
        row = {
            "height": h,
            "width": w,
            "us_per_frame": {k: v * 1e6 for k, v in times.items()},
            "fps_bioavoid": 1.0 / times["bioavoid"],
            "speedup_vs_numpy": times["numpy"] / times["bioavoid"],
            "speedup_vs_opencv": times["opencv"] / times["bioavoid"],
        }
        results.append(row)
        print(
            f"{w:>4}x{h:<5} {times['bioavoid'] * 1e6:12.1f} {row['fps_bioavoid']:7.0f}"
            f" {times['numpy'] * 1e6:10.1f} {times['opencv'] * 1e6:10.1f}"
            f" {row['speedup_vs_numpy']:7.1f} {row['speedup_vs_opencv']:8.1f}"
        )
    # FFI cost: a 1×8 frame does almost no work, so its step time is the call overhead.
    tiny = np.zeros((2, 1, 8), np.uint8)
    overhead = time_per_frame(Lgmd(1, 8, params).step, tiny, seconds / 2)
    batch = LgmdBatch(8, 144, 176, params)
    stack = np.stack([looming_frames(144, 176, 2, seed=s) for s in range(8)], axis=1)
    batch_t = time_per_frame(batch.step, stack, seconds)
    single_t = results[0]["us_per_frame"]["bioavoid"] * 1e-6
    print(f"\nPython call overhead (1×8 frame): {overhead * 1e6:.2f} µs per step")
    print(
        f"LgmdBatch(8) 176×144: {batch_t * 1e6:.1f} µs per call = "
        f"{batch_t / 8 * 1e6:.1f} µs per detector "
        f"({8 * single_t / batch_t:.2f}× eight single steps;"
        f" RAYON_NUM_THREADS=1 here, set it higher to use more cores)"
    )
    goals = results[0]
    print("\ngoals: 176×144 ≤ 40 µs from Python, ≥ 10× numpy, ≥ 4× opencv; 1080p ≥ 150 fps")
    print(
        f"measured: {goals['us_per_frame']['bioavoid']:.1f} µs, "
        f"{goals['speedup_vs_numpy']:.1f}× numpy,"
        f" {goals['speedup_vs_opencv']:.1f}× opencv; 1080p {results[-1]['fps_bioavoid']:.0f} fps"
    )
    if args.json:
        with open(args.json, "w") as fh:
            json.dump({"results": results, "call_overhead_us": overhead * 1e6}, fh, indent=2)


if __name__ == "__main__":
    main()
