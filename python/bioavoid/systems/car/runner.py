"""Seed 003's experiments (``bioavoid run car``), on a process pool:

1. **replay**: the authors' weights, greedy, on their five figure scenarios with the
   ``authors`` preset (1000-step limit, as their replay script), and on the
   perpendicular start ``static_180_goal_right`` (circling, the "local minimum");
2. **policies**: greedy, on ``starts`` seeded random scenarios of each condition
   (:func:`~bioavoid.systems.car.scenario.random_scenario`, scenario seeds from
   :data:`~bioavoid.systems.car.evaluation.EVALUATION_SEED0`, none trained on):
   bioavoid's policies (recipe ``bioavoid``, the ``paper`` preset), the policies
   trained from scratch with the authors' recipe, and the authors' two weight files;
   a recipe's seeds pooled;
3. **engine_transfer**: bioavoid's policies on the ``mujoco`` engine, the same starts;
4. **env_steps_per_s**: each engine's env steps per second, in this run.

Writes ``results.json``, ``outcomes.csv`` (one row an episode), ``replay.png``
(Figs. 4–7), ``trajectories.png`` and ``trajectories_mujoco.png`` (the first starts
of each condition), ``learning_curves_<recipe>.png`` (from the manifests) and, with
``video``, ``car_static.mp4``.
"""

from __future__ import annotations

import csv
import json
import os
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from bioavoid.evaluation.report import json_default, mp4_writer
from bioavoid.systems.car.protocol import PAPER, REPLAYS, TARGETS, RunConfig
from bioavoid.systems.car.train import manifest_name

__all__ = ["RECIPE_ENV", "format_table", "run_experiment"]

#: The env settings a recipe's policies were trained with (and are evaluated in).
RECIPE_ENV: dict[str, dict[str, Any]] = {
    "bioavoid": {"preset": "paper", "state": "steering", "reward": "distance"},
    "authors": {"preset": "authors", "state": "authors", "reward": "heading"},
}
#: The recipes evaluated, in the report's order, and the authors' own weight files.
RECIPES = ("bioavoid", "authors")
AUTHORS_WEIGHTS = ("static_starting", "dynamic_obs")
#: The starts of each condition drawn in the trajectory plots.
PLOTTED = 4
#: The perpendicular start of spec 003 §6 (circles until the timeout).
PERPENDICULAR = "static_180_goal_right"


@dataclass(frozen=True)
class Job:
    """One evaluation: a policy (``label``, its seed and state_dict) on ``starts``
    random scenarios of ``condition`` on ``engine``."""

    label: str
    seed: int
    state: dict[str, Any]
    condition: str
    engine: str
    env_kwargs: dict[str, Any]
    starts: int
    eval_seed: int
    kept: int = PLOTTED


def run_job(job: Job) -> dict[str, Any]:
    """Evaluate one job; its counts, each episode's outcome and steps, and the
    first ``kept`` episodes' paths and final obstacles."""
    from bioavoid._lstm import Lstm
    from bioavoid.systems.car.evaluation import evaluate_policy, is_circling

    t = time.perf_counter()
    lstm = Lstm.from_state_dict({k: np.asarray(v) for k, v in job.state.items()}, "softmax")
    counts, infos = evaluate_policy(lstm, job.condition, n=job.starts, seed=job.eval_seed,
                                    engine=job.engine, env_kwargs=job.env_kwargs)  # fmt: skip
    return {
        "label": job.label,
        "seed": job.seed,
        "condition": job.condition,
        "engine": job.engine,
        "counts": counts,
        "episodes": [
            {
                "start": k,
                "outcome": i["outcome"],
                "steps": int(i["step"]),
                "circling": is_circling(i["path"]),
                "contacts": int(i.get("contacts", 0)),
            }
            for k, i in enumerate(infos)
        ],  # fmt: skip
        "kept": [(i["path"], i["outcome"], i["obstacles"]) for i in infos[: job.kept]],
        "wall_s": time.perf_counter() - t,
        "steps": int(sum(i["step"] for i in infos)),
    }


def _replay(name: str, weights: str, time_limit: int = 1000) -> dict[str, Any]:
    from bioavoid.systems.car.env import CarEnv
    from bioavoid.systems.car.evaluation import is_circling
    from bioavoid.systems.car.policy import authors_policy
    from bioavoid.systems.car.reinforce import batched_rollout

    env = CarEnv(scenario=name, preset="authors", time_limit=time_limit)
    lstm = authors_policy(weights)
    _, _, rewards, infos = batched_rollout([env], lstm, None, np.ones(lstm.input_size))
    info = infos[0]
    return {
        "weights": weights,
        "outcome": info["outcome"],
        "steps": len(rewards[0]),
        "return": round(float(sum(rewards[0])), 3),
        "circling": is_circling(info["path"]),
        "path": info["path"],
        "obstacles": info["obstacles"],
        "scenario": env.scenario,
    }


def _as_listed(name: str, r: dict[str, Any]) -> bool:
    _, outcome, steps, tol = REPLAYS[name]
    if outcome == "not goal":
        return bool(r["outcome"] != "goal")
    return bool(r["outcome"] == outcome and steps is not None and abs(r["steps"] - steps) <= tol)


def _load_manifest(folder: Path, recipe: str) -> dict[str, Any] | None:
    path = folder / manifest_name(recipe)
    if not path.is_file():
        return None
    with open(path) as fh:
        manifest: dict[str, Any] = json.load(fh)
    return manifest


def _policy_state(folder: Path, record: dict[str, Any]) -> dict[str, Any]:
    from bioavoid._lstm import Lstm

    path = folder / record["file"]
    if not path.is_file():
        raise FileNotFoundError(
            f"policies: {path} is listed in the manifest but missing; regenerate it with "
            "`bioavoid train car --config recipes/<recipe>.toml --out DIR --weights DIR`"
        )
    return {k: np.asarray(v) for k, v in Lstm.load(path).state_dict().items()}


def _steps_per_s(engine: str, seconds: float = 0.5) -> float:
    """Env steps per second of one env on ``engine`` with a fixed steering, reset at
    each episode's end (the authors' static-obstacle scenario, ``paper`` preset)."""
    from bioavoid.systems.car.env import CarEnv

    cls: Any = CarEnv
    if engine == "mujoco":
        from bioavoid.systems.car.mujoco_env import CarMujocoEnv

        cls = CarMujocoEnv
    env = cls(scenario="static_obstacle", preset="paper", time_limit=250)
    env.reset()
    action = np.array([0.2], np.float32)
    n = 0
    t = time.perf_counter()
    while time.perf_counter() - t < seconds:
        for _ in range(50):
            _, _, term, trunc, _ = env.step(action)
            n += 1
            if term or trunc:
                env.reset()
    rate = n / (time.perf_counter() - t)
    env.close()
    return rate


def _pool(counts: list[dict[str, Any]]) -> dict[str, Any]:
    """One block of outcome counts from several seeds' (the goal share's Wilson
    interval over the pooled episodes), with the goals of each seed."""
    from bioavoid.evaluation.stats import wilson_interval

    n = sum(c["n"] for c in counts)
    out: dict[str, Any] = {"n": n}
    for k in ("goal", "collision", "timeout", "circling"):
        out[k] = sum(c[k] for c in counts)
    lo, hi = wilson_interval(out["goal"], n)
    out["goal_share"] = out["goal"] / n
    out["goal_ci95"] = [lo, hi]
    out["goal_by_seed"] = [c["goal"] for c in counts]
    return out


def run_experiment(
    config: RunConfig, out: Path, *, workers: int | None = None, progress: bool = True
) -> dict[str, Any]:
    """Every evaluation of ``config``; writes the report folder ``out`` and returns
    the results."""
    from tqdm import tqdm

    from bioavoid.evaluation.parallel import imap_unordered
    from bioavoid.systems.car.policy import authors_policy
    from bioavoid.systems.car.scenario import CONDITIONS

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    started = time.perf_counter()
    from bioavoid.systems.car.policy import shipped_folder

    folder = Path(config.policies) if config.policies else shipped_folder()
    manifests = {r: _load_manifest(folder, r) for r in RECIPES}
    if all(m is None for m in manifests.values()):
        raise FileNotFoundError(
            f"policies: no {manifest_name('<recipe>')} in {folder}; train policies with "
            "`bioavoid train car --config recipes/bioavoid.toml --out DIR --weights DIR`"
        )
    jobs: list[Job] = []
    for recipe, manifest in manifests.items():
        if manifest is None:
            continue
        kwargs = {**RECIPE_ENV[recipe], "time_limit": config.time_limit}
        for record in manifest["policies"]:
            state = _policy_state(folder, record)
            engines = ["kinematic"] + (["mujoco"] if config.mujoco and recipe == "bioavoid" else [])
            for engine in engines:
                for c in CONDITIONS:
                    jobs.append(Job(recipe, record["seed"], state, c, engine, kwargs,
                                    config.starts, config.seed))  # fmt: skip
    for weights in AUTHORS_WEIGHTS:
        state = {k: np.asarray(v) for k, v in authors_policy(weights).state_dict().items()}
        kwargs = {**RECIPE_ENV["authors"], "time_limit": config.time_limit}
        for c in CONDITIONS:
            jobs.append(Job(f"authors_{weights}", 0, state, c, "kinematic", kwargs,
                            config.starts, config.seed))  # fmt: skip
    # The slow (MuJoCo) jobs first, so that the pool's two workers finish together.
    jobs.sort(key=lambda j: j.engine != "mujoco")
    n_workers = max(1, min(workers or os.cpu_count() or 1, len(jobs)))
    bar = tqdm(total=len(jobs) + len(REPLAYS) + 1, desc="car", unit="job", disable=not progress)
    replay: dict[str, Any] = {}
    for name, (weights, *_rest) in REPLAYS.items():
        replay[name] = _replay(name, weights)
        replay[name]["as_listed"] = _as_listed(name, replay[name])
        bar.update(1)
    perpendicular = _replay(PERPENDICULAR, "static_starting")
    bar.update(1)
    results_list: list[dict[str, Any]] = []
    for r in imap_unordered(run_job, jobs, n_workers):
        results_list.append(r)
        bar.update(1)
    bar.close()
    results_list.sort(key=lambda r: (r["engine"], r["label"], r["seed"],
                                     CONDITIONS.index(r["condition"])))  # fmt: skip
    policies: dict[str, dict[str, Any]] = {}
    transfer: dict[str, dict[str, Any]] = {}
    for label in dict.fromkeys(r["label"] for r in results_list):
        for engine, target in (("kinematic", policies), ("mujoco", transfer)):
            rows = [r for r in results_list if r["label"] == label and r["engine"] == engine]
            if rows:
                target[label] = {c: _pool([r["counts"] for r in rows if r["condition"] == c])
                                 for c in CONDITIONS}  # fmt: skip
    if "mujoco" in {r["engine"] for r in results_list}:
        for label, blocks in transfer.items():
            for c in CONDITIONS:
                blocks[c]["chassis_contact_episodes"] = sum(
                    e["contacts"] > 0 for r in results_list if r["engine"] == "mujoco"
                    and r["label"] == label and r["condition"] == c for e in r["episodes"]
                )  # fmt: skip
    training: dict[str, Any] = {}
    for recipe, manifest in manifests.items():
        if manifest is None:
            continue
        checks = [p["check"] for p in manifest["policies"]]
        training[recipe] = {
            "scenario": checks[0]["scenario"] if checks else None,
            "seeds_goal": sum(c["outcome"] == "goal" for c in checks),
            "n_seeds": len(checks),
            "checks": checks,
            "episodes": [p["episodes"] for p in manifest["policies"]],
            "seconds": [p["seconds"] for p in manifest["policies"]],
            "recipe": manifest["recipe"],
        }
    steps_per_s = {"kinematic": round(_steps_per_s("kinematic"))}
    if config.mujoco:
        steps_per_s["mujoco"] = round(_steps_per_s("mujoco"))
    files: dict[str, str] = {}
    csv_path = out / "outcomes.csv"
    with open(csv_path, "w", newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow(["policy", "seed", "engine", "condition", "start", "outcome", "steps",
                         "circling", "contacts"])  # fmt: skip
        for r in results_list:
            head = [r["label"], r["seed"], r["engine"], r["condition"]]
            for e in r["episodes"]:
                writer.writerow([*head, e["start"], e["outcome"], e["steps"],
                                 int(e["circling"]), e["contacts"]])  # fmt: skip
    files["outcomes.csv"] = str(csv_path)
    if config.video and manifests["bioavoid"] is not None:
        video = out / "car_static.mp4"
        record = manifests["bioavoid"]["policies"][0]
        _video(_policy_state(folder, record), config, video)
        files["car_static.mp4"] = str(video)
    if config.plots:
        files.update(_plots(config, out, replay, perpendicular, results_list, manifests))
    wall = time.perf_counter() - started
    slim = {k: {f: v for f, v in r.items() if f not in ("path", "obstacles", "scenario")}
            for k, r in replay.items()}  # fmt: skip
    results: dict[str, Any] = {
        "paper": PAPER,
        "targets": TARGETS,
        "config": {k: getattr(config, k) for k in config.__dataclass_fields__},
        "policy_folder": "shipped" if config.policies is None else str(folder),
        "replay": slim,
        "perpendicular": {PERPENDICULAR: {f: v for f, v in perpendicular.items()
                                          if f not in ("path", "obstacles", "scenario")}},
        "policies": policies,
        "engine_transfer": {"mujoco": transfer} if transfer else {},
        "training": training,
        "env_steps_per_s": steps_per_s,
        "timing": {"wall_s": round(wall, 2), "workers": n_workers, "jobs": len(jobs)},
        "files": files,
    }  # fmt: skip
    path = out / "results.json"
    files["results.json"] = str(path)
    with open(path, "w") as fh:
        json.dump(results, fh, indent=1, default=json_default)
    return results


def _plots(config: RunConfig, out: Path, replay: dict[str, Any], perpendicular: dict[str, Any],
           results_list: list[dict[str, Any]],
           manifests: dict[str, dict[str, Any] | None]) -> dict[str, str]:  # fmt: skip
    from bioavoid.systems.car.evaluation import EVALUATION_SEED0
    from bioavoid.systems.car.plots import plot_learning_curves, plot_trajectories
    from bioavoid.systems.car.scenario import random_scenario

    files: dict[str, str] = {}
    panels = [
        {"title": f"{name} ({r['weights']}): {r['outcome']} in {r['steps']} steps",
         "runs": [(r["path"], r["outcome"], r["obstacles"], r["scenario"])]}
        for name, r in [*replay.items(), (PERPENDICULAR, perpendicular)]
    ]  # fmt: skip
    png = out / "replay.png"
    plot_trajectories(panels, png)
    files["replay.png"] = str(png)
    for engine, name in (("kinematic", "trajectories.png"), ("mujoco", "trajectories_mujoco.png")):
        rows = [r for r in results_list if r["engine"] == engine and r["label"] == "bioavoid"
                and r["seed"] == 0]  # fmt: skip
        if not rows:
            continue
        panels = []
        for r in rows:
            for k, (path, outcome, obstacles) in enumerate(r["kept"]):
                seed = EVALUATION_SEED0 + 1000 * config.seed + k
                panels.append({
                    "title": f"{r['condition']} start {k}: {outcome} in {len(path) - 1} steps",
                    "runs": [(path, outcome, obstacles, random_scenario(r["condition"], seed))],
                })  # fmt: skip
        png = out / name
        plot_trajectories(panels, png, columns=PLOTTED)
        files[name] = str(png)
    for recipe, m in manifests.items():
        if m is None:
            continue
        png = out / f"learning_curves_{recipe}.png"
        plot_learning_curves(m["policies"], png, title=f"car, recipe {recipe} "
                             f"(return and goal share per 100 episodes)")  # fmt: skip
        files[png.name] = str(png)
    return files


def _video(state: dict[str, Any], config: RunConfig, path: Path) -> None:
    """The greedy policy on the first static start on the MuJoCo engine, the overview
    camera at the control rate (10 fps, real time) as an mp4."""
    import cv2

    from bioavoid._lstm import Lstm
    from bioavoid.systems.car.evaluation import EVALUATION_SEED0
    from bioavoid.systems.car.mujoco_env import CarMujocoEnv
    from bioavoid.systems.car.policy import WindowPolicy
    from bioavoid.systems.car.scenario import random_scenario

    scenario = random_scenario("static", EVALUATION_SEED0 + 1000 * config.seed)
    env = CarMujocoEnv("rgb_array", scenario=scenario, time_limit=config.time_limit,
                       **RECIPE_ENV["bioavoid"])  # fmt: skip
    policy = WindowPolicy(Lstm.from_state_dict(state, "softmax"))
    obs, _ = env.reset()

    def render() -> npt.NDArray[np.uint8]:
        frame = env.render()
        if frame is None:  # render_mode is "rgb_array"
            raise RuntimeError("render: the MuJoCo engine returned no frame")
        return frame

    frame = render()
    writer = mp4_writer(path, 10.0, frame.shape[1], frame.shape[0])
    try:
        while True:
            writer.write(cv2.cvtColor(frame, cv2.COLOR_RGB2BGR))
            p_left, p_right = policy.step(obs)
            obs, _, terminated, truncated, _ = env.step(np.array([p_left - p_right], np.float32))
            frame = render()
            if terminated or truncated:
                writer.write(cv2.cvtColor(frame, cv2.COLOR_RGB2BGR))
                break
    finally:
        writer.release()
        env.close()


def _pct(block: dict[str, Any]) -> str:
    lo, hi = block["goal_ci95"]
    return f"{100 * block['goal_share']:.0f} % [{100 * lo:.0f}–{100 * hi:.0f}]"


def format_table(results: dict[str, Any]) -> str:
    """This run's numbers: the replays, then a policy and engine a row."""
    lines = ["replay (authors' weights, authors preset):"]
    for name, r in results["replay"].items():
        mark = "as listed" if r["as_listed"] else "NOT as listed"
        lines.append(f"  {name:<30} {r['outcome']:<9} {r['steps']:>4} steps  ({mark})")
    for name, r in results["perpendicular"].items():
        lines.append(f"  {name:<30} {r['outcome']:<9} {r['steps']:>4} steps  "
                     f"circling {r['circling']}")  # fmt: skip
    rows = [("policy", "engine", "condition", "n", "goal [95 % CI]", "collision", "timeout",
             "circling")]  # fmt: skip
    blocks = [("kinematic", results["policies"])]
    blocks += [(e, p) for e, p in results.get("engine_transfer", {}).items()]
    for engine, policies in blocks:
        for label, by_condition in policies.items():
            for c, b in by_condition.items():
                rows.append((label, engine, c, str(b["n"]), _pct(b), str(b["collision"]),
                             str(b["timeout"]), str(b["circling"])))  # fmt: skip
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    lines += ["  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)) for r in rows]
    for recipe, t in results.get("training", {}).items():
        lines.append(f"training {recipe}: greedy goal on {t['scenario']} for "
                     f"{t['seeds_goal']}/{t['n_seeds']} seeds")  # fmt: skip
    sps = results["env_steps_per_s"]
    lines.append("env steps/s: " + ", ".join(f"{k} {v:,}" for k, v in sps.items()))
    tm = results["timing"]
    lines.append(f"{tm['jobs']} evaluation jobs in {tm['wall_s']:.0f} s ({tm['workers']} workers)")
    return "\n".join(lines)
