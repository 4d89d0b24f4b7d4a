"""Which oblique approaches pass every check of ``tests/test_closed_loop.py``?

Reads the clear approaches that ``experiments/closed_loop_wall_probe.py`` printed
(its ``straight`` lines give arena, side, angle and y), walks each one with that
test's own ``_walk`` (straight, then the direct mapping), and applies the test's
checks with the wall's side taken into account (the test itself pins an approach
with the wall on the left). Prints a row of +/. per approach and the approaches
passing all. Exploratory (≈ 2 min for 41 approaches on 2 cores)::

    MUJOCO_GL=egl python experiments/closed_loop_wall_probe.py 0,1,2,3,4,5,6,7,8,9,10,11 \\
        10 30,-30 1.0 straight,direct > /tmp/wall_probe.log
    MUJOCO_GL=egl python experiments/closed_loop_test_scan.py /tmp/wall_probe.log

Results: ``python/bioavoid/sims/README.md``, "The arena's boundary".
"""

import math
import multiprocessing as mp
import os
import sys

import numpy as np

TESTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests")
ONE_S = 20  # frames per second at the env's default 20 Hz camera, as in the test


def checks(approach: tuple[int, str, int, float]) -> tuple[dict[str, bool], str]:
    sys.path.insert(0, TESTS)
    import test_closed_loop as TC
    from bioavoid.control import DirectController
    from bioavoid.envs.hexapod import HexapodArenaEnv

    arena, wall, alpha_deg, y = approach
    TC.ARENA, TC.WALL, TC.ALPHA, TC.Y_M = arena, wall, math.radians(alpha_deg), y
    env = HexapodArenaEnv(family="eval", max_episode_steps=10**6)
    s, r = TC._walk(env, None), TC._walk(env, DirectController())
    env.close()
    n = ONE_S
    side = -math.copysign(1.0, alpha_deg)  # +1: the wall is on the left
    wall_eye = s["u_left"] if side > 0 else s["u_right"]
    u = (r["u_left"] + r["u_right"]) / 2
    peak = int(np.argmax(r["away_deg"]))
    out = {
        "straight reaches the wall": bool(
            s["wall_m"][0] > 0.9 and s["wall_m"].min() < 0.3 and len(s["e"]) > 5 * n
        ),
        "wall-side LGMD rises > 0.1": bool(wall_eye[-n:].mean() > wall_eye[:n].mean() + 0.1),
        "e (wall sign) > 0.1 at the end, and grew": bool(
            (s["e"] * side)[-n:].mean() > max(0.1, (s["e"] * side)[:n].mean() + 0.03)
        ),
        "direct: mean u rises > 0.05": bool(
            r["wall_m"][0] > 0.9 and len(u) > 5 * n and u[-n:].mean() > u[:n].mean() + 0.05
        ),
        "direct: e >= 0.2 mostly the wall's": bool(
            (r["e"] * side >= 0.2).sum() > 1.5 * (r["e"] * side <= -0.2).sum()
        ),
        "direct turns away > 10 deg": bool(
            r["away_deg"][peak] > 10.0 and np.abs(s["away_deg"]).max() < 2.0
        ),
        "the controller steered away": bool((r["steering"][: peak + 1] * side).sum() > 3.0),
        "turn before contact": bool(
            s["collided"] and (peak < len(r["away_deg"]) - 1 or not r["collided"])
        ),
    }
    note = (
        f"wall-side u {wall_eye[:n].mean():.3f}->{wall_eye[-n:].mean():.3f}, "
        f"away {r['away_deg'][peak]:+.1f} deg, direct collided {bool(r['collided'])}"
    )
    return out, note


def main() -> None:
    approaches = []
    with open(sys.argv[1]) as log:
        for line in log:
            p = line.split()
            if len(p) > 10 and p[10] == "straight":
                approaches.append(
                    (int(p[1]), {"e": "east", "w": "west"}[p[3]], int(p[5]), float(p[9]))
                )
    with mp.get_context("fork").Pool(os.cpu_count() or 1) as pool:
        results = pool.map(checks, approaches)
    for approach, (out, note) in zip(approaches, results, strict=True):
        marks = "".join("+" if v else "." for v in out.values())
        print(f"{approach} {marks} {note}")
    names = list(results[0][0])
    for k, name in enumerate(names):
        print(f"{name}: {sum(list(o.values())[k] for o, _ in results)} / {len(results)}")
    passing = [a for a, (o, _) in zip(approaches, results, strict=True) if all(o.values())]
    print(f"pass every check: {passing}")


if __name__ == "__main__":
    os.environ.setdefault("MUJOCO_GL", "egl")
    main()
