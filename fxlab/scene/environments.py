"""HDR cube-map environments: the lit studio (soft boxes over a gradient) and the ray-cast room.

Split out of fxlab.scene.textures: each environment is an analytic radiance function of
direction (studio_radiance, room_radiance) plus its cube-map generator sampling it at
cube_texel_directions, so tests can compare sampled cubes against the analytic values.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fxlab.scene.camera import cube_texel_directions
from fxlab.scene.mesh import SceneError
from fxlab.scene.noise_fields import _smoothstep, hash_u32
from fxlab.scene.patterns import _rgb

F32 = NDArray[np.float32]
F64 = NDArray[np.float64]


@dataclass(frozen=True)
class SoftBox:
    """A rectangular area light of the studio: centre direction, angular width x height in degrees."""

    direction: tuple[float, ...]
    size: tuple[float, ...] = (30.0, 30.0)
    intensity: float = 4.0
    color: tuple[float, ...] = (1.0, 1.0, 1.0)
    softness: float = 0.15  # fraction of the half-size over which the edge fades


DEFAULT_SOFTBOXES: tuple[SoftBox, ...] = (
    SoftBox((1.0, 0.7, 1.0), (40.0, 28.0), 6.0, (1.0, 0.97, 0.92)),  # key
    SoftBox((-1.0, 0.3, 0.7), (30.0, 40.0), 1.5, (0.9, 0.95, 1.0)),  # fill
    SoftBox((0.0, 0.5, -1.0), (70.0, 12.0), 4.0),  # rim
    SoftBox((0.0, 1.0, 0.0), (40.0, 40.0), 2.0),  # top
)


def _box_frame(c: F64) -> tuple[F64, F64]:
    ref = np.array([0.0, 1.0, 0.0]) if abs(c[1]) < 0.99 else np.array([0.0, 0.0, -1.0])
    right = np.cross(c, ref)
    right /= np.linalg.norm(right)
    return right, np.cross(right, c)


def studio_radiance(
    d: ArrayLike,
    top: Sequence[float] = (0.35, 0.37, 0.4),
    horizon: Sequence[float] = (0.18, 0.18, 0.2),
    bottom: Sequence[float] = (0.04, 0.04, 0.045),
    boxes: Sequence[SoftBox] = DEFAULT_SOFTBOXES,
    exposure: float = 1.0,
) -> F64:
    """RGB radiance of the studio for (..., 3) directions: a soft gradient plus rectangular soft boxes."""
    dd = np.asarray(d, np.float64)
    dd = dd / np.linalg.norm(dd, axis=-1, keepdims=True)
    y = dd[..., 1:2]
    t_up = np.clip(y, 0.0, 1.0) ** 0.6
    t_dn = 1.0 - np.exp(-8.0 * np.clip(-y, 0.0, None))
    hz = _rgb(horizon)
    col = np.where(y >= 0, hz + (_rgb(top) - hz) * t_up, hz + (_rgb(bottom) - hz) * t_dn)
    for b in boxes:
        c = np.asarray(b.direction, np.float64)
        c = c / np.linalg.norm(c)
        right, up = _box_frame(c)
        hx, hy = (math.radians(float(x)) / 2.0 for x in b.size)
        front = dd @ c
        ax = np.abs(np.arctan2(dd @ right, front))
        ay = np.abs(np.arctan2(dd @ up, front))
        soft = b.softness
        mask = (1.0 - _smoothstep(hx * (1 - soft), hx, ax)) * (1.0 - _smoothstep(hy * (1 - soft), hy, ay))
        mask = np.where(front > 0, mask, 0.0)
        col = col + mask[..., None] * b.intensity * _rgb(b.color)
    return np.asarray(col * exposure)


def env_studio(
    size: int = 64,
    top: Sequence[float] = (0.35, 0.37, 0.4),
    horizon: Sequence[float] = (0.18, 0.18, 0.2),
    bottom: Sequence[float] = (0.04, 0.04, 0.045),
    boxes: Sequence[SoftBox] = DEFAULT_SOFTBOXES,
    exposure: float = 1.0,
) -> F32:
    """[6][n][n][3] HDR studio cube map (see studio_radiance)."""
    dirs = cube_texel_directions(size)
    return studio_radiance(dirs, top, horizon, bottom, boxes, exposure).astype(np.float32)


def _ray_box(e: F64, d: F64, lo: F64, hi: F64) -> tuple[F64, NDArray[np.int64]]:
    """Entry distance of rays from outside into an AABB (inf on a miss) and the entry axis (signed 1..3)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / d
        t1 = (lo - e) * inv
        t2 = (hi - e) * inv
    tmin = np.minimum(t1, t2)
    tmax = np.maximum(t1, t2)
    tmin = np.where(np.isnan(tmin), -np.inf, tmin)
    tmax = np.where(np.isnan(tmax), np.inf, tmax)
    t_enter = tmin.max(axis=-1)
    t_exit = tmax.min(axis=-1)
    axis = tmin.argmax(axis=-1)
    hit = (t_enter <= t_exit) & (t_enter > 0)
    sign = np.where(np.take_along_axis(d, axis[..., None], -1)[..., 0] > 0, -1, 1)
    return np.where(hit, t_enter, np.inf), (axis + 1) * sign


def room_radiance(
    d: ArrayLike,
    room: Sequence[float] = (5.0, 3.0, 5.0),
    eye: Sequence[float] = (0.0, 1.0, 0.0),
    floor: Sequence[float] = (0.36, 0.25, 0.17),
    wall: Sequence[float] = (0.62, 0.6, 0.56),
    ceiling: Sequence[float] = (0.8, 0.8, 0.8),
    light: float = 5.0,
    window: bool = True,
    toolbox: bool = True,
    toolbox_position: Sequence[float] = (1.2, 0.0, -1.5),
    toolbox_size: Sequence[float] = (0.5, 0.25, 0.22),
    toolbox_color: Sequence[float] = (0.75, 0.06, 0.04),
) -> F64:
    """RGB radiance seen from `eye` inside a box room, by ray casting the room (and a red toolbox)."""
    dd = np.asarray(d, np.float64)
    dd = dd / np.linalg.norm(dd, axis=-1, keepdims=True)
    w, h, dep = (float(x) for x in room)
    e = np.asarray(eye, np.float64)
    lo = np.array([-w / 2, 0.0, -dep / 2])
    hi = np.array([w / 2, h, dep / 2])
    if np.any(e <= lo) or np.any(e >= hi):
        raise SceneError(f"env_room: eye {list(e)} is not inside the room {list(room)}")
    with np.errstate(divide="ignore", invalid="ignore"):
        tw = np.where(dd > 0, (hi - e) / dd, np.where(dd < 0, (lo - e) / dd, np.inf))
    axis = tw.argmin(axis=-1)
    t = tw.min(axis=-1)
    p = e + t[..., None] * dd
    neg = np.take_along_axis(dd, axis[..., None], -1)[..., 0] < 0
    out = np.zeros(dd.shape)
    # Floor: planks along x with per-plank tone and dark seams.
    is_floor = (axis == 1) & neg
    plank = np.floor(p[..., 2] / 0.2).astype(np.int64)
    tone = 0.8 + 0.3 * (hash_u32(plank, seed=7) / 4294967296.0)
    seam = 1.0 - 0.5 * (
        1.0 - _smoothstep(0.0, 0.012, np.abs(p[..., 2] / 0.2 - np.round(p[..., 2] / 0.2)) * 0.2)
    )
    lit = 1.0 / (1.0 + (p[..., 0] ** 2 + p[..., 2] ** 2) / (0.5 * w * dep))
    out = np.where(is_floor[..., None], _rgb(floor) * (tone * seam * (0.5 + 0.8 * lit))[..., None], out)
    # Ceiling with an emissive panel in the middle.
    is_ceil = (axis == 1) & ~neg
    panel = (1.0 - _smoothstep(0.55, 0.6, np.abs(p[..., 0]))) * (
        1.0 - _smoothstep(0.55, 0.6, np.abs(p[..., 2]))
    )
    ceil_col = _rgb(ceiling)[None] * 0.6 + panel[..., None] * light * np.array([1.0, 0.97, 0.9])
    out = np.where(is_ceil[..., None], ceil_col.reshape(out.shape), out)
    # Walls: brighter towards the ceiling light; optional window in the -Z wall.
    is_wall = axis != 1
    shade = 0.45 + 0.45 * (p[..., 1] / h)
    wall_col = _rgb(wall) * shade[..., None]
    if window:
        in_win = (
            (axis == 2)
            & neg
            & (np.abs(p[..., 0] + 0.25 * w) < 0.2 * w)
            & (p[..., 1] > 0.35 * h)
            & (p[..., 1] < 0.8 * h)
        )
        wall_col = np.where(in_win[..., None], np.array([2.2, 2.5, 3.0]), wall_col)
    out = np.where(is_wall[..., None], wall_col, out)
    if toolbox:
        tp = np.asarray(toolbox_position, np.float64)
        ts = np.asarray(toolbox_size, np.float64)
        blo = tp + np.array([-ts[0] / 2, 0.0, -ts[2] / 2])
        bhi = tp + np.array([ts[0] / 2, ts[1], ts[2] / 2])
        tb, face = _ray_box(np.broadcast_to(e, dd.shape), dd, blo, bhi)
        hit = tb < t
        face_shade = np.select([face == 2, np.abs(face) == 1, np.abs(face) == 3], [1.0, 0.6, 0.75], 0.4)
        out = np.where(hit[..., None], _rgb(toolbox_color) * face_shade[..., None], out)
    return np.asarray(out)


def env_room(size: int = 64, **kwargs: Any) -> F32:
    """[6][n][n][3] cube map of a room seen from `eye`; keyword arguments as room_radiance."""
    return room_radiance(cube_texel_directions(size), **kwargs).astype(np.float32)
