"""The kinematic car engine against its NumPy reference, measured in the same run.

Env steps per second on the authors' static-obstacle scenario (``static_obstacle``:
the 100 × 50 m arena closed by four walls, a 2 × 10 m box at (50, 30), the car from
(10, 20) heading 0 at 5 m/s; ``authors`` preset): one step is the obstacles, eq. (1)
and an 18-beam scan.

* ``CarSim.step`` from Python, one call per step, reading ``state`` and ``ranges``
  after each (what an environment with a policy in the loop does);
* ``CarSim.run`` over a whole command sequence (one call, GIL released);
* ``CarSimBatch.step`` of 64 cars at once, reading ``states`` and ``ranges`` after
  each (vectorised rollouts); env steps counted per car;
* ``bioavoid/CarArena-v0``'s ``step`` on each engine (observation, reward and
  outcome included; the MuJoCo engine poses the model and reads 18 rangefinders);
* the NumPy reference of ``tests/unit/car_reference.py`` (scalar kinematics, all
  beams against all segments at once), one step at a time.

The car is put back at its start whenever a beam reads ≤ 2 m (the authors'
collision) or it leaves the arena, so every step scans near walls and the box.
Goal (issue 35): ≥ 20 000 env steps/s on one core, LIDAR included.
Usage: ``python benches/compare_car.py [--steps N] [--repeat N]``.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
from bioavoid import CarSim, CarSimBatch
from bioavoid.systems.car.env import make_car_env

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "unit"))
import car_reference as ref  # noqa: E402

# config/static_obstacle.yaml of the authors' repository (MIT).
OBSTACLES = np.array(
    [
        [0, 25, 0, 50, 0, 0, 0, 0, 0],
        [100, 25, 0, 50, 0, 0, 0, 0, 0],
        [50, 0, 100, 0, 0, 0, 0, 0, 0],
        [50, 50, 100, 0, 0, 0, 0, 0, 0],
        [50, 30, 2, 10, 0, 0, 0, 0, 0],
    ],
    dtype=float,
)
START = (10.0, 20.0, 0.0, 0.0, 5.0)
ARENA = (0.0, 100.0, 0.0, 50.0)


def best_of(fn: Callable[[], int], repeat: int) -> tuple[float, int]:
    best, steps = math.inf, 0
    for _ in range(repeat):
        t0 = time.perf_counter()
        steps = fn()
        best = min(best, time.perf_counter() - t0)
    return best, steps


def commands(n: int) -> np.ndarray:
    rng = np.random.default_rng(0)
    return np.repeat(rng.uniform(-1, 1, n // 10 + 1), 10)[:n]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--steps", type=int, default=100_000)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    n = args.steps
    steers = commands(n)
    steer_list = steers.tolist()

    def rust_step() -> int:
        sim = CarSim(OBSTACLES, start=START, walls=False)
        for u in steer_list:
            sim.step(u)
            s, r = sim.state, sim.ranges
            if r.min() <= 2.0 or not (0.0 < s[0] < 100.0 and 0.0 < s[1] < 50.0):
                sim.reset()
        return n

    def rust_run() -> int:
        # Open loop: the car is put back every 50 steps (about when it meets a wall).
        sim = CarSim(OBSTACLES, start=START, walls=False)
        for k in range(0, n, 50):
            sim.run(steers[k : k + 50])
            sim.reset()
        return n

    def rust_batch() -> int:
        cars = 64
        batch = CarSimBatch([CarSim(OBSTACLES, start=START, walls=False)] * cars)
        rng = np.random.default_rng(1)
        for _ in range(n // cars):
            batch.step(rng.uniform(-1, 1, cars))
            s, r = batch.states, batch.ranges
            done = (r.min(axis=1) <= 2.0) | (s[:, 0] <= 0) | (s[:, 0] >= 100)
            done |= (s[:, 1] <= 0) | (s[:, 1] >= 50)
            for k in np.flatnonzero(done):
                batch.reset(int(k))
        return (n // cars) * cars

    def env_steps(engine: str, count: int) -> Callable[[], int]:
        def run() -> int:
            env = make_car_env(engine=engine, scenario="static_obstacle", time_limit=250)
            env.reset()
            for u in steer_list[:count]:
                _, _, terminated, truncated, _ = env.step(np.array([u], np.float32))
                if terminated or truncated:
                    env.reset()
            env.close()
            return count

        return run

    m = max(n // 20, 1000)

    def numpy_step() -> int:
        p, segs, state = ref.AUTHORS, ref.segments(OBSTACLES, ARENA, False), START
        for u in steer_list[:m]:
            state = ref.car_step(p, state, u, p.accel)
            r = ref.scan(segs, state[0], state[1], state[2])
            if r.min() <= 2.0 or not (0.0 < state[0] < 100.0 and 0.0 < state[1] < 50.0):
                state = START
        return m

    rows = []
    for name, fn in [
        ("bioavoid CarSim.step + state + ranges", rust_step),
        ("bioavoid CarSim.run (50-step blocks)", rust_run),
        ("bioavoid CarSimBatch.step, 64 cars", rust_batch),
        ("bioavoid/CarArena-v0 kinematic env.step", env_steps("kinematic", n // 4)),
        ("bioavoid/CarArena-v0 mujoco env.step", env_steps("mujoco", m)),
        ("NumPy reference, per step", numpy_step),
    ]:
        t, steps = best_of(fn, args.repeat)
        rows.append((name, steps / t))
    base = rows[-1][1]
    print(f"static_obstacle, authors preset, 18 beams, {len(OBSTACLES)} obstacles (8 segments)")
    print(f"{'engine':40s} {'env steps/s':>12s} {'vs NumPy':>9s}")
    for name, rate in rows:
        print(f"{name:40s} {rate:12,.0f} {rate / base:8.1f}x")
    print()
    print(f"CarSim.step from Python: {rows[0][1]:,.0f} env steps/s (goal ≥ 20,000)")


if __name__ == "__main__":
    main()
