"""``CarEnv``: seed 003's car on the kinematic engine (:class:`bioavoid.CarSim`), in a
scenario of the authors' format, with the authors' state vector and reward.

The MuJoCo engine (same observation and action) derives from the shared base env;
this one has no MuJoCo model and renders nothing.
"""

from __future__ import annotations

import math
from importlib import resources
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import numpy.typing as npt
from gymnasium import spaces
from gymnasium.error import ResetNeeded

from bioavoid._core import CarSim
from bioavoid.systems.car.scenario import CONDITIONS, Scenario, load_scenario, random_scenario

__all__ = [
    "AUTHORS_SCENARIOS",
    "GOAL_REWARD",
    "COLLISION_REWARD",
    "DISTANCE_SCALE",
    "REWARDS",
    "STATES",
    "TIMEOUT_REWARD",
    "CLEARANCE_PENALTY",
    "clearance_shortfall",
    "CarEnv",
    "authors_scenario",
    "make_car_env",
]

#: The +10, −10 and −10 of spec 003 §4 (goal, collision, timeout).
GOAL_REWARD = 10.0
COLLISION_REWARD = -10.0
TIMEOUT_REWARD = -10.0
#: Reward per metre of approach to the goal of ``reward="distance"`` (the report's
#: "scaled value of change in distance from goal", spec 003 §4 term 3; the scale is
#: unstated): a 50 m approach earns +10, as much as the goal itself.
DISTANCE_SCALE = 0.2
#: The clearance penalty per step at the collision range (``clearance_m``).
CLEARANCE_PENALTY = 0.1


def clearance_shortfall(min_range: float, clearance_m: float) -> float:
    """How far inside ``clearance_m`` the nearest range is, as a share of the band
    between ``clearance_m`` and the collision range: 0 outside, 1 at the collision
    range."""
    band = clearance_m - CarSim.COLLISION_RANGE
    return min(1.0, max(0.0, (clearance_m - min_range) / band))


#: Scale of the LIDAR entries of the state (ranges / 15 m, spec 003 §2).
_RANGE = 15.0


def authors_scenario(name: str) -> Scenario:
    """One of the authors' scenario files (``authors/config/<name>.yaml``)."""
    path = Path(str(resources.files("bioavoid") / "systems" / "car" / "authors" / "config"))
    files = sorted(p.stem for p in path.glob("*.yaml"))
    if name not in files:
        raise ValueError(f"name: expected one of {files}, got {name!r}")
    return load_scenario(path / f"{name}.yaml")


#: The state vectors ``state`` chooses between (Observation Space).
STATES = ("authors", "clean", "steering")
#: The shaping terms ``reward`` chooses between (spec 003 §4, pitfall P5).
REWARDS = ("heading", "distance")

AUTHORS_SCENARIOS = (
    "ex_static_no_obs_success",
    "ex_static_obs_success",
    "ex_static_obs_fail",
    "ex_dynamic_obstacle_success",
    "ex_dynamic_obstacle_fail",
)


class CarEnv(gym.Env[npt.NDArray[np.float32], npt.NDArray[np.float32]]):
    """Seed 003's Ackermann car (eq. (1)) with an 18-beam LIDAR, driving to a goal in
    a scenario (:mod:`bioavoid.systems.car.scenario`), on the kinematic engine.

    ## Action Space
    ``Box(-1, 1, (1,), float32)``: the steering rate as a fraction of φ̇_max = 50°/s,
    the authors' P(L) − P(R) (spec 003 §3). Outside [−1, 1] or not finite raises
    ``ValueError``; it is not clipped.

    ## Observation Space
    ``Box(-inf, inf, (23,), float32)``, spec 003 §2: the 18 LIDAR ranges / 15 m (beam
    0 ahead, counter-clockwise, beam 17 repeating beam 0), the distance (m) and angle
    (degrees) to the goal, x, y (m) and θ (rad, [0, 2π)). With ``state="authors"`` the
    goal terms are the authors' code's: from the pose before the last step (one step
    stale) and the angle in (−360°, 180°] (unwrapped below −180°), which their trained
    policies expect; ``state="clean"`` takes them from the current pose and wraps the
    angle into (−180°, 180°]. ``state="steering"`` is ``"clean"`` with the last three
    entries, the absolute pose (which ties a policy to places in one arena), replaced
    by what a car knows of itself and its goal: the steering angle φ / φ_max and the
    sine and cosine of the goal's angle (continuous where the angle jumps at ±180°);
    the steering command is a rate, and without φ a policy cannot tell a straight
    course from a turn within its window.

    ## Rewards
    Spec 003 §4 (the authors' code): +10 when the goal is within 2 m, −10 when a LIDAR
    range is ≤ 2 m (a "collision"), −10 instead of the step's reward at the last step
    of ``time_limit`` without the goal, and otherwise a goal term plus the obstacle
    term (0.1 · the Gaussian-weighted change of the front ranges,
    :meth:`~bioavoid.CarSim.obstacle_term`). The goal term: with
    ``reward="heading"`` the code's (+0.01·|φ̇| when turning towards the goal,
    −0.03·|φ̇| away, :meth:`bioavoid.CarSim.heading_term`); with ``"distance"`` the
    report's, :data:`DISTANCE_SCALE` times the step's decrease of the goal distance
    (m, from the current poses: no lag). With ``clearance_m`` (bioavoid's, not the
    report's) a step whose nearest range is inside ``clearance_m`` also costs up to
    :data:`CLEARANCE_PENALTY`, in proportion to :func:`clearance_shortfall`: a
    signal before the collision's −10 that the car is cutting it close.

    ## Episode End
    Terminated at the goal or a collision; truncated after ``time_limit`` steps (the
    authors' 250 in training, 1000 in their replays): the env truncates by itself,
    since the timeout's −10 is part of its reward.

    ## Info
    ``outcome`` ("goal", "collision", "timeout" or None while running), ``pose`` (x,
    y, θ), ``speed``, ``steer_rate`` (rad/s applied), ``min_range`` (m),
    ``goal_distance`` (m, current pose), ``step``, ``scenario`` (its name: a random
    one's is ``<condition>-<scenario seed>``).

    ## Arguments
    - ``scenario``: a :class:`~bioavoid.systems.car.scenario.Scenario`, the name of
      one of the authors' files (``"ex_static_no_obs_success"``, the report's Fig. 4),
      or a condition, ``"open"``, ``"static"`` or ``"moving"``: each reset then draws
      a random scenario of it (:func:`~bioavoid.systems.car.scenario.random_scenario`
      with a scenario seed from the env's ``np_random``, so ``reset(seed=s)`` repeats
      it).
    - ``preset``: ``"authors"`` (their code: speed rising 7 m/s² to 20 m/s, steering
      rate applied with dt twice) or ``"paper"`` (the report: constant speed, 50°/s;
      a car that starts at rest is given the report's speed, ``paper_speed``).
    - ``state``: ``"authors"``, ``"clean"`` or ``"steering"`` (Observation Space);
      default ``"authors"`` with the ``authors`` preset, ``"clean"`` with ``paper``.
    - ``reward``: ``"heading"`` (the code's, default) or ``"distance"`` (Rewards).
    - ``clearance_m``: None (no clearance penalty) or a range in metres above 2.
    - ``time_limit``: 250.
    """

    metadata: dict[str, Any] = {"render_modes": [], "render_fps": 10}

    def __init__(
        self,
        render_mode: str | None = None,
        *,
        scenario: Scenario | str = "ex_static_no_obs_success",
        preset: str = "authors",
        state: str | None = None,
        time_limit: int = 250,
        paper_speed: float = 5.0,
        reward: str = "heading",
        clearance_m: float | None = None,
    ) -> None:
        if render_mode is not None:
            raise ValueError(
                f"render_mode: the kinematic engine renders nothing, got {render_mode!r}"
            )
        self.render_mode = None
        self._setup_task(scenario, preset, state, time_limit, paper_speed, reward, clearance_m)

    def _setup_task(
        self,
        scenario: Scenario | str,
        preset: str,
        state: str | None,
        time_limit: int,
        paper_speed: float,
        reward: str = "heading",
        clearance_m: float | None = None,
    ) -> None:
        """Check the task's arguments and build the kinematics (:class:`CarSim`): the
        car and the obstacles' motion of both engines."""
        if reward not in REWARDS:
            raise ValueError(f"reward: expected one of {REWARDS}, got {reward!r}")
        self.reward_mode = reward
        if clearance_m is not None and not (
            math.isfinite(clearance_m) and clearance_m > CarSim.COLLISION_RANGE
        ):
            raise ValueError(
                f"clearance_m: must be > {CarSim.COLLISION_RANGE} m (the collision range), "
                f"got {clearance_m}"
            )
        self.clearance_m = clearance_m
        if preset not in ("authors", "paper"):
            raise ValueError(f"preset: expected 'authors' or 'paper', got {preset!r}")
        state = ("authors" if preset == "authors" else "clean") if state is None else state
        if state not in STATES:
            raise ValueError(f"state: expected one of {STATES}, got {state!r}")
        if isinstance(time_limit, bool) or not isinstance(time_limit, int) or time_limit < 1:
            raise ValueError(f"time_limit: expected an integer >= 1, got {time_limit!r}")
        if not (math.isfinite(paper_speed) and paper_speed > 0):
            raise ValueError(f"paper_speed: must be > 0, got {paper_speed}")
        self.preset, self.state_mode, self.time_limit = preset, state, time_limit
        self._paper_speed = paper_speed
        #: The condition a reset draws a random scenario of (None: a fixed scenario).
        self.condition = scenario if isinstance(scenario, str) and scenario in CONDITIONS else None
        if self.condition is not None:
            first = random_scenario(self.condition, 0)
        else:
            first = authors_scenario(scenario) if isinstance(scenario, str) else scenario
        if not isinstance(first, Scenario):
            raise TypeError(
                f"scenario: expected a Scenario or a name, got {type(scenario).__name__}"
            )
        self._load_scenario(first)
        self.observation_space = spaces.Box(-np.inf, np.inf, (23,), np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, (1,), np.float32)
        self._steps = -1

    def _load_scenario(self, scenario: Scenario) -> None:
        """Build the kinematics (:class:`CarSim`) of ``scenario``."""
        self.scenario = scenario
        s = self.scenario
        a = s.area
        obstacles = np.array(
            [[o.centroid_x, o.centroid_y, o.dx, o.dy, math.radians(o.orientation), o.velocity_x,
              o.velocity_y, o.acc_x, o.acc_y] for o in s.obstacles], dtype=np.float64,
        ).reshape(-1, 9)  # fmt: skip
        v0 = s.robot.velocity
        if self.preset == "paper" and v0 == 0:
            v0 = self._paper_speed  # "the robot is provided with a constant velocity"
        self._start = np.array(
            [s.robot.centroid_x, s.robot.centroid_y, math.radians(s.robot.orientation), v0]
        )
        self._sim_args: tuple[npt.NDArray[np.float64], dict[str, Any]] = (
            obstacles,
            {
                "start": self._start,
                "preset": self.preset,
                "arena": (a.x_min, a.x_max, a.y_min, a.y_max),
                "walls": False,  # the scenario lists its walls among the obstacles
            },
        )
        self.sim = self._new_sim()
        self._commands: list[float] = []
        self.goal = s.goal
        self._max_steer = float(self.sim.params["max_steer"])
        self._ranges = self.sim.ranges.copy()

    def _scan(self) -> npt.NDArray[np.float64]:
        """The LIDAR ranges (m) for the kinematics' current state: the exact ray cast
        of :class:`CarSim` (the MuJoCo engine reads its rangefinders instead)."""
        ranges: npt.NDArray[np.float64] = self.sim.ranges.copy()
        return ranges

    def _goal_terms(self, pose: npt.NDArray[np.float64]) -> tuple[float, float]:
        x, y, theta = float(pose[0]), float(pose[1]), float(pose[2])
        distance = math.hypot(self.goal[0] - x, self.goal[1] - y)
        angle = CarSim.goal_bearing(x, y, theta, self.goal)
        if self.state_mode != "authors":
            angle = (angle + 180.0) % 360.0 - 180.0
            angle = 180.0 if angle == -180.0 else angle
        return distance, angle

    def _observe(self) -> npt.NDArray[np.float32]:
        pose = self._old if self.state_mode == "authors" else self.sim.state
        distance, angle = self._goal_terms(pose)
        st = self.sim.state
        if self.state_mode == "steering":
            a = math.radians(angle)
            tail = [st[3] / self._max_steer, math.sin(a), math.cos(a)]
        else:
            tail = [st[0], st[1], st[2]]
        return np.concatenate([self._ranges / _RANGE, [distance, angle], tail]).astype(np.float32)

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[npt.NDArray[np.float32], dict[str, Any]]:
        super().reset(seed=seed)
        if options:
            raise ValueError(f"options: unknown keys {sorted(options)}")
        if self.condition is not None:
            self._load_scenario(
                random_scenario(self.condition, int(self.np_random.integers(0, 2**31)))
            )
        self.sim.reset()
        self._commands = []
        # The authors' reset: one car update with no steering and no acceleration, the
        # saved "old" state being the start (spec 003 §2).
        self._old = self.sim.state.copy()
        self.sim.update_car(0.0, 0.0)
        self._steps = 0
        self._ranges = self._scan()
        return self._observe(), self._info(None, 0.0)

    def step(
        self, action: npt.ArrayLike
    ) -> tuple[npt.NDArray[np.float32], float, bool, bool, dict[str, Any]]:
        if self._steps < 0:
            raise ResetNeeded("step: call reset() before the first step")
        a = np.asarray(action, dtype=np.float64).reshape(-1)
        if a.shape != (1,) or not np.isfinite(a[0]) or abs(a[0]) > 1.0:
            raise ValueError(f"action: expected one steering fraction in [-1, 1], got {action!r}")
        old_pose = self.sim.state.copy()
        old_ranges = self._ranges
        alpha_old = self._goal_terms(self._old if self.state_mode == "authors" else old_pose)[1]
        rate = self.sim.step(float(a[0]))
        self._commands.append(float(a[0]))
        self._old = old_pose
        self._steps += 1
        st = self.sim.state
        goal_distance = math.hypot(self.goal[0] - st[0], self.goal[1] - st[1])
        ranges = self._ranges = self._scan()
        outcome = None
        if goal_distance <= CarSim.GOAL_RADIUS:
            reward, outcome = GOAL_REWARD, "goal"
        elif ranges.min() <= CarSim.COLLISION_RANGE:
            reward, outcome = COLLISION_REWARD, "collision"
        else:
            if self.reward_mode == "heading":
                goal_term = CarSim.heading_term(alpha_old, rate)
            else:
                old_distance = math.hypot(self.goal[0] - old_pose[0], self.goal[1] - old_pose[1])
                goal_term = DISTANCE_SCALE * (old_distance - goal_distance)
            reward = goal_term + CarSim.obstacle_term(old_ranges, ranges)
            if self.clearance_m is not None:
                reward -= CLEARANCE_PENALTY * clearance_shortfall(
                    float(ranges.min()), self.clearance_m
                )
        truncated = outcome is None and self._steps >= self.time_limit
        if truncated:
            reward, outcome = TIMEOUT_REWARD, "timeout"
        return (
            self._observe(),
            float(reward),
            outcome in ("goal", "collision"),
            truncated,
            self._info(outcome, rate),
        )

    # -- pickling ----------------------------------------------------------------
    # A CarSim does not pickle: the copy builds its own from the scenario and drives
    # it through the episode's commands again, which the kinematics repeat exactly.
    def __getstate__(self) -> dict[str, Any]:
        state = self.__dict__.copy()
        state["sim"] = None
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)
        self._rebuild_sim()

    def _new_sim(self) -> CarSim:
        return CarSim(self._sim_args[0], **self._sim_args[1])

    def _rebuild_sim(self) -> None:
        self.sim = self._new_sim()
        if self._steps >= 0:
            self.sim.update_car(0.0, 0.0)
            for command in self._commands:
                self.sim.step(command)

    def _info(self, outcome: str | None, rate: float) -> dict[str, Any]:
        st = self.sim.state
        return {
            "outcome": outcome,
            "pose": st[:3].copy(),
            "speed": float(st[4]),
            "steer_rate": rate,
            "min_range": float(self._ranges.min()),
            "goal_distance": math.hypot(self.goal[0] - st[0], self.goal[1] - st[1]),
            "step": self._steps,
            "scenario": self.scenario.name,
        }


#: The engines :func:`make_car_env` builds on.
ENGINES = ("kinematic", "mujoco")


def make_car_env(
    render_mode: str | None = None, *, engine: str = "kinematic", **kwargs: Any
) -> CarEnv:
    """``bioavoid/CarArena-v0``'s entry point: a :class:`CarEnv` (``engine=
    "kinematic"``) or a :class:`~bioavoid.systems.car.mujoco_env.CarMujocoEnv`
    (``"mujoco"``, which renders), with the env's other arguments."""
    if engine not in ENGINES:
        raise ValueError(f"engine: expected one of {ENGINES}, got {engine!r}")
    if engine == "mujoco":
        from bioavoid.systems.car.mujoco_env import CarMujocoEnv

        return CarMujocoEnv(render_mode, **kwargs)
    return CarEnv(render_mode, **kwargs)


# The registered id's documentation is the env's, with the engine among its arguments.
make_car_env.__doc__ = (
    (make_car_env.__doc__ or "")
    + "\n\n    "
    + (CarEnv.__doc__ or "").replace(
        "    ## Arguments\n",
        '    ## Arguments\n    - ``engine``: ``"kinematic"`` (:class:`CarEnv`) or ``"mujoco"``.\n',
    )
)
