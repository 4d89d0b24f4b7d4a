"""Rust CPGs against the Python alternatives, measured in the same run.

* 10 s of the 11-oscillator gecko gait at dt = 1 ms: ``HopfNetwork.run`` (Rust RK4)
  vs a NumPy RK4 of the same vector field and ``scipy.integrate.solve_ivp`` (RK45,
  rtol 1e-6 / atol 1e-9, the same 10 s, states sampled every 1 ms), with the final
  state errors against a DOP853 reference.
* Per-call latency from Python: ``net.step(dt)``, ``ChaoticCpg.step()``,
  ``HexapodGait.step()``.

Goals (issue 3): one ``net.step`` ≤ 2 µs from Python; the Rust rollout ≥ 50× a
Python RK4. Usage: ``python benches/compare_cpg.py [--repeat N]``.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
from bioavoid import ChaoticCpg, HexapodGait, HopfNetwork
from scipy.integrate import solve_ivp

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from cpg_reference import hopf_field  # noqa: E402

SECONDS, DT = 10.0, 1e-3


def best_of(fn: Callable[[], object], repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def per_call(fn: Callable[[], object], n: int, repeat: int) -> float:
    def loop() -> None:
        for _ in range(n):
            fn()

    return best_of(loop, repeat) / n


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()

    template = HopfNetwork.gecko(seed=1)
    start = template.state
    params = {
        "mu": template.mu,
        "alpha": template.alpha,
        "omega": 2 * math.pi * template.frequency,
        "k": template.coupling,
        "phases": template.phase_offsets[0],
    }
    steps = round(SECONDS / DT)

    def field(s: np.ndarray) -> np.ndarray:
        return hopf_field(s, **params)  # type: ignore[arg-type]

    def numpy_rk4() -> np.ndarray:
        s = start.copy()
        for _ in range(steps):
            k1 = field(s)
            k2 = field(s + 0.5 * DT * k1)
            k3 = field(s + 0.5 * DT * k2)
            k4 = field(s + DT * k3)
            s = s + DT / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        return s

    def scipy_ivp() -> np.ndarray:
        t_eval = np.arange(1, steps + 1) * DT
        sol = solve_ivp(
            lambda _t, y: field(y.reshape(-1, 2)).ravel(),
            (0.0, SECONDS),
            start.ravel(),
            method="RK45",
            rtol=1e-6,
            atol=1e-9,
            t_eval=t_eval,
        )
        return np.asarray(sol.y[:, -1].reshape(-1, 2))

    def rust_run() -> np.ndarray:
        net = HopfNetwork.gecko()
        net.set_state(start)
        net.run(steps, DT)
        return net.state

    reference = (
        solve_ivp(
            lambda _t, y: field(y.reshape(-1, 2)).ravel(),
            (0.0, SECONDS),
            start.ravel(),
            method="DOP853",
            rtol=1e-12,
            atol=1e-12,
        )
        .y[:, -1]
        .reshape(-1, 2)
    )

    results = {}
    for name, fn, rep in [
        ("rust HopfNetwork.run (RK4)", rust_run, max(args.repeat, 5)),
        ("numpy RK4", numpy_rk4, 1),
        ("scipy solve_ivp RK45", scipy_ivp, args.repeat),
    ]:
        final = fn()
        results[name] = (best_of(fn, rep), float(np.abs(final - reference).max()))

    rust_t = results["rust HopfNetwork.run (RK4)"][0]
    print(f"10 s of the 11-oscillator gecko gait, dt = {DT * 1e3:g} ms ({steps} steps)")
    print(f"{'method':30s} {'time (ms)':>10s} {'vs rust':>9s} {'max |err|':>10s}")
    for name, (t, err) in results.items():
        print(f"{name:30s} {t * 1e3:10.2f} {t / rust_t:8.1f}x {err:10.2e}")

    net = HopfNetwork.gecko()
    step_s = per_call(lambda: net.step(DT), 100_000, args.repeat)
    angles_s = per_call(net.joint_angles, 100_000, args.repeat)
    cpg = ChaoticCpg(period=4)
    cpg_s = per_call(cpg.step, 200_000, args.repeat)
    gait = HexapodGait(period=4)
    gait_s = per_call(gait.step, 100_000, args.repeat)
    print()
    print("per call from Python (best of repeats)")
    print(f"  HopfNetwork.step(dt)      {step_s * 1e6:7.3f} µs   (goal ≤ 2 µs)")
    print(f"  HopfNetwork.joint_angles  {angles_s * 1e6:7.3f} µs")
    print(f"  ChaoticCpg.step()         {cpg_s * 1e6:7.3f} µs")
    print(f"  HexapodGait.step()        {gait_s * 1e6:7.3f} µs")
    numpy_t = results["numpy RK4"][0]
    print()
    print(f"Rust rollout vs NumPy RK4: {numpy_t / rust_t:.0f}x (goal ≥ 50x)")
    print(f"Rust rollout vs solve_ivp: {results['scipy solve_ivp RK45'][0] / rust_t:.0f}x")
    print(
        f"Python loop of net.step over 10 s: {step_s * steps * 1e3:.1f} ms "
        f"({numpy_t / (step_s * steps):.0f}x faster than NumPy RK4)"
    )


if __name__ == "__main__":
    main()
