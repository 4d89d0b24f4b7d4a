"""Probe: how the LSTM's failed aimed trials end (evaluation trials of ``bioavoid run``).

Replays trials of ``bioavoid run`` (LSTM controller, the shipped weights of the
perception, 5 Hz) frame by frame, as ``trials.run_trial`` runs them, and for
each prints the outcome, the robot and world bodies in contact at the end, and
the last turn (|steering| ≥ 0.4, one direction): its side, its length, and the
nearest low obstacle (``info["nearest_obstacle"]``'s geom, its distance from
the trunk centre and its bearing, + = left, camera field ±39°) at the turn's
first frame and at the last frame (the controller's last frame, one camera
frame before the contact or the timeout). The loop is a copy of
``run_trial``'s (same start, warm-up, limits and outcome order) that also reads
the simulation state each frame::

    MUJOCO_GL=egl python experiments/failure_anatomy_probe.py [--seed S] [--perception P] INDEX...

These are evaluation trials: the probe only explains outcomes already reported
(it changes nothing and chooses nothing). ≈ 40 s per trial, one process.
Measured values are in ``sims/README.md`` ("Turning into what it passed").
"""

from __future__ import annotations

import argparse
import math
import os

import mujoco
import numpy as np

os.environ.setdefault("MUJOCO_GL", "egl")

from bioavoid import Lstm  # noqa: E402
from bioavoid.experiments import trials as T  # noqa: E402
from bioavoid.experiments.perception import WEIGHTS  # noqa: E402
from bioavoid.experiments.weights import weights_path  # noqa: E402

#: Camera (= controller) frame interval at the 5 Hz of ``bioavoid run``.
FRAME_DT = 1 / 5.0


def nearest(env: T.HexapodArenaEnv) -> tuple[str, float, float]:
    """(geom name, distance m, bearing deg) of the nearest low obstacle, from the
    env's own footprint distances (``info["nearest_obstacle"]``)."""
    dist = env._obstacle_distances()
    k = int(np.argmin(dist))
    geom, d = int(env._near_ids[k]), env.data
    centre = d.geom_xpos[geom, :2]
    if env._near_box[k]:  # the box's nearest point (the trunk's own if it is inside)
        axes = d.geom_xmat[geom].reshape(3, 3)[:2, :2]  # columns: the box's x and y
        local = axes.T @ (d.qpos[0:2] - centre)
        point = centre + axes @ np.clip(local, -env._near_half[k], env._near_half[k])
    else:
        point = centre
    bearing = math.atan2(point[1] - d.qpos[1], point[0] - d.qpos[0]) - T._yaw(env)
    name = mujoco.mj_id2name(env.model, mujoco.mjtObj.mjOBJ_GEOM, geom) or str(geom)
    return name, float(dist[k]), math.degrees(math.remainder(bearing, 2 * math.pi))


def contacts(env: T.HexapodArenaEnv) -> list[tuple[str, str]]:
    """(robot geom or body, obstacle geom or body) for each robot–obstacle contact."""
    m, d, out = env.model, env.data, []
    for k in range(d.ncon):
        g1, g2 = int(d.contact.geom1[k]), int(d.contact.geom2[k])
        for r, o in ((g1, g2), (g2, g1)):
            if env._robot_geom[r] and env._obstacle_geom[o]:
                name = [mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_GEOM, g) or
                        m.body(m.geom_bodyid[g]).name for g in (r, o)]  # fmt: skip
                out.append((name[0], name[1]))
    return out


def replay(index: int, seed: int, perception: str) -> tuple[list[tuple], list, str]:
    env = T.make_env(camera_rate=5.0, perception=perception)
    lstm = Lstm.load(str(weights_path(WEIGHTS[perception])))
    start = T.find_trial_start(env, seed, index)
    env.reset(seed=seed, options={"arena_seed": start.arena_seed,
                                  "start_pose": (start.x, start.y, start.yaw)})  # fmt: skip
    brain = T._Brain("lstm", lstm, env, perception)
    obs, _, _, _, info = env.step(T._act(0.0))
    brain.reset()
    obs, info, _ = T._warm_up(env, brain, obs, info)
    d0, rows = info["distance_walked"], []
    for _ in range(int(math.ceil(T.TRIAL_TIMEOUT_S / env.frame_dt))):
        out = brain.step(obs, info)
        rows.append((out["steering"], *nearest(env)))
        obs, _, terminated, _, info = env.step(T._act(out["steering"]))
        if info["collision"]:
            return rows, contacts(env), "collision"
        if terminated:
            return rows, [], "fallen"
        if info["distance_walked"] - d0 >= T.TRIAL_PATH_M:
            return rows, [], "success"
    return rows, [], "timeout"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("index", type=int, nargs="+", help="trial indices of bioavoid run")
    ap.add_argument("--seed", type=int, default=0, help="bioavoid run's --seed (0)")
    ap.add_argument(
        "--perception", default="nearness", help="grey | grey-derotated | nearness (nearness)"
    )
    args = ap.parse_args()
    for index in args.index:
        rows, touching, outcome = replay(index, args.seed, args.perception)
        steering = np.array([r[0] for r in rows])
        turning = np.flatnonzero(np.abs(steering) >= 0.4)
        if turning.size == 0:
            print(f"trial {index}: {outcome} {touching}; never turned", flush=True)
            continue
        end = int(turning[-1])
        first = end
        while (
            first > 0
            and abs(steering[first - 1]) >= 0.4
            and (np.sign(steering[first - 1]) == np.sign(steering[end]))
        ):
            first -= 1
        side = "right" if steering[end] > 0 else "left"
        _, n0, d0, b0 = rows[first]
        _, n1, d1, b1 = rows[-1]
        print(f"trial {index}: {outcome} {touching}; last turn {side}, frames {first}-{end} "
              f"({(end - first + 1) * FRAME_DT:.1f} s); at its start nearest {n0} {d0:.2f} m "
              f"bearing {b0:+.0f} deg; at the end {n1} {d1:.2f} m bearing {b1:+.0f} deg",
              flush=True)  # fmt: skip


if __name__ == "__main__":
    main()
