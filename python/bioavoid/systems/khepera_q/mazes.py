"""Seed 002's mazes for the Khepera II, built with ``mujoco.MjSpec`` from a seed.

The seed shows its mazes only as figure captions (Figs. 8–11: walls, corners and
obstacles built with its Webots supervisor's "custom maze design"); their sizes are
not given (spec 002 §5). Here a maze is a square arena of :data:`ARENA_M` a side with
walls :data:`WALL_HEIGHT_M` tall (taller than the K213 camera's line of sight),
interior walls and pillars placed from the seed, passages at least
:data:`MIN_GAP_M` wide (two robot diameters), and a fixed start in the south-west
corner heading east, kept clear; a collision resets the robot there (seed 002 §IV
step (vii)).

Looks (``look``), one per controller family:

- ``"plain"`` (controllers A and B, IR only): light grey walls;
- ``"striped"`` (controller C): every wall in vertical black and white stripes
  :data:`STRIPE_M` wide, "The surrounding wall textures will be required to be
  changed to black and white stripes. The number and width of these stripes changes
  as the robot moves toward or away from the walls" (§IV.C);
- ``"patches"`` (controller D): light walls with black patches "placed on strategic
  locations on the walls" (§V.D): one on a face of each interior wall and on the
  outer walls, :data:`PATCH_M` wide;
- ``"patches_both"``: the same with a patch on both faces of each interior wall, so
  that one faces the start's pocket (the patch-distance measurement of the
  ablations).

Every random choice comes from the seed: the same (seed, look) gives the same maze,
and the layout depends on the seed only, so a maze's three looks share one layout.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import mujoco
import numpy as np

from bioavoid.sim.arena import (
    WORLD_CONAFFINITY,
    WORLD_CONTYPE,
    Arena,
    Obstacle,
    add_box,
    add_flat_material,
)

__all__ = [
    "ARENA_M",
    "LOOKS",
    "MIN_GAP_M",
    "PATCH_M",
    "START",
    "STRIPE_M",
    "WALL_HEIGHT_M",
    "Maze",
    "build_maze",
    "maze_layout",
]

#: The arena's side (m): Webots' Khepera sample arenas are 0.98 m square.
ARENA_M = 1.0
#: Wall height (m): above the camera's line of sight (45 mm) at any distance.
WALL_HEIGHT_M = 0.1
#: Wall thickness (m).
WALL_THICK_M = 0.02
#: Narrowest passage between walls (m): two Khepera II diameters.
MIN_GAP_M = 0.15
#: Width (m) of each black and each white stripe of the ``"striped"`` look.
STRIPE_M = 0.02
#: Width (m) of a black patch of the ``"patches"`` look; it spans the wall's height.
PATCH_M = 0.08
#: The fixed start (x, y, yaw): the south-west corner, heading east.
START = (-0.38, -0.38, 0.0)
#: Radius (m) about the start that no interior wall or pillar enters.
START_CLEAR_M = 0.16
#: The looks :func:`build_maze` paints.
LOOKS = ("plain", "striped", "patches", "patches_both")

_LIGHT = (0.78, 0.78, 0.76)


@dataclass(frozen=True)
class Segment:
    """An interior wall: centre (x, y), half length along its axis, and whether that
    axis is x (else y)."""

    x: float
    y: float
    half: float
    along_x: bool

    def rect(self, pad: float = 0.0) -> tuple[float, float, float, float]:
        """(x0, y0, x1, y1) of its footprint grown by ``pad``."""
        hx = self.half if self.along_x else WALL_THICK_M / 2
        hy = WALL_THICK_M / 2 if self.along_x else self.half
        return (self.x - hx - pad, self.y - hy - pad, self.x + hx + pad, self.y + hy + pad)


@dataclass
class Maze(Arena):
    """An :class:`~bioavoid.sim.arena.Arena` with the maze's look, its interior walls
    and pillars, and the names of its dark geoms (patches; all stripes are dark and
    light alike, so none for ``"striped"``)."""

    look: str = "plain"
    segments: list[Segment] = field(default_factory=list)
    pillars: list[tuple[float, float, float]] = field(default_factory=list)
    dark: tuple[str, ...] = ()


def _gap(a: tuple[float, float, float, float], b: tuple[float, float, float, float]) -> float:
    """Distance between two axis-aligned rectangles (0 if they overlap)."""
    dx = max(a[0] - b[2], b[0] - a[2], 0.0)
    dy = max(a[1] - b[3], b[1] - a[3], 0.0)
    return math.hypot(dx, dy)


def maze_layout(seed: int) -> tuple[list[Segment], list[tuple[float, float, float]]]:
    """The interior walls and pillars ((x, y, half side)) of maze ``seed``: 4–6 walls
    of 0.2–0.5 m, each either joined to an outer wall or free-standing, and 2–4
    square pillars of 4–6 cm, as many of those as fit in 200 tries each (a crowded
    maze may get fewer), every two of them at least :data:`MIN_GAP_M` apart
    (walls joined at the outer wall excepted), none within :data:`START_CLEAR_M` of
    the start. Deterministic in ``seed``."""
    rng = np.random.default_rng([int(seed), 0x2002])
    inner = ARENA_M / 2
    segments: list[Segment] = []
    rects: list[tuple[float, float, float, float]] = []
    sx, sy, _ = START

    def clear(rect: tuple[float, float, float, float], joined: bool) -> bool:
        # Clear of the start, of the other pieces, and of the outer walls (unless joined).
        if _gap(rect, (sx, sy, sx, sy)) < START_CLEAR_M:
            return False
        if any(_gap(rect, r) < MIN_GAP_M for r in rects):
            return False
        to_wall = min(rect[0] + inner, inner - rect[2], rect[1] + inner, inner - rect[3])
        return joined or to_wall >= MIN_GAP_M

    want = int(rng.integers(4, 7))
    for _ in range(200):
        if len(segments) == want:
            break
        half = float(rng.uniform(0.1, 0.25))
        along_x = bool(rng.random() < 0.5)
        joined = bool(rng.random() < 0.5)
        if joined:  # from a point on an outer wall, straight into the arena
            side = int(rng.integers(2))
            t = float(rng.uniform(-inner + MIN_GAP_M, inner - MIN_GAP_M))
            edge = (inner - half) * (1 if side else -1)
            x, y = (edge, t) if along_x else (t, edge)
        else:
            x, y = (float(v) for v in rng.uniform(-inner + 0.1, inner - 0.1, 2))
        seg = Segment(x, y, half, along_x)
        if clear(seg.rect(), joined):
            segments.append(seg)
            rects.append(seg.rect())
    pillars: list[tuple[float, float, float]] = []
    want = int(rng.integers(2, 5))
    for _ in range(200):
        if len(pillars) == want:
            break
        h = float(rng.uniform(0.02, 0.03))
        x, y = (float(v) for v in rng.uniform(-inner + 0.1, inner - 0.1, 2))
        rect = (x - h, y - h, x + h, y + h)
        if clear(rect, False):
            pillars.append((x, y, h))
            rects.append(rect)
    return segments, pillars


def _striped_material(spec: mujoco.MjSpec, name: str) -> str:
    """Black and white stripes STRIPE_M wide across a box's ±y faces (MuJoCo maps its
    ±x faces otherwise, so every striped piece is a box along its own x, turned by
    its yaw). Repeated per metre (texuniform), so they keep their width on any face."""
    tex = spec.add_texture()
    tex.name = f"{name}_tex"
    tex.type = mujoco.mjtTexture.mjTEXTURE_2D
    size = 64
    dark = np.zeros((size, size), bool)
    dark[:, : size // 2] = True
    img = np.where(dark[..., None], 20, 235).astype(np.uint8).repeat(3, axis=2)
    tex.width, tex.height, tex.nchannel = size, size, 3
    tex.data = img.tobytes()
    mat = spec.add_material()
    mat.name = name
    mat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = tex.name
    mat.texuniform = True
    mat.texrepeat = [1.0 / (2 * STRIPE_M), 1.0 / (2 * STRIPE_M)]
    return name


def build_maze(seed: int = 0, look: str = "plain", *, robot: mujoco.MjSpec) -> Maze:
    """Maze ``seed`` (:func:`maze_layout`) painted as ``look`` (:data:`LOOKS`), with
    ``robot`` (an ``MjSpec`` holding the robot, which this adds the world to) at the
    fixed start. ValueError naming the argument for an unknown look or a seed
    outside 0 ≤ seed < 2**31."""
    if look not in LOOKS:
        raise ValueError(f"look: expected one of {LOOKS}, got {look!r}")
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer):
        raise TypeError(f"seed: expected an integer, got {seed!r}")
    if not 0 <= seed < 2**31:
        raise ValueError(f"seed: expected 0 ≤ seed < 2**31, got {seed}")
    spec = robot
    spec.modelname = f"khepera_q_{look}_{int(seed)}"
    inner = ARENA_M / 2
    maze = Maze(spec, int(seed), "maze", (inner, inner), (inner, inner), look=look)
    segments, pillars = maze_layout(int(seed))
    maze.segments, maze.pillars = segments, pillars
    body = spec.worldbody
    wall_mat = (
        _striped_material(spec, "wall_mat")
        if look == "striped"
        else add_flat_material(spec, "wall_mat", _LIGHT)
    )
    hz = WALL_HEIGHT_M / 2
    t = WALL_THICK_M / 2
    # Every wall is a box along its own x, turned by its yaw (_striped_material).
    outer = (
        ("wall_n", (0.0, inner + t), inner + 2 * t, 0.0),
        ("wall_s", (0.0, -inner - t), inner + 2 * t, 0.0),
        ("wall_e", (inner + t, 0.0), inner, math.pi / 2),
        ("wall_w", (-inner - t, 0.0), inner, math.pi / 2),
    )
    for name, (x, y), half, yaw in outer:
        add_box(body, name, (x, y, hz), (half, t, hz), wall_mat, yaw=yaw)
        maze.obstacles.append(Obstacle("wall", x, y, half, (name,), True))
    for k, seg in enumerate(segments):
        yaw = 0.0 if seg.along_x else math.pi / 2
        add_box(body, f"inner{k}", (seg.x, seg.y, hz), (seg.half, t, hz), wall_mat, yaw=yaw)
        maze.obstacles.append(Obstacle("wall", seg.x, seg.y, seg.half, (f"inner{k}",)))
    for k, (x, y, h) in enumerate(pillars):
        # Two crossed boxes, each a hair wider across than along, so that each of the
        # four faces is some box's ±y face.
        names = (f"pillar{k}a", f"pillar{k}b")
        for name, yaw in zip(names, (0.0, math.pi / 2), strict=True):
            add_box(body, name, (x, y, hz), (h, h + 0.0005, hz), wall_mat, yaw=yaw)
        maze.obstacles.append(Obstacle("pillar", x, y, h * math.sqrt(2), names))
    if look.startswith("patches"):
        maze.dark = _patches(spec, maze, both_faces=look == "patches_both")
    floor = body.add_geom()
    floor.name = "floor"
    floor.type = mujoco.mjtGeom.mjGEOM_PLANE
    floor.size = [inner + 0.1, inner + 0.1, 0.5]
    floor.material = add_flat_material(spec, "floor_mat", (0.45, 0.42, 0.38))
    floor.contype, floor.conaffinity = WORLD_CONTYPE, WORLD_CONAFFINITY
    light = body.add_light()
    light.name = "lamp"
    light.type = mujoco.mjtLightType.mjLIGHT_DIRECTIONAL
    light.pos = [0.0, 0.0, 2.0]
    # Slanting, so that the walls' faces are lit too; with the ambient part a light
    # wall reads 180-210 grey on the camera from any side and a black patch ≈ 10.
    light.dir = [0.4, 0.25, -0.6]
    light.diffuse = [0.15, 0.15, 0.15]
    light.castshadow = False
    spec.visual.headlight.ambient = [0.9, 0.9, 0.9]
    spec.visual.headlight.diffuse = [0.0, 0.0, 0.0]
    spec.visual.headlight.specular = [0.0, 0.0, 0.0]
    cam = body.add_camera()
    cam.name = "overview"
    cam.pos = [0.0, 0.0, 1.6]
    cam.fovy = 40.0
    maze.start = START
    return maze


def _patches(spec: mujoco.MjSpec, maze: Maze, *, both_faces: bool) -> tuple[str, ...]:
    """Black patches, thin boxes on wall faces that take no part in contacts: one on
    the face of each interior wall that looks towards the arena's middle (with
    ``both_faces``, on its other face too), and one in the middle of each outer
    wall's inner face."""
    mat = add_flat_material(spec, "patch_mat", (0.04, 0.04, 0.04))
    body = spec.worldbody
    inner = ARENA_M / 2
    hz = WALL_HEIGHT_M / 2
    t = WALL_THICK_M / 2
    depth = 0.002
    names = []
    spots = [
        ((0.0, inner - depth, hz), (PATCH_M / 2, depth, hz)),
        ((0.0, -inner + depth, hz), (PATCH_M / 2, depth, hz)),
        ((inner - depth, 0.0, hz), (depth, PATCH_M / 2, hz)),
        ((-inner + depth, 0.0, hz), (depth, PATCH_M / 2, hz)),
    ]
    for seg in maze.segments:
        along = min(PATCH_M / 2, seg.half)
        if seg.along_x:  # faces ±y: the one towards y = 0 first
            side = -1.0 if seg.y > 0 else 1.0
            for face in (side, -side) if both_faces else (side,):
                spots.append(((seg.x, seg.y + face * (t + depth), hz), (along, depth, hz)))
        else:
            side = -1.0 if seg.x > 0 else 1.0
            for face in (side, -side) if both_faces else (side,):
                spots.append(((seg.x + face * (t + depth), seg.y, hz), (depth, along, hz)))
    for k, (pos, size) in enumerate(spots):
        name = f"patch{k}"
        add_box(body, name, pos, size, mat, collide=False)
        names.append(name)
    return tuple(names)
