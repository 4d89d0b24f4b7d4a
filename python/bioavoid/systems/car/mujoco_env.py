"""``CarMujocoEnv``: seed 003's car on the MuJoCo engine, with the kinematic engine's
observation, action, reward and episode end, so that a policy trained on one runs
on the other.

The car and the obstacles move by the same kinematics as :class:`CarEnv` (eq. (1)
and the bounce rule, :class:`bioavoid.CarSim`); the model
(:mod:`bioavoid.systems.car.model`) is posed from them every step. What differs is
the world the LIDAR sees: MuJoCo rangefinders on boxes instead of an exact ray cast
on segments, and a car with a body whose contacts with obstacles are counted.
"""

from __future__ import annotations

import math
from typing import Any

import mujoco
import numpy as np
import numpy.typing as npt

from bioavoid.sim.base import ArenaEnv
from bioavoid.systems.car.env import CarEnv
from bioavoid.systems.car.model import (
    BEAMS,
    CHASSIS_BOTTOM_M,
    CHASSIS_M,
    MAX_RANGE_M,
    WHEEL_RADIUS_M,
    ackermann_angles,
    build_car_world,
    quat_yaw,
)
from bioavoid.systems.car.scenario import Scenario

__all__ = ["CHASE_SIZE", "CarMujocoEnv"]

#: Height, width of the chase camera's frames (the env's onboard camera).
CHASE_SIZE = (240, 320)
#: A new contact counts as a new collision after this long without any (s).
COLLISION_GAP_S = 0.5


class CarMujocoEnv(ArenaEnv[npt.NDArray[np.float32], npt.NDArray[np.float32]], CarEnv):
    """Seed 003's car on the MuJoCo engine: the model of
    :func:`~bioavoid.systems.car.model.build_car_world`, posed each step from the
    kinematics of eq. (1), its LIDAR read from 18 MuJoCo rangefinders.

    ## Action Space
    As :class:`CarEnv`: ``Box(-1, 1, (1,), float32)``, the steering rate as a fraction
    of φ̇_max; outside [−1, 1] or not finite raises ``ValueError``.

    ## Observation Space
    As :class:`CarEnv`: ``Box(-inf, inf, (23,), float32)``, the 18 ranges / 15 m, the
    goal's distance and angle, x, y, θ. A rangefinder that hits nothing reads −1 in
    MuJoCo; that, and any range beyond 15 m, is read as 15 m (the kinematic engine's
    "no hit").

    ## Rewards
    As :class:`CarEnv` (spec 003 §4), on the rangefinders' ranges: +10 at the goal,
    −10 for a range ≤ 2 m (the authors' "collision"), −10 at the timeout, otherwise
    the heading and obstacle terms.

    ## Episode End
    As :class:`CarEnv`: terminated at the goal or a LIDAR collision, truncated after
    ``time_limit`` steps. Contacts of the chassis with an obstacle do not end the
    episode; they are counted (``info["contacts"]``).

    ## Info
    :class:`CarEnv`'s, and ``contact`` (the chassis touches an obstacle now) and
    ``contacts`` (touches begun since the reset, a new one after
    :data:`COLLISION_GAP_S` without contact).

    ## Arguments
    ``render_mode`` (None or ``"rgb_array"``: the overview camera above the arena),
    and :class:`CarEnv`'s ``scenario``, ``preset``, ``state``, ``time_limit``,
    ``paper_speed``, ``reward``, ``clearance_m``.
    """

    metadata: dict[str, Any] = {"render_modes": ["rgb_array"], "render_fps": 10}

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
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode: expected None or 'rgb_array', got {render_mode!r}")
        self.render_mode = render_mode
        self._setup_task(scenario, preset, state, time_limit, paper_speed, reward, clearance_m)
        self._dt = float(self.sim.params["dt"])
        self._roll = 0.0
        self._reset_contacts()

    def _load_scenario(self, scenario: Scenario) -> None:
        """The kinematics of ``scenario`` and its MuJoCo model (built anew: the
        obstacles are part of the model)."""
        super()._load_scenario(scenario)
        model = build_car_world(self.scenario).compile()
        self._attach_model(
            model,
            robot_root="car",
            camera="chase",
            camera_size=CHASE_SIZE,
            robot_top_m=CHASSIS_BOTTOM_M + CHASSIS_M[2],
            collision_gap_s=COLLISION_GAP_S,
        )
        m = model
        self._qpos = {
            name: int(m.jnt_qposadr[m.joint(name).id])
            for name in ("car_x", "car_y", "car_yaw", "steer_fl", "steer_fr")
        }
        self._spin = [int(m.jnt_qposadr[m.joint(f"spin_{w}").id]) for w in ("fl", "fr", "rl", "rr")]
        self._lidar = np.array([m.sensor_adr[m.sensor(f"lidar{k}").id] for k in range(BEAMS)])
        # Moving obstacles: scenario index, mocap index and the box centre's offset
        # from the rectangle's (non-zero only for a wall grown off the arena bound).
        self._movers = []
        for k, rect in enumerate(self.scenario.obstacles):
            if rect.moving:
                body = m.body(f"mover{k}")
                offset = (body.pos[0] - rect.centroid_x, body.pos[1] - rect.centroid_y)
                self._movers.append((k, int(m.body_mocapid[body.id]), offset))

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[npt.NDArray[np.float32], dict[str, Any]]:
        mujoco.mj_resetData(self.model, self.data)
        self._roll = 0.0
        self._reset_contacts()
        return super().reset(seed=seed, options=options)

    def _scan(self) -> npt.NDArray[np.float64]:
        """Pose the model from the kinematics (car, steering, wheels, moving
        obstacles), count contacts, and read the rangefinders (m; no hit → 15)."""
        m, d = self.model, self.data
        x, y, theta, phi, v = self.sim.state
        q = self._qpos
        d.qpos[q["car_x"]], d.qpos[q["car_y"]], d.qpos[q["car_yaw"]] = x, y, theta
        d.qpos[q["steer_fl"]], d.qpos[q["steer_fr"]] = ackermann_angles(float(phi))
        if self._steps > 0:
            self._roll += v * self._dt / WHEEL_RADIUS_M
        d.qpos[self._spin] = math.fmod(self._roll, 2.0 * math.pi)
        now = self.sim.obstacles
        for k, mocap, (ox, oy) in self._movers:
            d.mocap_pos[mocap, :2] = (now[k, 0] + ox, now[k, 1] + oy)
            d.mocap_quat[mocap] = quat_yaw(float(now[k, 4]))
        mujoco.mj_forward(m, d)
        self._update_contact(self._dt)
        raw = d.sensordata[self._lidar]
        ranges: npt.NDArray[np.float64] = np.where(
            (raw < 0.0) | (raw > MAX_RANGE_M), MAX_RANGE_M, raw
        )
        return ranges

    def __getstate__(self) -> dict[str, Any]:
        state = ArenaEnv.__getstate__(self)
        state["sim"] = None  # rebuilt as CarEnv's (its pickling note)
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        ArenaEnv.__setstate__(self, state)
        self._rebuild_sim()

    def _info(self, outcome: str | None, rate: float) -> dict[str, Any]:
        info = super()._info(outcome, rate)
        info["contact"] = self._touching_obstacle()
        info["contacts"] = self._collisions
        return info
