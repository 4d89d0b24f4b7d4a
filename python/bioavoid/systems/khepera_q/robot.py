"""The Khepera II of seed 002 as an ``mujoco.MjSpec``: the Khepera I of seed 001
(``bioavoid/systems/khepera_lgmd/assets/khepera.xml``: wheels, skids, actuators and
contacts) at the Khepera II's size, with its eight IR proximity sensors and the K213
linear camera in place of the panoramic turret.

- Body: a cylinder of :data:`~bioavoid.systems.khepera_q.config.BODY_DIAMETER_M`
  (70 mm) across; mass 80 g in all (the body 65 g with the skids, the K213 turret
  8 g, the wheels 3 g each).
- IR sensors ``ds0`` … ``ds7``: MuJoCo rangefinders on sites on the body's rim at
  :data:`~bioavoid.systems.khepera_q.config.IR_POSITIONS_DEG`, pointing along
  :data:`~bioavoid.systems.khepera_q.config.IR_DIRECTIONS_DEG`, 15 mm above the
  floor; each reads the distance along one ray (Webots' default of one ray a
  distance sensor), −1 when the ray hits nothing. :func:`ir_reading` maps it
  through the Webots table.
- Camera ``k213``: a pinhole at the turret, 45 mm above the floor, looking ahead;
  :data:`LINE_ROWS` rows of 64 square pixels across 36°, whose mean is the line.

``assets/khepera2.xml`` is this model as MJCF (``khepera2_spec().to_xml()``, kept
equal to it by the tests), for MuJoCo's viewer and other tools; the envs build the
model from this module.
"""

from __future__ import annotations

import math
from importlib import resources
from pathlib import Path

import mujoco
import numpy as np
import numpy.typing as npt

from bioavoid.systems.khepera_q.config import (
    BODY_DIAMETER_M,
    BODY_HEIGHT_M,
    CAMERA_FOV_DEG,
    CAMERA_HEIGHT_M,
    CAMERA_PIXELS,
    IR_DIRECTIONS_DEG,
    IR_HEIGHT_M,
    IR_MAX,
    IR_NOISE,
    IR_POSITIONS_DEG,
    IR_RANGE_M,
)

__all__ = [
    "CAMERA",
    "IR_SENSORS",
    "LINE_ROWS",
    "camera_fovy_deg",
    "ir_reading",
    "khepera2_spec",
]

#: The IR sensors' names, ds0 … ds7 (also their sites' and rangefinders' names).
IR_SENSORS = tuple(f"ds{k}" for k in range(8))
#: The K213 camera's name in the model.
CAMERA = "k213"
#: Rows the camera renders; the line is their mean (square pixels, so they span
#: LINE_ROWS · 36°/64 ≈ 2.3° of elevation about the line of sight).
LINE_ROWS = 4


def _khepera1_xml() -> Path:
    return Path(
        str(resources.files("bioavoid") / "systems" / "khepera_lgmd" / "assets" / "khepera.xml")
    )


def camera_fovy_deg() -> float:
    """MuJoCo's vertical field of view for LINE_ROWS rows of the 64 square pixels
    that span CAMERA_FOV_DEG across."""
    half_tan = math.tan(math.radians(CAMERA_FOV_DEG) / 2)
    return math.degrees(2 * math.atan(half_tan * LINE_ROWS / CAMERA_PIXELS))


def khepera2_spec() -> mujoco.MjSpec:
    """A fresh ``MjSpec`` holding the Khepera II (module docstring), its root body
    ``khepera`` on the floor at the origin, heading +x."""
    spec = mujoco.MjSpec.from_file(str(_khepera1_xml()))
    spec.modelname = "bioavoid_khepera2"
    radius = BODY_DIAMETER_M / 2
    robot = spec.body("khepera")
    body = spec.geom("body")
    body.size = [radius, BODY_HEIGHT_M / 2 - 0.0015, 0.0]
    body.mass = 0.065
    for name in ("mirror",):
        spec.delete(spec.geom(name))
    spec.delete(spec.site("panorama"))
    turret = spec.geom("turret")  # the K213 turret: a 20 mm block on top
    turret.type = mujoco.mjtGeom.mjGEOM_BOX
    turret.size = [0.01, 0.012, 0.0075]
    turret.pos = [0.012, 0.0, BODY_HEIGHT_M + 0.0075]
    turret.mass = 0.008
    spec.site("heading").pos = [radius, 0.0, 0.03]
    for name, pos_deg, dir_deg in zip(IR_SENSORS, IR_POSITIONS_DEG, IR_DIRECTIONS_DEG,
                                      strict=True):  # fmt: skip
        a, d = math.radians(pos_deg), math.radians(dir_deg)
        site = robot.add_site()
        site.name = name
        # 0.5 mm inside the rim, so that a wall at the rim still reads (a distance ≥ 0).
        site.pos = [(radius - 0.0005) * math.cos(a), (radius - 0.0005) * math.sin(a), IR_HEIGHT_M]
        # A rangefinder looks along its site's +z: z = the direction, x = up × z.
        z = np.array([math.cos(d), math.sin(d), 0.0])
        x = np.cross([0.0, 0.0, 1.0], z)
        y = np.cross(z, x)
        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, np.stack([x, y, z], axis=1).reshape(-1))
        site.quat = quat.tolist()
        site.size = [0.001, 0.0, 0.0]
        site.group = 5
        sensor = spec.add_sensor()
        sensor.name = name
        sensor.type = mujoco.mjtSensor.mjSENS_RANGEFINDER
        sensor.objtype = mujoco.mjtObj.mjOBJ_SITE
        sensor.objname = name
        sensor.intprm = [1, 0, 0]  # the distance only (mjtRayDataField: dist)
    cam = robot.add_camera()
    cam.name = CAMERA
    cam.pos = [0.022, 0.0, CAMERA_HEIGHT_M]
    # MuJoCo cameras look along their −z with +y up: x = −y_body (right), y = +z_body.
    cam.quat = [0.5, 0.5, -0.5, -0.5]
    cam.fovy = camera_fovy_deg()
    return spec


def ir_reading(
    distance_m: npt.NDArray[np.float64], rng: np.random.Generator | None, noise: float = IR_NOISE
) -> npt.NDArray[np.float64]:
    """IR readings (0–1023) from rangefinder distances (m; −1: nothing hit), by the
    Webots Khepera II table ``[0 1023 0, 0.05 0 0.01]``: 1023 at the sensor's face,
    linearly down to 0 at 5 cm and beyond, plus Gaussian noise of ``noise`` times the
    value from ``rng`` (None: no noise), rounded to integers as the robot reports
    them and kept within 0–1023 (the sensor's range)."""
    d = np.asarray(distance_m, dtype=np.float64)
    clean = np.where((d >= 0) & (d < IR_RANGE_M), IR_MAX * (1.0 - d / IR_RANGE_M), 0.0)
    if rng is not None and noise > 0:
        clean = clean * (1.0 + noise * rng.standard_normal(clean.shape))
    out: npt.NDArray[np.float64] = np.rint(np.clip(clean, 0.0, IR_MAX))
    return out
