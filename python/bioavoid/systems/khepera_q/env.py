"""``KheperaQEnv``: seed 002's Khepera II with its IR sensors and K213 line camera in
the seed's mazes (:mod:`bioavoid.systems.khepera_q.mazes`), one step a control
period, the five actions and the reward tables of the four controllers."""

from __future__ import annotations

import math
from typing import Any

import cv2
import mujoco
import numpy as np
import numpy.typing as npt
from gymnasium import spaces
from gymnasium.error import ResetNeeded

from bioavoid._checks import integer
from bioavoid.control.fuzzy import FuzzyFusion
from bioavoid.sim.base import ArenaEnv, check_start_pose
from bioavoid.systems.khepera_q.config import (
    ACTION_WHEELS,
    ACTIONS,
    CAMERA_PIXELS,
    CAMERA_SEGMENTS,
    COLLISION_SENSORS,
    COLLISION_THRESHOLD,
    CONTROL_PERIOD_S,
    IR_MAX,
    IR_NOISE,
    SPEED_UNIT_M_S,
    WHEEL_RADIUS_M,
)
from bioavoid.systems.khepera_q.mazes import LOOKS, Maze, build_maze
from bioavoid.systems.khepera_q.robot import (
    CAMERA,
    IR_SENSORS,
    LINE_ROWS,
    ir_reading,
    khepera2_spec,
)

__all__ = [
    "MAX_EPISODE_STEPS",
    "OBSERVATIONS",
    "RANDOM_MAZES",
    "REWARDS",
    "KheperaQEnv",
    "reward",
    "segment_means",
]

#: The observations the env offers (``observation=``).
OBSERVATIONS = ("ir", "camera", "segments", "ir+segments", "fused")
#: The reward tables (seed 002 §IV; spec 002 §4 and Pitfall 1 for which is which):
#: per action (forward, turn left, turn right, rotate left, rotate right).
REWARDS: dict[str, tuple[float, ...]] = {
    "A": (0.30, 0.15, 0.15, -0.10, -0.10),  # IR obstacle avoidance
    "B": (0.05, 0.00, 0.00, -0.10, -0.10),  # IR wall following (+ the 250-600 band)
    "C": (0.30, 0.15, 0.15, -0.10, -0.10),  # camera: "designed similar to" A's
    "D": (0.50, 0.15, 0.15, -0.20, -0.20),  # IR + camera (+ the 200 bonus)
    # The naive reading of the extracted text (spec 002 Pitfall 1), an ablation:
    # obstacle avoidance with the +0.05 row, wall following with the +0.30 row.
    "A_swapped": (0.05, 0.00, 0.00, -0.10, -0.10),
    "B_swapped": (0.30, 0.15, 0.15, -0.10, -0.10),  # + the 250-600 band
}
#: The tables whose "final reward" is +1 in the 250–600 band.
BAND_TABLES = ("B", "B_swapped")
#: The collision reward, "the reward for that iteration is -10.00".
COLLISION_REWARD = -10.0
#: B: "if the reading is in between 250-600, then the final reward obtained is +1.00".
BAND = (250.0, 600.0)
BAND_REWARD = 1.0
#: D: "... exceeding 200 ... gets an additional 0.50".
BONUS_LEVEL = 200.0
BONUS = 0.5
#: Control steps ``gym.make`` allows an episode (``TimeLimit``): the evaluation's
#: 3000-step greedy run (3.2 simulated minutes).
MAX_EPISODE_STEPS = 3000
#: Maze seeds ``random_maze`` draws from.
RANDOM_MAZES = 1000
#: Physics time step (s): 32 steps a 64 ms control period.
TIMESTEP_S = 0.002
#: Physics steps at reset for the robot to settle on its wheels and skids.
SETTLE_STEPS = 50
#: Physics steps between contact checks (8 ms): a contact lasts longer.
CHUNK_STEPS = 4
#: Seconds without robot–obstacle contact before a new contact counts as another.
COLLISION_GAP = 0.5
#: Height (m) of the robot's top: obstacles above it do not count as near.
ROBOT_TOP_M = 0.045
_WHEELS = ("left_wheel", "right_wheel")
_DEFAULT_LOOK = {"ir": "plain", "camera": "striped", "segments": "striped",
                 "ir+segments": "patches", "fused": "patches"}  # fmt: skip


def segment_means(line: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """Seed 002 §IV.C: "the 64 grayscale values are divided into 8 segments, each
    containing 8 pixels. For each segment, the average grayscale value is
    calculated", left segment first."""
    a = np.asarray(line, dtype=np.float64)
    if a.shape != (CAMERA_PIXELS,):
        raise ValueError(f"line: expected {CAMERA_PIXELS} grey values, got shape {a.shape}")
    means: npt.NDArray[np.float64] = a.reshape(CAMERA_SEGMENTS, -1).mean(axis=1)
    return means


def reward(
    table: str,
    action: int,
    ir_next: npt.NDArray[np.float64],
    *,
    collided: bool,
    inputs: npt.NDArray[np.float64] | None = None,
    inputs_next: npt.NDArray[np.float64] | None = None,
    band_sensors: tuple[int, ...] = COLLISION_SENSORS,
    bonus: str = "literal",
) -> float:
    """Seed 002's reward for ``action`` under ``table`` (A–D) on reaching the state
    whose IR readings are ``ir_next``.

    - A collision gives −10 whatever the table.
    - B (and ``"B_swapped"``): +1 instead of the action's reward if a reading of
      ``band_sensors`` lies in 250–600 (bounds included; the "final reward", a
      replacement; spec 002 §4).
    - D: the action's reward plus 0.5 when fewer of the network's ``inputs`` exceed
      200 than of ``inputs_next`` (``bonus="literal"``, the seed's sentence) or, with
      ``bonus="inverted"``, when more do (fewer inputs near obstacles or dark things
      next: the reading under which the bonus rewards moving away; spec 002 Pitfall 5).
    """
    if collided:
        return COLLISION_REWARD
    r = REWARDS[table][action]
    if table in BAND_TABLES:
        band = ir_next[list(band_sensors)]
        if np.any((band >= BAND[0]) & (band <= BAND[1])):
            return BAND_REWARD
    elif table == "D":
        if inputs is None or inputs_next is None:
            raise ValueError("inputs, inputs_next: table D needs the network's inputs")
        before = int(np.sum(inputs > BONUS_LEVEL))
        after = int(np.sum(inputs_next > BONUS_LEVEL))
        if (before < after) if bonus == "literal" else (before > after):
            r += BONUS
    return float(r)


class KheperaQEnv(ArenaEnv[npt.NDArray[np.float32], np.int64]):
    """Seed 002's Khepera II (Ø 70 mm, :mod:`bioavoid.systems.khepera_q.robot`) with
    eight IR proximity sensors and the K213 linear camera, in a seeded maze
    (:mod:`bioavoid.systems.khepera_q.mazes`), learning by the seed's rewards.

    ## Action Space
    ``Discrete(5)``: the seed's five actions, forward, turn left, turn right, rotate
    left, rotate right (§IV, Fig. 3), held for one control period of 64 ms. Their
    wheel commands (Khepera units of 8 mm/s) are ``config.ACTION_WHEELS``: (5, 5),
    (2, 5), (5, 2), (−3, 3), (3, −3), a choice (the seed's Fig. 3 is lost). Wheels
    reach their speeds at once, as Webots' robots do. An action outside 0–4 or not an
    integer raises ``ValueError`` / ``TypeError``.

    ## Observation Space
    ``Box(..., float32)`` by ``observation``:

    - ``"ir"`` (8,): the IR readings ds0 … ds7 (0–1023; 1023 at the sensor's face, 0
      at 5 cm and beyond, 1 % noise: the Webots Khepera II table);
    - ``"camera"`` (64,): the K213 line, grey 0–255, left pixel first, 36° across;
    - ``"segments"`` (8,): its 8 segment means (§IV.C), left first;
    - ``"ir+segments"`` (16,): the IR readings, then the segment means;
    - ``"fused"`` (8,): the fuzzy fusion of each (ds_i, a_i) pair, 0–1023
      (:class:`bioavoid.control.fuzzy.FuzzyFusion`, §IV.D).

    ## Info
    ``ir`` (the 8 readings), ``line`` (the 64 grey values, when the camera is
    rendered: every observation but ``"ir"``, and reward table D), ``fused`` (table D
    or observation ``"fused"``), ``pose`` (x, y, yaw), ``action_name``,
    ``collision`` (the step's IR collision: a reading of ``collision_sensors`` above
    600), ``collisions`` (their count since reset), ``contacts`` (new physical
    contacts of the robot with a wall or pillar), ``nearest_obstacle`` (m, from the
    robot's centre), ``nearest_patch`` (m, to the nearest black patch; inf in a maze
    without), ``distance`` (path, m), ``time`` (s), ``maze_seed``.

    ## Rewards
    Seed 002's table ``reward`` (``REWARDS``): A (IR avoidance: +0.30, +0.15, +0.15,
    −0.10, −0.10), B (wall following: +0.05, 0, 0, −0.10, −0.10, and +1.00 instead
    when a front reading is in 250–600), C (camera: A's), D (fusion: +0.50, +0.15,
    +0.15, −0.20, −0.20, plus 0.50 by the "200" rule, ``d_bonus``); −10.00 on a
    collision (:func:`reward`). ``"A_swapped"`` and ``"B_swapped"`` are the two
    tables read the other way round (an ablation, spec 002 Pitfall 1).

    ## Episode End
    Terminated on a collision: "If a collision occurred, a negative numerical reward
    signal will be granted and the robot is reset back to its initial position"
    (§IV step (vii)); the next ``reset`` puts it back at the fixed start. The env
    never truncates by itself: registered, ``gym.make`` wraps it in ``TimeLimit`` with
    ``MAX_EPISODE_STEPS`` = 3000.

    ## Starting State
    The maze's fixed start (``mazes.START``, the south-west corner heading east),
    moved by a uniform jitter of up to ``start_jitter_m`` and ``start_jitter_deg``
    (default none: the seed's start is fixed) from the env's seeded generator, which
    also draws the IR noise. With ``random_maze=True`` each reset draws the maze seed
    (one of ``RANDOM_MAZES``) unless ``options["maze_seed"]`` names one; a
    ``start_pose`` option replaces the start.

    ## Arguments
    - ``render_mode``: ``None`` or ``"rgb_array"`` (the overview camera, 480×640).
    - ``maze_seed`` (0), ``look`` (``"plain"``, ``"striped"``, ``"patches"``,
      ``"patches_both"``; default by observation: plain for IR, striped for the
      camera, patches for the fusion).
    - ``observation`` (``"ir"``), ``reward`` (``"A"``), ``d_bonus`` (``"literal"`` or
      ``"inverted"``), ``collision_sensors`` (default ds0–ds5), ``band_sensors`` (B's
      band; default the collision sensors), ``ir_noise`` (0.01).
    - ``start_jitter_m`` (0), ``start_jitter_deg`` (0), ``random_maze`` (False).

    ``reset`` options: ``maze_seed``, ``start_pose`` = (x, y, yaw) strictly inside the
    arena.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": round(1 / CONTROL_PERIOD_S)}

    def __init__(
        self,
        render_mode: str | None = None,
        *,
        maze_seed: int = 0,
        look: str | None = None,
        observation: str = "ir",
        reward: str = "A",
        d_bonus: str = "literal",
        collision_sensors: tuple[int, ...] = COLLISION_SENSORS,
        band_sensors: tuple[int, ...] | None = None,
        ir_noise: float = IR_NOISE,
        start_jitter_m: float = 0.0,
        start_jitter_deg: float = 0.0,
        random_maze: bool = False,
    ) -> None:
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode: expected None or 'rgb_array', got {render_mode!r}")
        if observation not in OBSERVATIONS:
            raise ValueError(f"observation: expected one of {OBSERVATIONS}, got {observation!r}")
        if reward not in REWARDS:
            raise ValueError(f"reward: expected one of {tuple(REWARDS)}, got {reward!r}")
        if d_bonus not in ("literal", "inverted"):
            raise ValueError(f"d_bonus: expected 'literal' or 'inverted', got {d_bonus!r}")
        look = _DEFAULT_LOOK[observation] if look is None else look
        if look not in LOOKS:
            raise ValueError(f"look: expected one of {LOOKS}, got {look!r}")
        self.collision_sensors = _sensor_set("collision_sensors", collision_sensors)
        self.band_sensors = (
            self.collision_sensors
            if band_sensors is None
            else _sensor_set("band_sensors", band_sensors)
        )
        if isinstance(ir_noise, bool) or not isinstance(ir_noise, int | float):
            raise TypeError(f"ir_noise: expected a number, got {ir_noise!r}")
        if not (math.isfinite(ir_noise) and 0 <= ir_noise <= 0.5):
            raise ValueError(f"ir_noise: must be in [0, 0.5], got {ir_noise}")
        self._set_start_jitter(start_jitter_m, start_jitter_deg, max_m=0.05)
        if not isinstance(random_maze, bool):
            raise TypeError(f"random_maze: expected True or False, got {random_maze!r}")
        self.render_mode = render_mode
        self.observation = observation
        self.reward_table = reward
        self.d_bonus = d_bonus
        self.look = look
        self.ir_noise = float(ir_noise)
        self.random_maze = random_maze
        self._needs_camera = observation != "ir" or reward == "D"
        self._needs_fusion = observation == "fused" or reward == "D"
        self._fusion = FuzzyFusion()
        size = {"ir": 8, "camera": 64, "segments": 8, "ir+segments": 16, "fused": 8}[observation]
        high = {"ir": IR_MAX, "camera": 255.0, "segments": 255.0, "fused": IR_MAX}
        hi = (
            np.concatenate([np.full(8, IR_MAX), np.full(8, 255.0)])
            if observation == "ir+segments"
            else np.full(size, high[observation])
        )
        self.observation_space = spaces.Box(np.zeros(size, np.float32), hi.astype(np.float32))
        self.action_space = spaces.Discrete(len(ACTIONS))
        self._maze_seed = integer("maze_seed", maze_seed, 0)
        self._build(self._maze_seed)
        self._reset_done = False

    # -- model -----------------------------------------------------------------
    def _build(self, maze_seed: int) -> None:
        spec = khepera2_spec()
        spec.option.timestep = TIMESTEP_S
        self.maze: Maze = build_maze(maze_seed, self.look, robot=spec)
        self._attach_model(
            self.maze.compile(),
            robot_root="khepera",
            camera=CAMERA,
            camera_size=(LINE_ROWS, 64),
            robot_top_m=ROBOT_TOP_M,
            collision_gap_s=COLLISION_GAP,
        )
        m = self.model
        self._actuators = np.array([m.actuator(n).id for n in _WHEELS])
        self._ir_adr = np.array([m.sensor_adr[m.sensor(n).id] for n in IR_SENSORS])
        self._chunks = round(CONTROL_PERIOD_S / (CHUNK_STEPS * m.opt.timestep))
        self._grey = np.empty((LINE_ROWS, 64), np.uint8)
        self._camera_option = _camera_option()
        self._patch_rects = self._rects(self.maze.dark)

    def _rects(self, names: tuple[str, ...]) -> npt.NDArray[np.float64]:
        """(n, 4) world footprints (x0, y0, x1, y1) of the boxes ``names`` (world
        geoms, turned by multiples of 90°, so their footprints are their bounds)."""
        m = self.model
        scratch = mujoco.MjData(m)
        mujoco.mj_kinematics(m, scratch)
        out = np.zeros((len(names), 4))
        for k, name in enumerate(names):
            g = m.geom(name).id
            rot = scratch.geom_xmat[g].reshape(3, 3)[:2, :2]
            half = np.abs(rot) @ m.geom_size[g, :2]
            c = scratch.geom_xpos[g, :2]
            out[k] = (*(c - half), *(c + half))
        return out

    def maze_drawing(self) -> dict[str, Any]:
        """The maze as the trajectory plots draw it: the arena's half side, and the
        footprints (x0, y0, x1, y1) of its walls and pillars and of its black patches."""
        walls = tuple(n for o in self.maze.obstacles for n in o.geoms)
        return {
            "half": float(self.maze.half_size[0]),
            "walls": self._rects(walls).round(4).tolist(),
            "patches": self._patch_rects.round(4).tolist(),
        }

    def _nearest_patch(self) -> float:
        """Horizontal distance (m) from the robot's centre to the nearest black patch
        (inf without patches)."""
        if self._patch_rects.size == 0:
            return math.inf
        x, y = self._root_xy()
        r = self._patch_rects
        dx = np.maximum(np.maximum(r[:, 0] - x, x - r[:, 2]), 0.0)
        dy = np.maximum(np.maximum(r[:, 1] - y, y - r[:, 3]), 0.0)
        return float(np.hypot(dx, dy).min())

    # -- gym API ---------------------------------------------------------------
    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[npt.NDArray[np.float32], dict[str, Any]]:
        super().reset(seed=seed)
        options = dict(options or {})
        maze_seed = self._pop_world_seed(
            options, "maze_seed", self._maze_seed, self.random_maze, RANDOM_MAZES
        )
        pose = options.pop("start_pose", None)
        if options:
            raise ValueError(f"options: unknown keys {sorted(options)}")
        if pose is not None:
            pose = check_start_pose(pose)
            half = self.maze.half_size[0]
            if not (abs(pose[0]) < half and abs(pose[1]) < half):
                raise ValueError(
                    f"options['start_pose']: (x, y) must be inside the arena, |x|, |y| < "
                    f"{half}, got ({pose[0]}, {pose[1]})"
                )
        if maze_seed != self._maze_seed:
            self._build(maze_seed)
            self._maze_seed = maze_seed
        self._place_robot(self._jittered(self.maze.start) if pose is None else pose, SETTLE_STEPS)
        self._distance = 0.0
        self._ir_collisions = 0
        self._reset_contacts()
        self._sense()
        self._reset_done = True
        return self._observe(), self._info(False)

    def step(
        self, action: Any
    ) -> tuple[npt.NDArray[np.float32], float, bool, bool, dict[str, Any]]:
        if not self._reset_done:
            raise ResetNeeded("step: call reset() before the first step")
        a = _action(action)
        inputs = self._inputs if self._needs_fusion else None
        left, right = ACTION_WHEELS[a]
        m, d = self.model, self.data
        d.ctrl[self._actuators] = [left * SPEED_UNIT_M_S / WHEEL_RADIUS_M,
                                   right * SPEED_UNIT_M_S / WHEEL_RADIUS_M]  # fmt: skip
        before = d.qpos[0:2].copy()
        for _ in range(self._chunks):
            mujoco.mj_step(m, d, CHUNK_STEPS)
            self._update_contact(CHUNK_STEPS * m.opt.timestep)
        self._distance += math.hypot(*(d.qpos[0:2] - before))
        self._sense()
        collided = bool(np.any(self._ir[list(self.collision_sensors)] > COLLISION_THRESHOLD))
        if collided:
            self._ir_collisions += 1
        r = reward(
            self.reward_table, a, self._ir, collided=collided, inputs=inputs,
            inputs_next=self._inputs if self._needs_fusion else None,
            band_sensors=self.band_sensors, bonus=self.d_bonus,
        )  # fmt: skip
        info = self._info(collided)
        info["action_name"] = ACTIONS[a]
        # Terminated, not truncated: the seed resets the robot on a collision.
        return self._observe(), r, collided, False, info

    def __getstate__(self) -> dict[str, Any]:
        state = super().__getstate__()
        state.pop("_camera_option", None)  # an MjvOption does not pickle
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        super().__setstate__(state)
        self._camera_option = _camera_option()

    # -- sensing ---------------------------------------------------------------
    def _sense(self) -> None:
        """Read the IR sensors (with noise from the env's generator) and, if needed,
        the camera line and the fusion."""
        d = self.data
        self._ir = ir_reading(d.sensordata[self._ir_adr], self.np_random, self.ir_noise)
        if self._needs_camera:
            renderer = self.camera_renderer
            renderer.update_scene(d, self._camera_id, scene_option=self._camera_option)
            rgb = renderer.render()
            cv2.cvtColor(rgb, cv2.COLOR_RGB2GRAY, dst=self._grey)
            self._line = self._grey.mean(axis=0)
            self._segments = segment_means(self._line)
        if self._needs_fusion:
            self._inputs = self._fusion(self._ir, self._segments)

    def _observe(self) -> npt.NDArray[np.float32]:
        obs = {
            "ir": lambda: self._ir,
            "camera": lambda: self._line,
            "segments": lambda: self._segments,
            "ir+segments": lambda: np.concatenate([self._ir, self._segments]),
            "fused": lambda: self._inputs,
        }[self.observation]()
        return np.asarray(obs, dtype=np.float32)

    def _info(self, collided: bool) -> dict[str, Any]:
        info: dict[str, Any] = {
            "ir": self._ir.copy(),
            "pose": np.array(self._root_pose()),
            "collision": collided,
            "collisions": self._ir_collisions,
            "contacts": self._collisions,
            "nearest_obstacle": self._nearest_obstacle(),
            "nearest_patch": self._nearest_patch(),
            "distance": self._distance,
            "time": float(self.data.time),
            "maze_seed": self._maze_seed,
        }
        if self._needs_camera:
            info["line"] = self._line.copy()
        if self._needs_fusion:
            info["fused"] = self._inputs.copy()
        return info


def _camera_option() -> mujoco.MjvOption:
    """What the K213 renders: neither the robot (group 1) nor the rangefinders' rays
    MuJoCo draws by default."""
    option = mujoco.MjvOption()
    option.geomgroup[1] = 0
    option.flags[mujoco.mjtVisFlag.mjVIS_RANGEFINDER] = 0
    return option


def _action(action: Any) -> int:
    a = np.asarray(action)
    if a.dtype.kind not in "iu" or a.size != 1:
        raise TypeError(f"action: expected one integer 0-{len(ACTIONS) - 1}, got {action!r}")
    k = int(a.reshape(-1)[0])
    if not 0 <= k < len(ACTIONS):
        raise ValueError(f"action: expected 0-{len(ACTIONS) - 1} ({', '.join(ACTIONS)}), got {k}")
    return k


def _sensor_set(name: str, value: Any) -> tuple[int, ...]:
    try:
        sensors = tuple(int(v) for v in value)
    except (TypeError, ValueError):
        raise TypeError(f"{name}: expected IR sensor indices 0-7, got {value!r}") from None
    if not sensors or any(not 0 <= s < 8 for s in sensors) or len(set(sensors)) != len(sensors):
        raise ValueError(f"{name}: expected distinct IR sensor indices 0-7, got {value!r}")
    return sensors
