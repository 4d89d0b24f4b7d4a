"""The MuJoCo base env of bioavoid's systems: a robot among obstacles, seen by one
onboard camera, with collisions counted and the nearest obstacle measured.

A system's env subclasses :class:`ArenaEnv` (as Gymnasium's MuJoCo envs subclass
``MujocoEnv``): it builds its world, hands the compiled model to
:meth:`ArenaEnv._attach_model`, and writes ``reset`` and ``step``; the base class
holds what every system needs the same way:

- the onboard camera's renderer (:attr:`ArenaEnv.camera_renderer`) and the overview
  camera for ``render()`` (``render_mode="rgb_array"``), both made on first use and
  made again after ``close()``: an env made only to read its spaces starts no EGL
  context (so a vector env's parent, which builds one to read the spaces, can fork);
- a fork guard: a process forked from one that had started EGL would hang in
  ``mujoco.Renderer``; such a child raises :class:`ForkAfterRenderError` instead,
  naming the ``spawn`` and ``forkserver`` start methods;
- PyTorch in the same process (:mod:`bioavoid.sim.llvm_guard`): triton's LLVM is
  loaded before Mesa's, so either import order works;
- pickling and ``copy.deepcopy``: the state is the model, the data and the system's
  own attributes; renderers are left out and made again on use;
- contacts: the robot's geoms are those of its root body's subtree, obstacles every
  other collidable geom but the floor; :meth:`ArenaEnv._update_contact` counts a new
  collision only after ``collision_gap_s`` without any contact (legs or wheels
  brushing an obstacle make and break contact many times);
- :meth:`ArenaEnv._nearest_obstacle`: the horizontal distance from the robot's root
  to the nearest obstacle footprint that reaches below the robot's top.
"""

from __future__ import annotations

import math
import os
from typing import Any, Generic, TypeVar

import gymnasium as gym
import mujoco
import numpy as np
import numpy.typing as npt
from bioavoid._checks import integer
from bioavoid.sim.llvm_guard import before_first_renderer

__all__ = [
    "ArenaEnv",
    "ForkAfterRenderError",
    "check_start_pose",
    "new_renderer",
    "render_segmentation_and_depth",
]

ObsType = TypeVar("ObsType")
ActType = TypeVar("ActType")

#: Whether this process has made a renderer (and so, under EGL, an EGL display).
_RENDERED = False
#: Whether this process was forked from one that had (its EGL state is unusable).
_FORKED_AFTER_RENDER = False


def _after_fork_in_child() -> None:
    global _FORKED_AFTER_RENDER
    if _RENDERED:
        _FORKED_AFTER_RENDER = True


os.register_at_fork(after_in_child=_after_fork_in_child)


class ForkAfterRenderError(RuntimeError):
    """A MuJoCo renderer was asked for in a process forked after its parent rendered
    through EGL, where it would hang; start the workers with ``spawn`` or
    ``forkserver`` (e.g. ``gym.make_vec(..., vector_kwargs={"context": "spawn"})``,
    ``SubprocVecEnv(..., start_method="forkserver")``)."""


def new_renderer(model: mujoco.MjModel, height: int, width: int) -> mujoco.Renderer:
    """``mujoco.Renderer(model, height, width)``, or :class:`ForkAfterRenderError` in
    a process forked after its parent had rendered through EGL (it would hang)."""
    global _RENDERED
    if _FORKED_AFTER_RENDER and os.environ.get("MUJOCO_GL", "").lower() == "egl":
        raise ForkAfterRenderError(
            "this process was forked after its parent had started MuJoCo's EGL renderer, "
            "which cannot be used in a forked child (it hangs); start the workers with the "
            "'spawn' or 'forkserver' start method, e.g. gym.make_vec(..., "
            "vectorization_mode='async', vector_kwargs={'context': 'spawn'}) or "
            "SubprocVecEnv(..., start_method='forkserver')"
        )
    # Before Mesa's LLVM enters the process: PyTorch's triton must not bind to it.
    before_first_renderer()
    renderer = mujoco.Renderer(model, height, width)
    _RENDERED = True
    return renderer


def render_segmentation_and_depth(
    renderer: mujoco.Renderer, data: mujoco.MjData, camera: str | int
) -> tuple[npt.NDArray[np.int32], npt.NDArray[np.float32]]:
    """``camera``'s segmentation image (H, W, 2: object id and type, −1 for none) and
    metric depth (H, W) from one render: what ``renderer.render()`` returns in its
    segmentation and in its depth mode, which draw the scene with the same flags
    (segment colours), for one render and one read-back instead of two each.

    The depth follows MuJoCo 4.1's ``Renderer.render`` step by step (a reversed-Z
    perspective buffer, float32 coefficients, the division in float64, the result in
    float32), so that both arrays equal the two-render ones bit for bit (a test).
    Reads the renderer's scene, context and viewport (mujoco is pinned)."""
    renderer.update_scene(data, camera)
    scene = renderer.scene
    context, rect = renderer._mjr_context, renderer._rect
    gl = renderer._gl_context
    h, w = renderer.height, renderer.width
    flags = scene.flags.copy()
    try:
        scene.flags[mujoco.mjtRndFlag.mjRND_SEGMENT] = True
        scene.flags[mujoco.mjtRndFlag.mjRND_IDCOLOR] = True
        if gl:
            gl.make_current()
        colours = np.empty((h, w, 3), dtype=np.uint8)
        z = np.empty((h, w), dtype=np.float32)
        mujoco.mjr_render(rect, scene, context)
        mujoco.mjr_readPixels(colours, z, rect, context)
    finally:
        np.copyto(scene.flags, flags)
    if scene.camera[0].orthographic:
        raise ValueError(f"camera: {camera!r} is orthographic; expected a perspective camera")
    # Depth: undo the reversed-Z projection between the clipping planes.
    extent = renderer.model.stat.extent
    znear = np.float32(renderer.model.vis.map.znear * extent)
    zfar = np.float32(renderer.model.vis.map.zfar * extent)
    c = np.float32(-0.5) * (-(zfar + znear) / (zfar - znear)) - np.float32(0.5)
    d = np.float32(-0.5) * (-(np.float32(2) * zfar * znear) / (zfar - znear))
    depth = (d / (z.astype(np.float64) + c)).astype(np.float32)
    # Segmentation: the colour is the segment id + 1 (0: background).
    seg_id = (
        colours[:, :, 0].astype(np.uint32)
        + (colours[:, :, 1].astype(np.uint32) << 8)
        + (colours[:, :, 2].astype(np.uint32) << 16)
    )
    lookup = np.full((scene.ngeom + 1, 2), -1, dtype=np.int32)
    for g in scene.geoms[: scene.ngeom]:
        if g.segid != -1:
            lookup[g.segid + 1] = (g.objid, g.objtype)
    seg = lookup[seg_id]
    if gl:  # EGL and OSMesa images are bottom-up
        seg, depth = np.flipud(seg), np.flipud(depth)
    return np.ascontiguousarray(seg), np.ascontiguousarray(depth)


def check_start_pose(pose: Any) -> tuple[float, float, float]:
    """A ``start_pose`` reset option as three finite floats (x, y, yaw), else
    ValueError naming the option."""
    name = "options['start_pose']"
    if isinstance(pose, str | bytes) or not hasattr(pose, "__len__") or len(pose) != 3:
        raise ValueError(f"{name}: expected (x, y, yaw), got {pose!r}")
    out = []
    for v in pose:
        if isinstance(v, bool | np.bool_) or not isinstance(v, int | float | np.number):
            raise ValueError(f"{name}: expected three numbers, got {pose!r}")
        if not math.isfinite(float(v)):
            raise ValueError(f"{name}: must be finite, got {pose!r}")
        out.append(float(v))
    return out[0], out[1], out[2]


_G = mujoco.mjtGeom
_CIRCLES = (int(_G.mjGEOM_CYLINDER), int(_G.mjGEOM_CAPSULE), int(_G.mjGEOM_SPHERE))


class ArenaEnv(gym.Env[ObsType, ActType], Generic[ObsType, ActType]):
    """Base class: rendering, contacts and obstacle distances over a compiled model.

    ``nearest_obstacle`` (m) is the horizontal (x, y) distance from the root body's
    position to the closest collidable obstacle geom that reaches below
    ``robot_top_m``: geoms the robot can pass under (a table top) are left out.
    Each geom counts by its footprint: boxes as rectangles rotated by their yaw,
    cylinders, capsules and spheres as circles of their radius (vertical axes
    assumed), any other type as its bounding circle. The distance is negative
    (minus the depth to the nearest edge) when the root is inside a footprint.
    """

    metadata: dict[str, Any] = {"render_modes": ["rgb_array"], "render_fps": 10}
    #: Height, width of ``render()``'s overview frames.
    overview_size = (480, 640)

    model: mujoco.MjModel
    data: mujoco.MjData
    render_mode: str | None

    def _attach_model(
        self,
        model: mujoco.MjModel,
        *,
        robot_root: str,
        camera: str,
        camera_size: tuple[int, int],
        robot_top_m: float,
        collision_gap_s: float,
        floor: str = "floor",
        overview_camera: str = "overview",
        overview_hidden_group: int | None = None,
    ) -> None:
        """Take ``model`` (new data, renderer, geom masks). ``robot_root``: the robot's
        root body; ``camera``: the onboard camera rendered at ``camera_size``
        (height, width); ``floor``: the floor geom, never an obstacle;
        ``overview_hidden_group``: a geom group ``render()`` hides (a ceiling)."""
        self.close()  # a rebuilt model needs new renderers
        self.model = model
        self.data = mujoco.MjData(model)
        self._camera_size = (int(camera_size[0]), int(camera_size[1]))
        self._camera_renderer: mujoco.Renderer | None = None
        self._overview: mujoco.Renderer | None = None
        self._overview_camera = overview_camera
        self._overview_hidden_group = overview_hidden_group
        m = model
        root = m.body(robot_root).id
        self._root_body = root
        robot_bodies = {b for b in range(m.nbody) if self._is_descendant(b, root)}
        self._robot_geom = np.array([m.geom_bodyid[g] in robot_bodies for g in range(m.ngeom)])
        self._floor = m.geom(floor).id
        self._camera_id = m.camera(camera).id
        self._obstacle_geom = ~self._robot_geom & (m.geom_contype != 0)
        self._obstacle_geom[self._floor] = False
        robot = np.flatnonzero(self._robot_geom).tolist()
        obstacles = np.flatnonzero(self._obstacle_geom).tolist()
        self._contact_pairs = frozenset(
            pair for a in robot for b in obstacles for pair in ((a, b), (b, a))
        )
        self.collision_gap_s = float(collision_gap_s)
        self._near_setup(robot_top_m)

    def _is_descendant(self, body: int, root: int) -> bool:
        while body > 0:
            if body == root:
                return True
            body = int(self.model.body_parentid[body])
        return body == root

    # -- starting state --------------------------------------------------------
    def _set_start_jitter(self, jitter_m: Any, jitter_deg: Any, max_m: float) -> None:
        """Check and keep the seeded start jitter: up to ``jitter_m`` (at most
        ``max_m``, what the world's start clearance allows) in x and y and
        ``jitter_deg`` in yaw. TypeError / ValueError naming the argument."""
        for name, value, high in (
            ("start_jitter_m", jitter_m, max_m),
            ("start_jitter_deg", jitter_deg, 180.0),
        ):
            if isinstance(value, bool | np.bool_) or not isinstance(value, int | float | np.number):
                raise TypeError(f"{name}: expected a number, got {value!r}")
            if not (math.isfinite(value) and 0.0 <= value <= high):
                raise ValueError(f"{name}: must be in [0, {high}], got {value}")
        self.start_jitter_m = float(jitter_m)
        self.start_jitter_deg = float(jitter_deg)

    def _jittered(self, start: tuple[float, float, float]) -> tuple[float, float, float]:
        """``start`` moved by the seeded jitter, drawn from the env's generator (none
        drawn when the jitter is zero, so an unjittered env keeps its sequence)."""
        x, y, yaw = start
        if self.start_jitter_m or self.start_jitter_deg:
            dx, dy, dyaw = self.np_random.uniform(-1.0, 1.0, 3)
            x += float(dx) * self.start_jitter_m
            y += float(dy) * self.start_jitter_m
            yaw += math.radians(float(dyaw) * self.start_jitter_deg)
        return x, y, yaw

    def _pop_world_seed(
        self, options: dict[str, Any], key: str, current: int, random: bool, n_random: int
    ) -> int:
        """The world seed a reset asks for: ``options[key]`` if given, else a draw from
        the env's generator (one of ``n_random``) when ``random``, else ``current``;
        TypeError / ValueError naming the option."""
        if key in options or not random:
            default = current
        else:
            default = int(self.np_random.integers(n_random))
        return integer(f"options['{key}']", options.pop(key, default), 0)

    def _place_robot(self, pose: tuple[float, float, float], settle_steps: int) -> None:
        """Reset the physics with the free-jointed root at ``pose`` (x, y, yaw) on the
        floor, let it settle for ``settle_steps`` physics steps (its contacts sink by
        µm), then restart the clock with the robot at rest."""
        m, d = self.model, self.data
        x, y, yaw = pose
        mujoco.mj_resetData(m, d)
        d.qpos[0:3] = [x, y, 0.0]
        d.qpos[3:7] = [math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)]
        mujoco.mj_step(m, d, settle_steps)
        d.time = 0.0
        d.qvel[:] = 0.0
        mujoco.mj_forward(m, d)

    # -- rendering -------------------------------------------------------------
    @property
    def camera_renderer(self) -> mujoco.Renderer:
        """The onboard camera's renderer, made on first use."""
        if self._camera_renderer is None:
            self._camera_renderer = new_renderer(self.model, *self._camera_size)
        return self._camera_renderer

    def render(self) -> npt.NDArray[np.uint8] | None:
        """The overview camera's RGB frame (``render_mode="rgb_array"``), else None."""
        if self.render_mode != "rgb_array":
            return None
        if self._overview is None:
            self._overview = new_renderer(self.model, *self.overview_size)
            self._overview_option = mujoco.MjvOption()
            if self._overview_hidden_group is not None:
                self._overview_option.geomgroup[self._overview_hidden_group] = 0
        self._overview.update_scene(
            self.data, self._overview_camera, scene_option=self._overview_option
        )
        frame: npt.NDArray[np.uint8] = self._overview.render()
        return frame

    def close(self) -> None:
        """Free the renderers; the env stays usable (they are made again on use)."""
        for name in ("_camera_renderer", "_overview"):
            renderer = getattr(self, name, None)
            if renderer is not None:
                renderer.close()
            setattr(self, name, None)

    # -- pickling --------------------------------------------------------------
    def __getstate__(self) -> dict[str, Any]:
        state = self.__dict__.copy()
        for name in ("_camera_renderer", "_overview", "_overview_option"):
            state.pop(name, None)
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)
        self._camera_renderer = None
        self._overview = None

    # -- contacts --------------------------------------------------------------
    def _reset_contacts(self) -> None:
        self._collisions = 0
        self._since_contact = math.inf

    def _touching_obstacle(self) -> bool:
        """Whether a robot geom touches an obstacle geom, through the set of such
        (robot, obstacle) pairs: the feet's or wheels' floor contacts are always
        there, and this runs every few physics steps."""
        ncon = self.data.ncon
        if ncon == 0:
            return False
        pairs = self._contact_pairs
        return any((a, b) in pairs for a, b in self.data.contact.geom[:ncon].tolist())

    def _update_contact(self, dt: float) -> bool:
        """After ``dt`` simulated seconds: whether a new collision began (a contact
        after at least ``collision_gap_s`` without any); counts it."""
        if self._touching_obstacle():
            new = self._since_contact >= self.collision_gap_s
            if new:
                self._collisions += 1
            self._since_contact = 0.0
            return new
        self._since_contact += dt
        return False

    # -- nearest obstacle ------------------------------------------------------
    def _near_setup(self, robot_top_m: float) -> None:
        """Precompute for ``nearest_obstacle``: the obstacle geoms that reach below
        ``robot_top_m`` (obstacles sit on the world body, so this is fixed per model),
        their footprint kind, box half sizes and circle radii."""
        m = self.model
        scratch = mujoco.MjData(m)
        mujoco.mj_kinematics(m, scratch)
        ids = np.flatnonzero(self._obstacle_geom)
        rot = scratch.geom_xmat[ids].reshape(-1, 3, 3)
        size, types = m.geom_size[ids], m.geom_type[ids]
        box = types == int(_G.mjGEOM_BOX)
        circle = np.isin(types, _CIRCLES)
        # Vertical half extent: boxes Σ_j |R_zj| size_j; vertical-axis circles by their
        # half height (capsules plus the cap); any other type by its bounding radius.
        half_z = np.select(
            [box, types == int(_G.mjGEOM_CAPSULE), types == int(_G.mjGEOM_SPHERE), circle],
            [
                np.einsum("nj,nj->n", np.abs(rot[:, 2, :]), size),
                size[:, 1] + size[:, 0],
                size[:, 0],
                size[:, 1],
            ],
            m.geom_rbound[ids],
        )
        low = scratch.geom_xpos[ids, 2] - half_z < robot_top_m
        self._near_ids = ids[low]
        self._near_box = box[low]
        self._near_half = size[low, :2].copy()  # box half sizes along its x and y
        radius = np.where(circle, size[:, 0], m.geom_rbound[ids])
        self._near_radius = radius[low]  # unused for boxes

    def _root_xy(self) -> npt.NDArray[np.float64]:
        """The root body's (x, y): the free joint's position."""
        xy: npt.NDArray[np.float64] = self.data.qpos[0:2]
        return xy

    def _nearest_obstacle(self) -> float:
        """Horizontal distance from the root to the nearest low obstacle footprint
        (class docstring), negative inside one; inf if there is none."""
        if self._near_ids.size == 0:
            return math.inf
        return float(self._obstacle_distances().min())

    def _obstacle_distances(self) -> npt.NDArray[np.float64]:
        """Horizontal distance from the root to each footprint of ``_near_ids`` (same
        order), negative inside one."""
        ids = self._near_ids
        d = self.data
        rel = self._root_xy() - d.geom_xpos[ids, :2]
        rot = d.geom_xmat[ids].reshape(-1, 3, 3)
        # Boxes: the point in the box frame (the horizontal parts of its x and y axes).
        local = np.stack(
            [np.einsum("ni,ni->n", rel, rot[:, :2, 0]), np.einsum("ni,ni->n", rel, rot[:, :2, 1])],
            axis=1,
        )
        q = np.abs(local) - self._near_half
        box = np.linalg.norm(np.maximum(q, 0.0), axis=1) + np.minimum(q.max(axis=1), 0.0)
        circle = np.linalg.norm(rel, axis=1) - self._near_radius
        out: npt.NDArray[np.float64] = np.where(self._near_box, box, circle)
        return out

    # -- pose ------------------------------------------------------------------
    def _root_pose(self) -> tuple[float, float, float]:
        """(x, y, yaw) of the root's free joint (yaw from its quaternion)."""
        q = self.data.qpos
        yaw = math.atan2(2 * (q[3] * q[6] + q[4] * q[5]), 1 - 2 * (q[5] ** 2 + q[6] ** 2))
        return float(q[0]), float(q[1]), yaw
