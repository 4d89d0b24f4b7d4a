"""Building blocks of MuJoCo worlds made with ``mujoco.MjSpec``: textured materials,
boxes, cylinders and chairs, and the :class:`Arena` / :class:`Obstacle` records a
system's world builder fills in (the footprints its expert, maps and
nearest-obstacle distance read).

Every random choice comes from the generator passed in, so a world is a function of
its seed.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import mujoco
import numpy as np
from bioavoid.perception.stimuli import pink_noise

__all__ = [
    "OVERVIEW_HIDDEN_GROUP",
    "PALETTES",
    "SURFACE_RMS_CONTRAST",
    "TEXTURE_KINDS",
    "WORLD_CONAFFINITY",
    "WORLD_CONTYPE",
    "Arena",
    "Obstacle",
    "add_box",
    "add_chair",
    "add_cylinder",
    "add_flat_material",
    "add_material",
    "add_painted_material",
]

#: Collision bits: robot geoms are contype 2 / conaffinity 1, the world the reverse,
#: so the robot touches the world but never itself.
WORLD_CONTYPE, WORLD_CONAFFINITY = 1, 2
#: Geom group of the ceiling (visible by default, as groups 0-2 are in MuJoCo), which
#: ``HexapodArenaEnv.render`` (the overview camera above the room) leaves out; the
#: robot's camera sees it. No other geom uses this group.
OVERVIEW_HIDDEN_GROUP = 2
#: RMS contrast (std / mean of luminance) of the furniture's 'rich' and 'print'
#: surfaces, that of natural images.
SURFACE_RMS_CONTRAST = 0.3
#: Material kinds of :func:`add_material`: 'photo' (1/f noise at low contrast, like
#: painted plaster or posters seen from afar), 'rich' (1/f noise at natural contrast:
#: wood, fabric), 'print' ('rich' plus dark and bright blocks, like a printed
#: carton), 'checker', 'flat' (low texture, like the wooden barrier), 'gradient'.
TEXTURE_KINDS = ("photo", "rich", "print", "checker", "flat", "gradient")


@dataclass(frozen=True)
class Obstacle:
    """A footprint in the plane (for the expert, maps and nearest-distance)."""

    kind: str
    x: float
    y: float
    radius: float  # bounding circle of the footprint (m)
    geoms: tuple[str, ...]
    #: Part of the furniture ring around the walker's floor (never a trial's target).
    boundary: bool = False


@dataclass
class Arena:
    spec: mujoco.MjSpec | None
    seed: int
    family: str
    half_size: tuple[float, float]  # the walker's floor, inside the furniture ring
    room_half_size: tuple[float, float]  # inner faces of the room's walls
    obstacles: list[Obstacle] = field(default_factory=list)
    start: tuple[float, float, float] = (0.0, 0.0, 0.0)  # x, y, yaw

    def compile(self) -> mujoco.MjModel:
        if self.spec is None:
            raise ValueError("spec: an unpickled Arena has no MjSpec to compile; build it again")
        return self.spec.compile()

    def __getstate__(self) -> dict[str, Any]:
        # An MjSpec does not pickle; the compiled model travels with the env instead.
        state = self.__dict__.copy()
        state["spec"] = None
        return state


#: Indoor palettes (RGB in [0, 1]) the materials are drawn from, jittered per seed.
PALETTES = {
    "floor": [(0.55, 0.55, 0.55), (0.62, 0.56, 0.48), (0.40, 0.42, 0.45), (0.70, 0.68, 0.62)],
    "wall": [(0.85, 0.84, 0.80), (0.78, 0.80, 0.82), (0.88, 0.85, 0.76), (0.70, 0.74, 0.72)],
    "wood": [(0.55, 0.38, 0.22), (0.66, 0.50, 0.32), (0.45, 0.30, 0.18), (0.75, 0.62, 0.45)],
    "object": [
        (0.60, 0.47, 0.30),
        (0.20, 0.25, 0.45),
        (0.50, 0.10, 0.10),
        (0.30, 0.30, 0.30),
        (0.85, 0.85, 0.85),
        (0.15, 0.35, 0.20),
    ],
    # Painted toy blocks: red, yellow, blue, green, white, bare wood, black.
    "toy": [
        (0.80, 0.15, 0.10),
        (0.95, 0.80, 0.10),
        (0.10, 0.30, 0.80),
        (0.15, 0.60, 0.20),
        (0.92, 0.92, 0.90),
        (0.80, 0.62, 0.40),
        (0.10, 0.10, 0.10),
    ],
    # Skin tones, light to dark (a hand held in a robot's way).
    "skin": [(0.87, 0.68, 0.56), (0.80, 0.60, 0.48), (0.62, 0.45, 0.34), (0.45, 0.31, 0.23)],
}


def add_material(
    spec: mujoco.MjSpec,
    name: str,
    rng: np.random.Generator,
    kind: str,
    palette: str = "object",
    detail_rng: np.random.Generator | None = None,
) -> str:
    """A named material of one of :data:`TEXTURE_KINDS`. Colours come from ``rng``;
    the noise seed of 'photo', 'rich' and 'print' from ``detail_rng`` if given,
    else from ``rng``."""
    tex = spec.add_texture()
    tex.name = f"{name}_tex"
    tex.type = mujoco.mjtTexture.mjTEXTURE_2D
    choices = PALETTES[palette]
    base = np.clip(
        np.array(choices[int(rng.integers(len(choices)))]) + rng.normal(0, 0.04, 3), 0, 1
    )
    other = np.clip(base * rng.uniform(0.6, 0.9), 0, 1)
    if kind == "photo":
        size = 64
        noise = pink_noise(size, size, int((detail_rng or rng).integers(2**31)))
        img = (noise[..., None] * base + (1 - noise[..., None]) * other) * 255
        tex.width, tex.height, tex.nchannel = size, size, 3
        tex.data = np.clip(img, 0, 255).astype(np.uint8).tobytes()
    elif kind in ("rich", "print"):
        size = 128
        noise_seed = int((detail_rng or rng).integers(2**31))
        noise = pink_noise(size, size, noise_seed)
        # Natural images have an RMS contrast of ≈ 0.3 (std / mean of luminance).
        noise = np.clip(0.5 + (noise - noise.mean()) * (SURFACE_RMS_CONTRAST / noise.std()), 0, 1)
        shade = 0.35 + 0.9 * noise
        if kind == "print":  # labels, tape and print on a carton: dark and bright blocks
            blocks = np.random.default_rng([noise_seed, 1])
            for _ in range(int(blocks.integers(4, 9))):
                y0, x0 = (int(v) for v in blocks.integers(0, size - 8, 2))
                h, w = (int(v) for v in blocks.integers(4, 40, 2))
                level = float(blocks.choice([0.15, 1.3]) * blocks.uniform(0.8, 1.0))
                shade[y0 : y0 + h, x0 : x0 + w] = level
        img = shade[..., None] * base * 255
        tex.width, tex.height, tex.nchannel = size, size, 3
        tex.data = np.clip(img, 0, 255).astype(np.uint8).tobytes()
    else:
        tex.builtin = {
            "checker": mujoco.mjtBuiltin.mjBUILTIN_CHECKER,
            "flat": mujoco.mjtBuiltin.mjBUILTIN_FLAT,
            "gradient": mujoco.mjtBuiltin.mjBUILTIN_GRADIENT,
        }[kind]
        tex.width = tex.height = 32
        tex.rgb1, tex.rgb2 = base.tolist(), other.tolist()
    mat = spec.add_material()
    mat.name = name
    mat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = tex.name
    # A carton's print is stretched once over each face; the rest repeats.
    mat.texrepeat = [1.0, 1.0] if kind in ("flat", "print") else [2.0, 2.0]
    mat.texuniform = kind == "checker"
    return name


def add_flat_material(spec: mujoco.MjSpec, name: str, rgb: Sequence[float]) -> str:
    """A named untextured, opaque material of colour ``rgb`` (0–1 each)."""
    mat = spec.add_material()
    mat.name = name
    mat.rgba = [*rgb, 1.0]
    return name


def add_painted_material(
    spec: mujoco.MjSpec,
    name: str,
    rng: np.random.Generator,
    palette: str = "toy",
    *,
    size: int = 64,
    min_contrast: float = 0.25,
) -> str:
    """A named material like a painted toy block's: a base colour of ``palette`` with
    3–6 rectangles (1/8 to 1/2 of the side) in colours whose grey level (BT.601)
    differs from the base's by at least ``min_contrast`` (0–1), stretched once over
    each face. Colours, shapes and places come from ``rng``."""
    colours = np.asarray(PALETTES[palette], dtype=np.float64)
    grey = colours @ np.array([0.299, 0.587, 0.114])
    base = int(rng.integers(len(colours)))
    contrasting = np.flatnonzero(np.abs(grey - grey[base]) >= min_contrast)
    if contrasting.size == 0:
        raise ValueError(f"min_contrast: no colour of palette {palette!r} differs enough")
    img = np.empty((size, size, 3))
    img[:] = colours[base]
    for _ in range(int(rng.integers(3, 7))):
        colour = colours[int(rng.choice(contrasting))]
        h, w = (int(v) for v in rng.integers(size // 8, size // 2 + 1, 2))
        y0, x0 = int(rng.integers(0, size - h + 1)), int(rng.integers(0, size - w + 1))
        img[y0 : y0 + h, x0 : x0 + w] = colour
    img *= rng.uniform(0.9, 1.05)  # the paint's shade
    tex = spec.add_texture()
    tex.name = f"{name}_tex"
    tex.type = mujoco.mjtTexture.mjTEXTURE_2D
    tex.width, tex.height, tex.nchannel = size, size, 3
    tex.data = np.clip(img * 255, 0, 255).astype(np.uint8).tobytes()
    mat = spec.add_material()
    mat.name = name
    mat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = tex.name
    mat.texrepeat = [1.0, 1.0]
    mat.texuniform = False
    return name


def add_box(
    body: mujoco.MjsBody,
    name: str,
    pos: Sequence[float],
    half: Sequence[float],
    material: str,
    *,
    collide: bool = True,
    yaw: float = 0.0,
) -> mujoco.MjsGeom:
    g = body.add_geom()
    g.name = name
    g.type = mujoco.mjtGeom.mjGEOM_BOX
    g.pos = list(pos)
    g.size = list(half)
    g.quat = [math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)]
    g.material = material
    g.contype, g.conaffinity = (WORLD_CONTYPE, WORLD_CONAFFINITY) if collide else (0, 0)
    return g


def add_cylinder(
    body: mujoco.MjsBody,
    name: str,
    pos: Sequence[float],
    radius: float,
    half_height: float,
    material: str,
) -> mujoco.MjsGeom:
    g = body.add_geom()
    g.name = name
    g.type = mujoco.mjtGeom.mjGEOM_CYLINDER
    g.pos = list(pos)
    g.size = [radius, half_height, 0.0]
    g.material = material
    g.contype, g.conaffinity = WORLD_CONTYPE, WORLD_CONAFFINITY
    return g


def add_chair(
    body: mujoco.MjsBody,
    name: str,
    x: float,
    y: float,
    yaw: float,
    material: str,
    *,
    square_legs: bool = False,
) -> list[str]:
    """A chair of seat, back and four legs, its back towards yaw + π; geom names.
    ``square_legs``: 3 cm square tube legs (boxes) instead of round ones; in
    software rendering a cylinder costs about 80 µs a frame, a box much less."""
    c, s = math.cos(yaw), math.sin(yaw)

    def at(dx: float, dy: float) -> tuple[float, float]:
        return x + c * dx - s * dy, y + s * dx + c * dy

    names = [f"{name}_seat", f"{name}_back"]
    add_box(body, names[0], (*at(0.0, 0.0), 0.45), (0.22, 0.22, 0.02), material, yaw=yaw)
    add_box(body, names[1], (*at(-0.21, 0.0), 0.7), (0.015, 0.22, 0.23), material, yaw=yaw)
    for i, (sx, sy) in enumerate(((1, 1), (1, -1), (-1, 1), (-1, -1))):
        leg = f"{name}_leg{i}"
        pos = (*at(sx * 0.19, sy * 0.19), 0.22)
        if square_legs:
            add_box(body, leg, pos, (0.015, 0.015, 0.22), material, yaw=yaw)
        else:
            add_cylinder(body, leg, pos, 0.015, 0.22, material)
        names.append(leg)
    return names
