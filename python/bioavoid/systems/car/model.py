"""Seed 003's car and its scenario as a MuJoCo model, built with ``mujoco.MjSpec``.

The report simulates a point car with the kinematics of eq. (1) and a LIDAR whose
"collision" is a range ≤ 2 m (spec 003 §1.1, P4); its code has no body, mass or
tyres. The MuJoCo car is therefore kinematic, as spec 003 §8 proposes: a body on
slide-x, slide-y and hinge-z joints whose pose is written from eq. (1) every step,
with a chassis that takes part in contacts (logged beside the LIDAR criterion) and
wheels that show the steering as Ackermann geometry. A physical, tyre-driven car
is not what the paper simulates.

Dimensions (the report gives none; the code's wheelbase): wheelbase
:data:`WHEELBASE_M` = 2 m, track :data:`TRACK_M` = 1.6 m, wheel radius
:data:`WHEEL_RADIUS_M` = 0.35 m, chassis :data:`CHASSIS_M` = 4 × 1.8 × 1.5 m (spec
003 §8's visual box), overhanging the axles by 1 m at each end. The body's origin
is the rear axle's midpoint, the point eq. (1) moves (the bicycle model's reference).

LIDAR (spec 003 §1.2, P3): :data:`BEAMS` rangefinder sites at the body's origin,
:data:`LIDAR_HEIGHT_M` above the floor (over the roof, so that no wheel is in a
beam's way; a rangefinder ignores its own body's geoms), beam k at k·360°/17
counter-clockwise from straight ahead, beam 17 repeating beam 0, as the code's
``linspace(θ, θ + 2π, 18)``. A rangefinder reads −1 where nothing is hit; the env
reads that, and anything beyond :data:`MAX_RANGE_M`, as 15 m.

World: the scenario's rectangles as boxes :data:`OBSTACLE_HEIGHT_M` tall (above the
LIDAR); a zero-thickness wall (``dx`` or ``dy`` = 0) is a box
:data:`WALL_THICK_M` thick, grown away from the arena when it lies on the arena's
bound (so that its inner face is where the segment was) and about its line
otherwise. Moving rectangles are mocap bodies the env moves. The goal is a green
disc that takes no part in contacts.
"""

from __future__ import annotations

import math
from pathlib import Path

import mujoco

from bioavoid.sim.arena import WORLD_CONAFFINITY, WORLD_CONTYPE, add_box, add_flat_material
from bioavoid.systems.car.scenario import Rect, Scenario

__all__ = [
    "BEAMS",
    "CAR_XML",
    "CHASSIS_M",
    "LIDAR_HEIGHT_M",
    "MAX_RANGE_M",
    "OBSTACLE_HEIGHT_M",
    "TRACK_M",
    "WALL_THICK_M",
    "WHEELBASE_M",
    "WHEEL_RADIUS_M",
    "ackermann_angles",
    "build_car_world",
    "car_spec",
    "quat_yaw",
]

WHEELBASE_M = 2.0
TRACK_M = 1.6
WHEEL_RADIUS_M = 0.35
WHEEL_HALF_WIDTH_M = 0.12
#: Length, width, height of the chassis (m); it spans z 0.3–1.5 m.
CHASSIS_M = (4.0, 1.8, 1.2)
CHASSIS_BOTTOM_M = 0.3
#: The rear overhang: the chassis starts this far behind the rear axle.
REAR_OVERHANG_M = 1.0
LIDAR_HEIGHT_M = 1.7
BEAMS = 18
MAX_RANGE_M = 15.0
OBSTACLE_HEIGHT_M = 2.5
WALL_THICK_M = 0.2
#: The robot's collision bits (the world's are WORLD_CONTYPE / WORLD_CONAFFINITY).
_CAR_CONTYPE, _CAR_CONAFFINITY = WORLD_CONAFFINITY, WORLD_CONTYPE


def beam_angle(k: int) -> float:
    """Beam k's direction in the car's frame (rad): k·2π/(BEAMS − 1)."""
    return 2.0 * math.pi * k / (BEAMS - 1)


def ackermann_angles(phi: float) -> tuple[float, float]:
    """The (left, right) front wheel angles (rad) that steer the bicycle model's φ
    with Ackermann geometry: both wheels turn about the rear axle's centre of
    rotation at R = L / tan φ, the inner one more, tan δ = L / (R ∓ T/2)."""
    if phi == 0.0:
        return 0.0, 0.0
    radius = WHEELBASE_M / math.tan(phi)  # signed: > 0 turning left
    left = math.atan(WHEELBASE_M / (radius - TRACK_M / 2))
    right = math.atan(WHEELBASE_M / (radius + TRACK_M / 2))
    return left, right


def quat_yaw(yaw: float) -> list[float]:
    """The quaternion (w, x, y, z) of a turn by ``yaw`` (rad) about z."""
    return [math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)]


def _box_of(rect: Rect, scenario: Scenario) -> tuple[tuple[float, float], tuple[float, float]]:
    """(centre x, y), (half sides along the rectangle's own x, y) of the box standing
    for ``rect``; a zero side becomes WALL_THICK_M, grown outwards on the arena's
    bound (module docstring)."""
    a = scenario.area
    cx, cy, hx, hy = rect.centroid_x, rect.centroid_y, rect.dx / 2, rect.dy / 2
    t = WALL_THICK_M / 2
    axis_aligned = rect.orientation % 90.0 == 0.0
    if rect.dx == 0.0:
        hx = t
        if axis_aligned and cx <= a.x_min:
            cx -= t
        elif axis_aligned and cx >= a.x_max:
            cx += t
    if rect.dy == 0.0:
        hy = t
        if axis_aligned and cy <= a.y_min:
            cy -= t
        elif axis_aligned and cy >= a.y_max:
            cy += t
    return (cx, cy), (hx, hy)


def build_car_world(scenario: Scenario) -> mujoco.MjSpec:
    """The MjSpec of ``scenario`` with the car at its start (module docstring).

    Names: body ``car`` (joints ``car_x``, ``car_y``, ``car_yaw``), geom ``chassis``,
    front wheel bodies ``wheel_fl`` / ``wheel_fr`` (steering hinges ``steer_fl`` /
    ``steer_fr``), rangefinders ``lidar0`` … ``lidar17``, static obstacle geoms
    ``obstacle<k>`` and mocap bodies ``mover<k>`` (k the scenario's index), cameras
    ``overview`` (above the arena) and ``chase`` (behind the car)."""
    spec = mujoco.MjSpec()
    spec.modelname = f"car_{scenario.name or 'scenario'}"
    spec.option.timestep = 0.1  # unused: the env writes poses and calls mj_forward
    spec.visual.headlight.ambient = [0.45, 0.45, 0.45]
    spec.visual.headlight.diffuse = [0.5, 0.5, 0.5]
    spec.visual.global_.offwidth = 640
    spec.visual.global_.offheight = 480
    spec.visual.map.zfar = 400.0
    world = spec.worldbody
    a = scenario.area
    cx, cy = (a.x_min + a.x_max) / 2, (a.y_min + a.y_max) / 2
    half_x, half_y = (a.x_max - a.x_min) / 2, (a.y_max - a.y_min) / 2

    floor = world.add_geom()
    floor.name = "floor"
    floor.type = mujoco.mjtGeom.mjGEOM_PLANE
    floor.pos = [cx, cy, 0.0]
    floor.size = [half_x + 5.0, half_y + 5.0, 1.0]
    floor.material = add_flat_material(spec, "floor_mat", (0.42, 0.42, 0.40))
    floor.contype, floor.conaffinity = WORLD_CONTYPE, WORLD_CONAFFINITY
    light = world.add_light()
    light.name = "sun"
    light.type = mujoco.mjtLightType.mjLIGHT_DIRECTIONAL
    light.pos = [cx, cy, 100.0]
    light.dir = [0.3, 0.2, -1.0]
    light.diffuse = [0.4, 0.4, 0.4]
    light.castshadow = False

    wall_mat = add_flat_material(spec, "wall_mat", (0.75, 0.72, 0.66))
    mover_mat = add_flat_material(spec, "mover_mat", (0.85, 0.35, 0.2))
    hz = OBSTACLE_HEIGHT_M / 2
    for k, rect in enumerate(scenario.obstacles):
        (ox, oy), (hx, hy) = _box_of(rect, scenario)
        yaw = math.radians(rect.orientation)
        if rect.moving:
            body = world.add_body()
            body.name = f"mover{k}"
            body.mocap = True
            body.pos = [ox, oy, hz]
            body.quat = quat_yaw(yaw)
            add_box(body, f"mover{k}_box", (0.0, 0.0, 0.0), (hx, hy, hz), mover_mat)
        else:
            add_box(world, f"obstacle{k}", (ox, oy, hz), (hx, hy, hz), wall_mat, yaw=yaw)

    goal = world.add_geom()
    goal.name = "goal"
    goal.type = mujoco.mjtGeom.mjGEOM_CYLINDER
    goal.pos = [scenario.goal[0], scenario.goal[1], 0.01]
    goal.size = [2.0, 0.01, 0.0]  # the goal radius, spec 003 §4
    goal.material = add_flat_material(spec, "goal_mat", (0.2, 0.75, 0.3))
    goal.contype = goal.conaffinity = 0

    _add_car(spec)  # at the origin: the env writes the start pose on reset

    overview = world.add_camera()
    overview.name = "overview"
    # The whole arena in a 4:3 frame with a 45° vertical field of view.
    height = 1.1 * max(half_y, half_x * 3 / 4) / math.tan(math.radians(22.5))
    overview.pos = [cx, cy, height]
    overview.fovy = 45.0
    return spec


#: The car alone as MJCF, for viewers and other simulators (``python -m
#: bioavoid.systems.car.model`` writes it from :func:`car_spec`; the envs build the
#: car in code, and a test keeps the file equal to it).
CAR_XML = Path(__file__).resolve().parent / "assets" / "car.xml"


def car_spec() -> mujoco.MjSpec:
    """The car of :func:`build_car_world` alone, at the origin on a 20 m floor."""
    spec = mujoco.MjSpec()
    spec.modelname = "car"
    floor = spec.worldbody.add_geom()
    floor.name = "floor"
    floor.type = mujoco.mjtGeom.mjGEOM_PLANE
    floor.size = [10.0, 10.0, 1.0]
    floor.contype, floor.conaffinity = WORLD_CONTYPE, WORLD_CONAFFINITY
    light = spec.worldbody.add_light()
    light.name = "sun"
    light.type = mujoco.mjtLightType.mjLIGHT_DIRECTIONAL
    light.pos = [0.0, 0.0, 20.0]
    light.dir = [0.3, 0.2, -1.0]
    _add_car(spec)
    return spec


def _add_car(spec: mujoco.MjSpec) -> None:
    car = spec.worldbody.add_body()
    car.name = "car"
    car.pos = [0.0, 0.0, 0.0]
    for name, kind, axis in (
        ("car_x", mujoco.mjtJoint.mjJNT_SLIDE, [1, 0, 0]),
        ("car_y", mujoco.mjtJoint.mjJNT_SLIDE, [0, 1, 0]),
        ("car_yaw", mujoco.mjtJoint.mjJNT_HINGE, [0, 0, 1]),
    ):
        j = car.add_joint()
        j.name, j.type, j.axis = name, kind, axis
    length, width, height = CHASSIS_M
    body_mat = add_flat_material(spec, "car_mat", (0.15, 0.35, 0.8))
    chassis = car.add_geom()
    chassis.name = "chassis"
    chassis.type = mujoco.mjtGeom.mjGEOM_BOX
    chassis.pos = [length / 2 - REAR_OVERHANG_M, 0.0, CHASSIS_BOTTOM_M + height / 2]
    chassis.size = [length / 2, width / 2, height / 2]
    chassis.material = body_mat
    chassis.mass = 1200.0
    chassis.contype, chassis.conaffinity = _CAR_CONTYPE, _CAR_CONAFFINITY
    tyre = add_flat_material(spec, "tyre_mat", (0.08, 0.08, 0.08))
    for name, x, y, steered in (
        ("fl", WHEELBASE_M, TRACK_M / 2, True),
        ("fr", WHEELBASE_M, -TRACK_M / 2, True),
        ("rl", 0.0, TRACK_M / 2, False),
        ("rr", 0.0, -TRACK_M / 2, False),
    ):
        wheel = car.add_body()
        wheel.name = f"wheel_{name}"
        wheel.pos = [x, y, WHEEL_RADIUS_M]
        if steered:
            j = wheel.add_joint()
            j.name, j.type, j.axis = f"steer_{name}", mujoco.mjtJoint.mjJNT_HINGE, [0, 0, 1]
        spin = wheel.add_joint()
        spin.name, spin.type, spin.axis = f"spin_{name}", mujoco.mjtJoint.mjJNT_HINGE, [0, 1, 0]
        g = wheel.add_geom()
        g.name = f"tyre_{name}"
        g.type = mujoco.mjtGeom.mjGEOM_CYLINDER
        g.size = [WHEEL_RADIUS_M, WHEEL_HALF_WIDTH_M, 0.0]
        g.quat = [math.cos(math.pi / 4), math.sin(math.pi / 4), 0.0, 0.0]  # axle along y
        g.material = tyre
        g.mass = 15.0
        g.contype = g.conaffinity = 0  # visual: the chassis is the car's contact shape
    for k in range(BEAMS):
        site = car.add_site()
        site.name = f"lidar{k}"
        site.pos = [0.0, 0.0, LIDAR_HEIGHT_M]
        # A rangefinder looks along its site's z axis: z turned onto the horizontal
        # beam direction (a quarter turn about y, then the beam's yaw).
        yaw = beam_angle(k)
        c, s = math.cos(yaw / 2), math.sin(yaw / 2)
        qy = (math.cos(math.pi / 4), 0.0, math.sin(math.pi / 4), 0.0)
        site.quat = [c * qy[0], -s * qy[2], c * qy[2], s * qy[0]]
        site.size = [0.05, 0.0, 0.0]
        site.group = 5  # hidden in renders
        sensor = spec.add_sensor()
        sensor.name = f"lidar{k}"
        sensor.type = mujoco.mjtSensor.mjSENS_RANGEFINDER
        sensor.objtype = mujoco.mjtObj.mjOBJ_SITE
        sensor.objname = site.name
        sensor.intprm = [1, 0, 0]  # the distance only (a mjtRayDataField bit mask)
    chase = car.add_camera()
    chase.name = "chase"
    chase.pos = [-12.0, 0.0, 7.0]
    chase.alt.type = mujoco.mjtOrientation.mjORIENTATION_XYAXES
    chase.alt.xyaxes = [0.0, -1.0, 0.0, 0.5, 0.0, 1.0]  # looking ahead and down
    chase.fovy = 50.0


if __name__ == "__main__":
    CAR_XML.parent.mkdir(exist_ok=True)
    CAR_XML.write_text(car_spec().to_xml())
    print(f"wrote {CAR_XML}")
