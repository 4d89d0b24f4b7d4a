"""Seed 004's CPG driving the gecko's servos: :class:`GeckoDrive` steps
:meth:`bioavoid.HopfNetwork.gecko` (eqs. (5)–(7)) at the model's 1 ms and turns its 11
joint angles into the 17 servo targets, each rate-limited to the servo's
:data:`~bioavoid.systems.gecko.config.SERVO_RATE_DEG_S`; :func:`crawl` runs it open
loop on flat ground and measures the path.

The maps (choices where seed 004 is silent, spec 004 §2 and Q3):

- **knee**: θ = 30° − θ_CPG. The network's knee angle runs 0–30° in swing and
  40–60° in support (its two-map reading of "swing phase at 0 to 30 degrees and the
  support phase at 40 to 60 degrees"); turned about 30° it gives the foot forward
  (+30°) at touch-down and back (−30°) at lift-off, so that the support phase pushes
  the body forward. The rate limit caps the map's fastest stretch (the network's
  1567°/s at the swing/support switch) at the servo's 600°/s.
- **shoulder**: held at ``STANCE_SHOULDER_DEG`` (0°, the leg level and l3 upright)
  in support, so that a supporting foot stays on the floor; in swing it follows the
  network's shoulder wave x̃ = (θ − θ_bias)/A above its value at the swing's edges,
  cos(π(1 − β)) for the knee's stance fraction β, rising to the network's peak
  θ_bias + A (60°) at mid-swing and back. (The network's own angle is still 39° when
  its swing ends: followed literally, a foot would land 90 ms into its support
  phase.)
- **spine yaw** 1–3: the network's angles (±15°, ±10°, ±8°) with their sign turned,
  i.e. the spine half a cycle from the network's legs. The seed does not relate the
  spine's phase to the legs'; this one rotates each girdle towards the side whose
  leg supports it, so that the girdle's turn adds to the leg's stroke (with the
  network's own sign the trunk pushes against its feet, and with stiff servos the
  robot barely moves);
- **spine pitch** and the **ankles**: held at 0.

Two steering inputs beside the network's own (eqs. (8)–(10)), used by the turning
calibration: ``knee_asymmetry`` a scales the left knees' commands by 1 + a and the
right's by 1 − a (a longer stride on one side), and ``spine_bias_deg`` adds a lateral
bend to the three spine yaw commands (the θ_bias of eq. (7); positive bends the trunk
behind each joint to the left).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np
import numpy.typing as npt

from bioavoid._core import HopfNetwork
from bioavoid.systems.gecko.config import LEGS, SERVO_RATE_DEG_S
from bioavoid.systems.gecko.robot import gecko_spec

__all__ = [
    "FALL_TILT_DEG",
    "KNEE_OFFSET_DEG",
    "STANCE_SHOULDER_DEG",
    "CrawlResult",
    "GeckoDrive",
    "crawl",
]

#: The knee map's turning point: θ_knee = KNEE_OFFSET_DEG − θ_CPG (degrees).
KNEE_OFFSET_DEG = 30.0
#: The shoulders' command while their leg supports (degrees; negative would press down).
STANCE_SHOULDER_DEG = 0.0
#: A trunk tilted further than this from upright has fallen (degrees; spec 004 §7.3).
FALL_TILT_DEG = 45.0
#: One gait cycle at the network's 1 Hz (s).
CYCLE_S = 1.0
#: Seconds the network runs before it drives the servos (its start-up transient).
SETTLE_S = 3.0


class GeckoDrive:
    """The CPG and the servo targets of one gecko model (module docstring).

    ``targets`` are the maps' angles, ``commands`` the rate-limited ones sent to the
    position servos (``data.ctrl``), both (nu,) in the model's actuator order (rad).
    ``step()`` advances the network by the model's timestep and moves the commands.
    ``configure`` is called with the network before it settles (a modulation of
    eqs. (8)–(10), a frequency, amplitudes or biases); ``knee_asymmetry`` (in
    [−1, 1]) and ``spine_bias_deg`` (in [−15, 15]) are the steering inputs of the
    module docstring; ``seed`` draws the network's initial phases and radii
    (default: its fixed start).
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        *,
        settle_s: float = SETTLE_S,
        configure: Callable[[HopfNetwork], None] | None = None,
        knee_asymmetry: float = 0.0,
        spine_bias_deg: float = 0.0,
        seed: int | None = None,
    ) -> None:
        if not (math.isfinite(settle_s) and settle_s >= 0):
            raise ValueError(f"settle_s: must be >= 0, got {settle_s}")
        if not (math.isfinite(knee_asymmetry) and -1.0 <= knee_asymmetry <= 1.0):
            raise ValueError(f"knee_asymmetry: must be in [-1, 1], got {knee_asymmetry}")
        if not (math.isfinite(spine_bias_deg) and -15.0 <= spine_bias_deg <= 15.0):
            raise ValueError(f"spine_bias_deg: must be in [-15, 15], got {spine_bias_deg}")
        a = knee_asymmetry
        self._knee_scale = np.array([1.0 + a if leg[0] == "L" else 1.0 - a for leg in LEGS])
        self._spine_bias = math.radians(spine_bias_deg)
        self._stance_shoulder = math.radians(STANCE_SHOULDER_DEG)
        self.model = model
        self.dt = float(model.opt.timestep)
        self.network = HopfNetwork.gecko(seed=seed)
        if configure is not None:
            configure(self.network)  # e.g. modulate(...), before the settling
        steps = round(settle_s / self.dt)
        if steps:
            self.network.run(steps, self.dt)
        index = {model.actuator(i).name: i for i in range(model.nu)}
        self._shoulder = np.array([index[f"{leg}_shoulder"] for leg in LEGS])
        self._knee = np.array([index[f"{leg}_knee"] for leg in LEGS])
        self._spine_yaw = np.array([index[f"spine_yaw{k}"] for k in (1, 2, 3)])
        self._max_step = math.radians(SERVO_RATE_DEG_S) * self.dt
        #: qpos addresses of the actuated joints, in actuator order.
        self.joint_qpos = np.array([model.jnt_qposadr[model.actuator_trnid[i, 0]]
                                    for i in range(model.nu)])  # fmt: skip
        # Read once: the shoulders' biases and the knees' stance fractions do not
        # change while the drive runs (modulation changes amplitudes and phases).
        self._shoulder_bias = self.network.biases[0:8:2].copy()
        self._swing_edge = np.cos(math.pi * (1.0 - self.network.duty[1:8:2]))
        self._knee_offset = math.radians(KNEE_OFFSET_DEG)
        # Per leg: shoulder and knee actuators, shoulder bias, swing edge, knee scale.
        self._legs = list(zip(self._shoulder.tolist(), self._knee.tolist(),
                              self._shoulder_bias.tolist(), self._swing_edge.tolist(),
                              self._knee_scale.tolist(), strict=True))  # fmt: skip
        self._spine_list = self._spine_yaw.tolist()
        self.targets = np.zeros(model.nu)
        self._map()
        # The servos start at the first targets (the robot is posed there).
        self.commands = self.targets.copy()

    def _map(self) -> None:
        # On Python floats: eleven values a millisecond, where NumPy's per-call cost
        # (about 1 µs an operation) would be most of the drive's time.
        net = self.network
        a, stance, amp = net.joint_angles().tolist(), net.stance().tolist(), net.amplitudes.tolist()
        t, st = self.targets, self._stance_shoulder
        for leg, (sh, kn, bias, edge, scale) in enumerate(self._legs):
            i = 2 * leg
            wave = (a[i] - bias) / amp[i] if amp[i] > 0 else 0.0
            lift = 0.0 if stance[leg] else min(max((wave - edge) / (1.0 - edge), 0.0), 1.0)
            t[sh] = st + lift * (bias + amp[i] - st)
            t[kn] = scale * (self._knee_offset - a[i + 1])
        for j, sp in enumerate(self._spine_list):
            t[sp] = self._spine_bias - a[8 + j]

    def pose(self, data: mujoco.MjData) -> None:
        """Set ``data``'s joints and controls to the commands (the robot posed where
        its servos start); the caller runs ``mj_forward``."""
        data.qpos[self.joint_qpos] = self.commands
        data.ctrl[:] = self.commands

    def set_spine_bias(self, degrees: float) -> None:
        """Change the lateral spine bend (``spine_bias_deg``, in [−15, 15]) from the
        next step on (the closed loop's turning aid)."""
        if not (math.isfinite(degrees) and -15.0 <= degrees <= 15.0):
            raise ValueError(f"degrees: must be in [-15, 15], got {degrees}")
        self._spine_bias = math.radians(degrees)

    def step(self) -> npt.NDArray[np.float64]:
        """One timestep: the network, the targets, and the commands moved towards
        them by at most the servo's rate; returns the commands."""
        self.network.step(self.dt)
        self._map()
        m = self._max_step
        self.commands += np.minimum(np.maximum(self.targets - self.commands, -m), m)
        return self.commands


@dataclass(frozen=True)
class CrawlResult:
    """An open-loop crawl: ``path`` (T, 3) of the shoulder girdle's x, y, z every
    ``sample_s``, ``yaw`` (T,) its heading (rad, unwrapped), ``tilt_deg`` (T,) the
    angle of its up axis from the vertical, ``commands`` and ``joints`` (T, nu) the
    servo commands and the joint angles reached, ``targets`` (T, nu) the maps'
    angles before the rate limit, ``cpg_stance`` (T, 4) the network's stance flags
    and ``contacts`` (T, 4) whether each foot (LF, RF, LH, RH) touches the floor,
    ``trunk_contact`` (T,) whether any other part of the robot does, and
    ``wall_s``; ``names`` the actuators (= joints) in column order."""

    path: npt.NDArray[np.float64]
    yaw: npt.NDArray[np.float64]
    tilt_deg: npt.NDArray[np.float64]
    commands: npt.NDArray[np.float64]
    joints: npt.NDArray[np.float64]
    targets: npt.NDArray[np.float64]
    cpg_stance: npt.NDArray[np.bool_]
    contacts: npt.NDArray[np.bool_]
    trunk_contact: npt.NDArray[np.bool_]
    names: tuple[str, ...]
    sample_s: float
    duration_s: float
    wall_s: float

    def summary(self) -> dict[str, Any]:
        """Whether it fell (tilted past ``FALL_TILT_DEG``), distance (m, start to
        end), speed (m/s), heading drift (° per m: the mean heading over the last gait
        cycle less that over the first, the spine's sway averaged out), lateral drift
        (the end's offset from the first cycle's heading line, as a share of the
        distance), the lowest trunk height (m), each foot's duty factor from its
        contacts, the samples in which a leg is in its swing phase while the other
        leg of its girdle is off the floor (``diagonal_support_violations``), the
        samples in which both feet of a girdle are off the floor whatever the phase
        (``girdle_feet_off_floor``: a foot bouncing in the four-foot overlap counts),
        each foot's share of its network stance samples spent off the floor,
        the share of samples in which the trunk touches the floor, and the
        real-time factor."""
        start, end = self.path[0, :2], self.path[-1, :2]
        distance = float(np.hypot(*(end - start)))
        cycle = max(1, min(len(self.yaw), round(CYCLE_S / self.sample_s)))
        h = float(self.yaw[:cycle].mean())
        lateral = float(-(end - start)[0] * math.sin(h) + (end - start)[1] * math.cos(h))
        drift = math.degrees(float(self.yaw[-cycle:].mean()) - h)
        off = ~self.contacts
        swinging = ~self.cpg_stance
        # A leg in its swing phase while the other leg of its girdle is off the floor
        # (LF–RF, LH–RH): seed 004 §4.4's "when one leg enters the swing phase, its
        # opposite leg always remains in a supporting state", from the contacts.
        unsupported = np.zeros(len(off), dtype=bool)
        for a, b in ((0, 1), (1, 0), (2, 3), (3, 2)):
            unsupported |= swinging[:, a] & off[:, b]
        both_off = (off[:, 0] & off[:, 1]) | (off[:, 2] & off[:, 3])
        return {
            "duration_s": self.duration_s,
            "fell": bool(self.tilt_deg.max() > FALL_TILT_DEG),
            "max_tilt_deg": float(self.tilt_deg.max()),
            "distance_m": distance,
            "speed_m_s": distance / self.duration_s,
            "heading_drift_deg_per_m": abs(drift) / distance if distance > 0 else math.inf,
            "lateral_drift_share": abs(lateral) / distance if distance > 0 else math.inf,
            "yaw_rate_deg_s": drift / self.duration_s,
            "min_height_m": float(self.path[:, 2].min()),
            "duty_factor": {
                leg: float(d) for leg, d in zip(LEGS, self.contacts.mean(axis=0), strict=True)
            },
            "diagonal_support_violations": int(unsupported.sum()),
            "girdle_feet_off_floor": int(both_off.sum()),
            "stance_off_floor_share": {
                leg: float(np.mean(off[self.cpg_stance[:, i], i]))
                if self.cpg_stance[:, i].any()
                else 0.0
                for i, leg in enumerate(LEGS)
            },  # fmt: skip
            "samples": len(self.contacts),
            "trunk_contact_share": float(self.trunk_contact.mean()),
            "real_time_factor": self.duration_s / self.wall_s if self.wall_s > 0 else math.inf,
        }


def _yaw(quat: npt.NDArray[np.float64]) -> float:
    w, x, y, z = quat
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def crawl(
    duration_s: float,
    *,
    sample_s: float = 0.01,
    configure: Callable[[HopfNetwork], None] | None = None,
    knee_asymmetry: float = 0.0,
    spine_bias_deg: float = 0.0,
) -> CrawlResult:
    """The gecko crawling open loop on flat ground for ``duration_s`` seconds
    (after the network's settling), sampled every ``sample_s``; ``configure``,
    ``knee_asymmetry`` and ``spine_bias_deg`` as :class:`GeckoDrive`'s."""
    import time

    if not (math.isfinite(duration_s) and duration_s > 0):
        raise ValueError(f"duration_s: must be > 0, got {duration_s}")
    model = gecko_spec().compile()
    data = mujoco.MjData(model)
    drive = GeckoDrive(model, configure=configure, knee_asymmetry=knee_asymmetry,
                       spine_bias_deg=spine_bias_deg)  # fmt: skip
    joint_qpos = drive.joint_qpos
    drive.pose(data)
    mujoco.mj_forward(model, data)
    floor = model.geom("floor").id
    feet = [model.geom(f"{leg}_foot").id for leg in LEGS]
    every = max(1, round(sample_s / drive.dt))
    steps = round(duration_s / drive.dt)
    rows: dict[str, list[Any]] = {
        k: []
        for k in (
            "path",
            "yaw",
            "tilt",
            "commands",
            "joints",
            "targets",
            "stance",
            "contacts",
            "trunk",
        )
    }
    t0 = time.perf_counter()
    for k in range(steps + 1):
        if k % every == 0:
            rows["path"].append(data.qpos[:3].copy())
            rows["yaw"].append(_yaw(data.qpos[3:7]))
            up_z = float(data.xmat[1, 8])  # the root body's z axis, world z component
            rows["tilt"].append(math.degrees(math.acos(max(-1.0, min(1.0, up_z)))))
            rows["commands"].append(drive.commands.copy())
            rows["joints"].append(data.qpos[joint_qpos].copy())
            rows["targets"].append(drive.targets.copy())
            rows["stance"].append(drive.network.stance())
            touching: set[int] = set()
            for c in data.contact[: data.ncon]:
                if floor in (c.geom1, c.geom2):
                    touching.update((c.geom1, c.geom2))
            rows["contacts"].append([f in touching for f in feet])
            rows["trunk"].append(bool(touching - set(feet) - {floor}))
        if k == steps:
            break
        data.ctrl[:] = drive.step()
        mujoco.mj_step(model, data)
    wall = time.perf_counter() - t0
    names = tuple(model.actuator(i).name for i in range(model.nu))
    return CrawlResult(
        np.array(rows["path"]), np.unwrap(np.array(rows["yaw"])), np.array(rows["tilt"]),
        np.array(rows["commands"]), np.array(rows["joints"]), np.array(rows["targets"]),
        np.array(rows["stance"], dtype=bool), np.array(rows["contacts"], dtype=bool),
        np.array(rows["trunk"], dtype=bool), names, every * drive.dt, steps * drive.dt, wall,
    )  # fmt: skip
