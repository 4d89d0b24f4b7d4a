"""A quick closed-loop check on *evaluation* arenas (not the trial runner): walk
each arena from its start for a fixed time under one controller and count
collisions and distance.

Controllers: ``expert`` (:class:`~bioavoid.experiments.expert.Expert`), ``direct``
(seed 000 eq. (9) on e = u_left − u_right, the earlier method [3]) and ``lstm``
(the shipped 2-16-1 weights, §3.3), both on ``BinocularLgmd(cizek2017, overlap
0.10)``; steering a = turn_to_steering(Φ(e)). No recovery after a collision (the
env counts a new one only after 1 s without contact)::

    MUJOCO_GL=egl python -m bioavoid.experiments.quick_check lstm direct \\
        --arenas 0 1 2 3 4 --seconds 60
"""

from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import os
from typing import Any

import numpy as np

__all__ = ["run_controller"]


def run_controller(
    controller: str,
    arena_seed: int,
    seconds: float,
    *,
    weights: str | None = None,
    family: str = "eval",
) -> dict[str, Any]:
    """One closed-loop run; returns distance, collisions and the share of turning frames."""
    from bioavoid import BinocularLgmd, LgmdParams
    from bioavoid.control import DirectController, LstmController
    from bioavoid.envs.hexapod import HexapodArenaEnv, turn_to_steering
    from bioavoid.experiments.expert import Expert
    from bioavoid.experiments.weights import weights_path

    if controller not in ("expert", "direct", "lstm"):
        raise ValueError(f"controller: expected expert, direct or lstm, got {controller!r}")
    if not seconds > 0:
        raise ValueError(f"seconds: must be > 0, got {seconds}")
    env = HexapodArenaEnv(family=family, arena_seed=arena_seed, max_episode_steps=10**7)
    n = int(round(seconds / env.frame_dt))
    obs, info = env.reset(seed=0)
    det = BinocularLgmd(144, 176, LgmdParams.cizek2017(), overlap=0.10)
    expert = Expert()
    ctl: Any = None
    if controller == "direct":
        ctl = DirectController()
    elif controller == "lstm":
        ctl = LstmController.load(weights or weights_path())
    errors = np.zeros(n)
    action = np.zeros(1, np.float32)
    for t in range(n):
        ul, ur = det.step(obs)
        if ctl is None:
            e = expert.step(env)
            action[0] = expert.steering(e)
        else:
            action[0] = turn_to_steering(ctl.step(ul, ur))
            e = ctl.last_error
        errors[t] = e
        obs, _, terminated, _, info = env.step(action)
        if terminated:
            break
    env.close()
    return {
        "controller": controller,
        "arena_seed": arena_seed,
        "family": family,
        "seconds": seconds,
        "distance_m": float(info["distance_walked"]),
        "collisions": int(info["collisions"]),
        "turning_fraction": float(np.mean(np.abs(errors) >= 0.2)),
    }


def _job(args: tuple[str, int, float, str | None]) -> dict[str, Any]:
    os.environ.setdefault("MUJOCO_GL", "egl")
    return run_controller(args[0], args[1], args[2], weights=args[3])


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("controllers", nargs="+", choices=["expert", "direct", "lstm"])
    p.add_argument("--arenas", type=int, nargs="+", default=[0, 1, 2, 3, 4])
    p.add_argument("--seconds", type=float, default=60.0)
    p.add_argument("--weights", default=None)
    p.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    p.add_argument("--json", default=None, help="write the runs to this file")
    a = p.parse_args()
    jobs = [(c, k, a.seconds, a.weights) for c in a.controllers for k in a.arenas]
    with mp.get_context("spawn").Pool(a.workers) as pool:
        runs = pool.map(_job, jobs)
    for c in a.controllers:
        rs = [r for r in runs if r["controller"] == c]
        dist = sum(r["distance_m"] for r in rs)
        coll = sum(r["collisions"] for r in rs)
        per = [f"{r['distance_m']:.1f} m/{r['collisions']}" for r in rs]
        print(
            f"{c:7s} {len(rs)} runs × {a.seconds:.0f} s: {dist:.1f} m, {coll} collisions "
            f"({100 * coll / max(dist, 1e-9):.1f} per 100 m); per run: {', '.join(per)}"
        )
    if a.json:
        with open(a.json, "w") as fh:
            json.dump(runs, fh, indent=2)


if __name__ == "__main__":
    main()
