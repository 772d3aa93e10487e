"""Deterministic procedural textures: the inputs an effect can declare with ``generator:`` instead of a file.

``generate_texture(name, args)`` returns float32 numpy arrays in GL texel order (row 0 is
v = 0, the bottom of the image; see fxlab.gl.textures): 2d textures ``[h][w][c]`` in 0..1,
cube maps ``[6][n][n][c]`` (faces +X, -X, +Y, -Y, +Z, -Z; row = t*n, column = s*n), HDR
(values above 1) for environments. Texel (row, col) of a cube face holds the value of the
direction ``cube_texel_directions`` gives it, the inverse of ``cube_face_for_direction``, so
a sampled cube reproduces the analytic environment and edges between faces match.

Everything is a pure function of the arguments: an integer hash (no global random state)
drives the noise, so the same arguments give the same bytes on every machine.

Every generator takes ``channels`` (1-4): the output is cut or padded to that many (grey
spreads to rgb, alpha pads with 1), so it fits the resource's format.

==================== ===========================================================================
generator            arguments (defaults)
==================== ===========================================================================
constant             color [1, 1, 1, 1] (1-4 numbers), size 1 (n or [w, h]); channels = len(color)
ramp                 thin [1, 0.75, 0.55] (t = 0), thick [0.45, 0.03, 0.02] (t = 1), stops [] (list
                     of [position, colour] in between), width 256, height 1; channels 4.
                     Texel i holds the colour at its centre (i + 0.5) / width, so LINEAR sampling
                     at t reproduces the piecewise-linear ramp exactly between the end texels
checker              size 256, squares 8 (n or [nx, ny]), a [1, 1, 1], b [0, 0, 0]; channels 4;
                     the square at uv (0, 0) is a
noise                size 256, frequency 8 (lattice cells per tile, integer), octaves 4,
                     persistence 0.5, lacunarity 2 (octave frequencies rounded to integers),
                     seed 0, kind gradient|value; channels 1; tiles seamlessly, values in 0..1
veins                size 256, frequency 4, octaves 3, width 0.06 (line width in noise units),
                     warp 0.6, seed 0, branches 0.6 (strength of the finer vein layer);
                     channels 1; 1 on a vein, 0 between; tiles seamlessly
normal_from_height   height {generator: noise, args: {...}} (a nested generator, or a numpy array
                     [h][w] when called from Python), depth 0.05 (bump height in tile widths),
                     wrap repeat|clamp; channels 4: rgb = 0.5 + 0.5 * tangent-space normal
                     (x along u, y along v, z out), a = height
env_studio           size 64, exposure 1, top, horizon, bottom (background gradient colours),
                     boxes (list of {direction, size [w, h] degrees, intensity, color,
                     softness}; default: key, fill, rim and top soft boxes); channels 4; cube
env_room             size 64, room [5, 3, 5] (floor at y = 0, centred on x and z), eye [0, 1, 0],
                     floor, wall, ceiling colours, light 5 (ceiling panel radiance), window true
                     (a bright window in the -Z wall), toolbox true, toolbox_position [1.2, 0,
                     -1.5], toolbox_size [0.5, 0.25, 0.22], toolbox_color [0.75, 0.06, 0.04];
                     channels 4; cube
==================== ===========================================================================
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fxlab.scene.camera import cube_texel_directions
from fxlab.scene.mesh import ArgReader, SceneError, unknown_name_message

F32 = NDArray[np.float32]
F64 = NDArray[np.float64]
U32 = NDArray[np.uint32]

MAX_SIZE = 8192


# --- integer hash and noise ------------------------------------------------------------------


def hash_u32(*keys: ArrayLike, seed: int = 0) -> U32:
    """Well-mixed uint32 hash of integer arrays (broadcast together): murmur3's finaliser over a combine."""
    arrays = np.broadcast_arrays(*[np.atleast_1d(np.asarray(k, dtype=np.int64)) for k in keys])
    h = np.full(arrays[0].shape, (seed * 0x9E3779B1 + 0x7F4A7C15) & 0xFFFFFFFF, dtype=np.uint64)
    for k in arrays:
        h ^= (k.astype(np.uint64) & 0xFFFFFFFF) * np.uint64(0xCC9E2D51) & np.uint64(0xFFFFFFFF)
        h = ((h << np.uint64(13)) | (h >> np.uint64(19))) & np.uint64(0xFFFFFFFF)
        h = (h * np.uint64(5) + np.uint64(0xE6546B64)) & np.uint64(0xFFFFFFFF)
    h ^= h >> np.uint64(16)
    h = (h * np.uint64(0x85EBCA6B)) & np.uint64(0xFFFFFFFF)
    h ^= h >> np.uint64(13)
    h = (h * np.uint64(0xC2B2AE35)) & np.uint64(0xFFFFFFFF)
    h ^= h >> np.uint64(16)
    return h.astype(np.uint32)


def _fade(t: F64) -> F64:
    return np.asarray(t * t * t * (t * (t * 6.0 - 15.0) + 10.0))


def value_noise(x: ArrayLike, y: ArrayLike, period: int, seed: int = 0) -> F64:
    """Value noise in [0, 1) on an integer lattice that repeats every `period` cells in x and y."""
    xa, ya = np.broadcast_arrays(np.asarray(x, np.float64), np.asarray(y, np.float64))
    x0, y0 = np.floor(xa), np.floor(ya)
    fx, fy = _fade(xa - x0), _fade(ya - y0)
    ix0, iy0 = np.mod(x0, period).astype(np.int64), np.mod(y0, period).astype(np.int64)
    ix1, iy1 = np.mod(ix0 + 1, period), np.mod(iy0 + 1, period)

    def v(ix: NDArray[np.int64], iy: NDArray[np.int64]) -> F64:
        return np.asarray(hash_u32(ix, iy, seed=seed).reshape(xa.shape) / 4294967296.0)

    a = v(ix0, iy0) + (v(ix1, iy0) - v(ix0, iy0)) * fx
    b = v(ix0, iy1) + (v(ix1, iy1) - v(ix0, iy1)) * fx
    return np.asarray(a + (b - a) * fy)


def gradient_noise(x: ArrayLike, y: ArrayLike, period: int, seed: int = 0) -> F64:
    """Perlin-style gradient noise, about [-0.71, 0.71], zero at lattice points, period `period` cells."""
    xa, ya = np.broadcast_arrays(np.asarray(x, np.float64), np.asarray(y, np.float64))
    x0, y0 = np.floor(xa), np.floor(ya)
    dx, dy = xa - x0, ya - y0
    ix0, iy0 = np.mod(x0, period).astype(np.int64), np.mod(y0, period).astype(np.int64)
    ix1, iy1 = np.mod(ix0 + 1, period), np.mod(iy0 + 1, period)

    def g(ix: NDArray[np.int64], iy: NDArray[np.int64], ox: F64, oy: F64) -> F64:
        ang = hash_u32(ix, iy, seed=seed).reshape(xa.shape) * (2.0 * math.pi / 4294967296.0)
        return np.asarray(np.cos(ang) * ox + np.sin(ang) * oy)

    fx, fy = _fade(dx), _fade(dy)
    a = g(ix0, iy0, dx, dy) + (g(ix1, iy0, dx - 1, dy) - g(ix0, iy0, dx, dy)) * fx
    b = g(ix0, iy1, dx, dy - 1) + (g(ix1, iy1, dx - 1, dy - 1) - g(ix0, iy1, dx, dy - 1)) * fx
    return np.asarray(a + (b - a) * fy)


def octave_frequencies(frequency: int, octaves: int, lacunarity: float) -> list[int]:
    """Integer lattice frequency per octave: integers keep every octave tileable."""
    return [max(1, round(frequency * lacunarity**o)) for o in range(octaves)]


def fbm(
    u: ArrayLike,
    v: ArrayLike,
    frequency: int = 8,
    octaves: int = 4,
    persistence: float = 0.5,
    lacunarity: float = 2.0,
    seed: int = 0,
    kind: str = "gradient",
    signed: bool = False,
) -> F64:
    """Fractal sum of noise at tile coordinates (u, v); periodic with period 1 in both.

    Unsigned results lie in [0, 1] (0.5 mean); signed gradient results are roughly [-1, 1].
    """
    if kind not in ("gradient", "value"):
        raise SceneError(f"noise kind must be gradient or value, got {kind!r}")
    ua, va = np.broadcast_arrays(np.asarray(u, np.float64), np.asarray(v, np.float64))
    total = np.zeros(ua.shape)
    norm = 0.0
    amp = 1.0
    for o, f in enumerate(octave_frequencies(frequency, octaves, lacunarity)):
        s = (seed * 1013 + o * 7919) & 0x7FFFFFFF
        if kind == "value":
            n = value_noise(ua * f, va * f, f, s) * 2.0 - 1.0
        else:
            n = gradient_noise(ua * f, va * f, f, s) / 0.7071
        total += amp * n
        norm += amp
        amp *= persistence
    total /= norm
    return total if signed else np.asarray(np.clip(0.5 + 0.5 * total, 0.0, 1.0))


def texel_grid(width: int, height: int) -> tuple[F64, F64]:
    """(u, v) of texel centres as [h][w] arrays, row 0 = v near 0."""
    u = (np.arange(width) + 0.5) / width
    v = (np.arange(height) + 0.5) / height
    uu, vv = np.meshgrid(u, v)
    return uu, vv


# --- helpers ---------------------------------------------------------------------------------


def _size2(r: ArgReader, key: str, default: int | tuple[int, int]) -> tuple[int, int]:
    d = (default, default) if isinstance(default, int) else default
    if r.has(key) and not isinstance(r.raw(key), Sequence | np.ndarray):
        n = r.integer(key, d[0], lo=1, hi=MAX_SIZE)
        return n, n
    w, h = r.ints(key, d, 2, lo=1)
    if w > MAX_SIZE or h > MAX_SIZE:
        raise r.error(key, f"must be at most {MAX_SIZE}, got {[w, h]}")
    return w, h


def _color(r: ArgReader, key: str, default: Sequence[float]) -> tuple[float, ...]:
    return r.vec(key, default, (1, 2, 3, 4), scalar=True)


def _rgb(c: ArrayLike) -> F64:
    """A colour of 1-4 components as rgb (grey spreads)."""
    a = np.asarray(c, dtype=np.float64)
    return a[:3] if a.size >= 3 else np.full(3, a[0])


def to_channels(img: ArrayLike, channels: int) -> F32:
    """Cut or pad the last axis to `channels`: 1 -> grey into rgb, missing alpha -> 1, missing g/b -> 0."""
    a = np.asarray(img, dtype=np.float32)
    c = a.shape[-1]
    if c == channels:
        return np.ascontiguousarray(a)
    if c > channels:
        return np.ascontiguousarray(a[..., :channels])
    parts = [a]
    if c == 1 and channels >= 3:
        parts = [a, a, a]
        c = 3
    elif c == 1 and channels == 2:
        parts = [a, np.zeros_like(a)]
        c = 2
    if c == 2 and channels >= 3:
        parts.append(np.zeros_like(a[..., :1]))
        c = 3
    if c == 3 and channels == 4:
        parts.append(np.ones_like(a[..., :1]))
    return np.ascontiguousarray(np.concatenate(parts, axis=-1)[..., :channels])


def _smoothstep(e0: float | F64, e1: float | F64, x: F64) -> F64:
    t = np.clip((x - e0) / (np.asarray(e1) - e0), 0.0, 1.0)
    return np.asarray(t * t * (3.0 - 2.0 * t))


# --- 2d generators ---------------------------------------------------------------------------


def constant(color: Sequence[float] = (1.0, 1.0, 1.0, 1.0), size: tuple[int, int] = (1, 1)) -> F32:
    w, h = size
    return np.ascontiguousarray(np.broadcast_to(np.asarray(color, np.float32), (h, w, len(color))))


def ramp(
    thin: Sequence[float] = (1.0, 0.75, 0.55),
    thick: Sequence[float] = (0.45, 0.03, 0.02),
    stops: Sequence[tuple[float, Sequence[float]]] = (),
    width: int = 256,
    height: int = 1,
) -> F32:
    """[height][width][3 or 4]: texel i holds the piecewise-linear ramp thin -> thick at (i + 0.5) / w."""
    n = max(len(thin), len(thick), *(len(c) for _, c in stops)) if stops else max(len(thin), len(thick))
    n = 4 if n == 4 else 3

    def col(c: Sequence[float]) -> F64:
        a = np.asarray(c, np.float64)
        rgb = a[:3] if a.size >= 3 else np.full(3, a[0])
        return np.append(rgb, a[3] if a.size == 4 else 1.0)[:n]

    pos = [0.0] + [float(p) for p, _ in stops] + [1.0]
    cols = [col(thin)] + [col(c) for _, c in stops] + [col(thick)]
    if any(b < a for a, b in zip(pos, pos[1:], strict=False)):
        raise SceneError("ramp: stop positions must be increasing within [0, 1]")
    t = (np.arange(width) + 0.5) / width
    row = np.stack([np.interp(t, pos, [c[k] for c in cols]) for k in range(n)], axis=-1)
    return np.ascontiguousarray(np.broadcast_to(row, (height, width, n)).astype(np.float32))


def checker(
    size: tuple[int, int] = (256, 256),
    squares: tuple[int, int] = (8, 8),
    a: Sequence[float] = (1.0, 1.0, 1.0),
    b: Sequence[float] = (0.0, 0.0, 0.0),
) -> F32:
    w, h = size
    uu, vv = texel_grid(w, h)
    odd = (np.floor(uu * squares[0]).astype(np.int64) + np.floor(vv * squares[1]).astype(np.int64)) % 2 == 1
    ca, cb = np.asarray(a, np.float64), np.asarray(b, np.float64)
    if ca.size != cb.size:
        ca, cb = _rgb(ca), _rgb(cb)
    return np.where(odd[..., None], cb, ca).astype(np.float32)


def noise(
    size: tuple[int, int] = (256, 256),
    frequency: int = 8,
    octaves: int = 4,
    persistence: float = 0.5,
    lacunarity: float = 2.0,
    seed: int = 0,
    kind: str = "gradient",
) -> F32:
    """[h][w][1] tileable fractal noise in 0..1."""
    uu, vv = texel_grid(*size)
    return fbm(uu, vv, frequency, octaves, persistence, lacunarity, seed, kind)[..., None].astype(np.float32)


def veins_field(
    u: ArrayLike,
    v: ArrayLike,
    frequency: int = 4,
    octaves: int = 3,
    width: float = 0.06,
    warp: float = 0.6,
    seed: int = 0,
    branches: float = 0.6,
) -> F64:
    """Vein intensity at tile coordinates: thin lines on the zero set of warped noise (periodic in u, v)."""
    ua, va = np.broadcast_arrays(np.asarray(u, np.float64), np.asarray(v, np.float64))
    # Domain warp with tileable noise keeps the result tileable and bends the lines organically.
    wu = fbm(ua, va, max(1, frequency // 2), 2, 0.5, 2.0, seed + 101, signed=True)
    wv = fbm(ua, va, max(1, frequency // 2), 2, 0.5, 2.0, seed + 202, signed=True)
    pu = ua + warp * wu / frequency
    pv = va + warp * wv / frequency
    main = fbm(pu, pv, frequency, octaves, 0.45, 2.0, seed, signed=True)
    fine = fbm(pu, pv, frequency * 3, max(octaves - 1, 1), 0.45, 2.0, seed + 303, signed=True)
    line_main = 1.0 - _smoothstep(0.0, width, np.abs(main))
    line_fine = 1.0 - _smoothstep(0.0, width * 0.6, np.abs(fine))
    return np.asarray(np.maximum(line_main, branches * line_fine))


def veins(
    size: tuple[int, int] = (256, 256),
    frequency: int = 4,
    octaves: int = 3,
    width: float = 0.06,
    warp: float = 0.6,
    seed: int = 0,
    branches: float = 0.6,
) -> F32:
    """[h][w][1] tileable vein mask for skin: 1 on a vein, 0 between."""
    uu, vv = texel_grid(*size)
    out = veins_field(uu, vv, frequency, octaves, width, warp, seed, branches)
    return out[..., None].astype(np.float32)


def normal_from_height(height: ArrayLike, depth: float = 0.05, wrap: str = "repeat") -> F32:
    """[h][w][4] tangent-space normal map (rgb = 0.5 + 0.5 n) with the height in alpha.

    Slopes are per tile width, so `depth` is the bump height as a fraction of the tile and the
    result does not depend on the resolution. x follows +u (the tangent), y follows +v.
    """
    hgt = np.asarray(height, dtype=np.float64)
    if hgt.ndim == 3:
        hgt = hgt[..., 0]
    if hgt.ndim != 2:
        raise SceneError(f"normal_from_height: height must be [h][w], got shape {hgt.shape}")
    rows, cols = hgt.shape
    if wrap == "repeat":
        dh_du = (np.roll(hgt, -1, axis=1) - np.roll(hgt, 1, axis=1)) * (cols / 2.0)
        dh_dv = (np.roll(hgt, -1, axis=0) - np.roll(hgt, 1, axis=0)) * (rows / 2.0)
    elif wrap == "clamp":
        p = np.pad(hgt, 1, mode="edge")
        dh_du = (p[1:-1, 2:] - p[1:-1, :-2]) * (cols / 2.0)
        dh_dv = (p[2:, 1:-1] - p[:-2, 1:-1]) * (rows / 2.0)
    else:
        raise SceneError(f"normal_from_height: wrap must be repeat or clamp, got {wrap!r}")
    n = np.stack([-depth * dh_du, -depth * dh_dv, np.ones_like(hgt)], axis=-1)
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    return np.concatenate([0.5 + 0.5 * n, hgt[..., None]], axis=-1).astype(np.float32)


# --- environments (cube maps) ----------------------------------------------------------------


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


# --- dispatch --------------------------------------------------------------------------------


def _gen_constant(r: ArgReader) -> tuple[F32, int]:
    color = _color(r, "color", (1.0, 1.0, 1.0, 1.0))
    size = _size2(r, "size", 1)
    r.finish()
    return constant(color, size), len(color)


def _gen_ramp(r: ArgReader) -> tuple[F32, int]:
    thin = _color(r, "thin", (1.0, 0.75, 0.55))
    thick = _color(r, "thick", (0.45, 0.03, 0.02))
    raw = r.raw("stops", [])
    if not isinstance(raw, Sequence) or isinstance(raw, str):
        raise r.error("stops", f"must be a list of [position, colour], got {raw!r}")
    stops: list[tuple[float, tuple[float, ...]]] = []
    for k, item in enumerate(raw):
        if isinstance(item, str) or not isinstance(item, Sequence) or len(item) != 2:
            raise r.error("stops", f"item {k} must be [position, colour], got {item!r}")
        sub = ArgReader(f"{r.what} stop {k}", {"position": item[0], "color": item[1]})
        stops.append((sub.number("position", 0.0, lo=0.0, hi=1.0), _color(sub, "color", (0.0,))))
    width = r.integer("width", 256, lo=1, hi=MAX_SIZE)
    height = r.integer("height", 1, lo=1, hi=MAX_SIZE)
    r.finish()
    return ramp(thin, thick, stops, width, height), 4


def _gen_checker(r: ArgReader) -> tuple[F32, int]:
    size = _size2(r, "size", 256)
    squares = tuple(r.ints("squares", (8, 8), 2, scalar=True, lo=1))
    a = _color(r, "a", (1.0, 1.0, 1.0))
    b = _color(r, "b", (0.0, 0.0, 0.0))
    r.finish()
    return checker(size, (squares[0], squares[1]), a, b), 4


def _noise_common(r: ArgReader, frequency: int, octaves: int) -> tuple[tuple[int, int], int, int, int]:
    return (
        _size2(r, "size", 256),
        r.integer("frequency", frequency, lo=1, hi=4096),
        r.integer("octaves", octaves, lo=1, hi=12),
        r.integer("seed", 0),
    )


def _gen_noise(r: ArgReader) -> tuple[F32, int]:
    size, freq, octaves, seed = _noise_common(r, 8, 4)
    persistence = r.number("persistence", 0.5, lo=0.0, hi=1.0)
    lacunarity = r.number("lacunarity", 2.0, lo=1.0, hi=8.0)
    kind = r.choice("kind", "gradient", ("gradient", "value"))
    r.finish()
    return noise(size, freq, octaves, persistence, lacunarity, seed, kind), 1


def _gen_veins(r: ArgReader) -> tuple[F32, int]:
    size, freq, octaves, seed = _noise_common(r, 4, 3)
    width = r.number("width", 0.06, positive=True)
    warp = r.number("warp", 0.6, lo=0.0, hi=4.0)
    branches = r.number("branches", 0.6, lo=0.0, hi=1.0)
    r.finish()
    return veins(size, freq, octaves, width, warp, seed, branches), 1


def _gen_normal_from_height(r: ArgReader) -> tuple[F32, int]:
    src = r.raw("height", {"generator": "noise", "args": {}})
    depth = r.number("depth", 0.05)
    wrap = r.choice("wrap", "repeat", ("repeat", "clamp"))
    r.finish()
    if isinstance(src, np.ndarray):
        height = src
    elif isinstance(src, Mapping):
        sub = ArgReader(f"{r.what} height", src)
        name = sub.choice("generator", "noise", [n for n in TEXTURE_GENERATORS if n not in _CUBE_GENERATORS])
        args = sub.raw("args", {})
        sub.finish()
        if not isinstance(args, Mapping):
            raise r.error("height", f"args must be a mapping, got {args!r}")
        height = generate_texture(name, args)
    else:
        raise r.error("height", f"must be {{generator: name, args: {{...}}}} or an array, got {src!r}")
    return normal_from_height(height, depth, wrap), 4


def _gen_env_studio(r: ArgReader) -> tuple[F32, int]:
    size = r.integer("size", 64, lo=1, hi=4096)
    exposure = r.number("exposure", 1.0, lo=0.0)
    top = _color(r, "top", (0.35, 0.37, 0.4))
    horizon = _color(r, "horizon", (0.18, 0.18, 0.2))
    bottom = _color(r, "bottom", (0.04, 0.04, 0.045))
    boxes: list[SoftBox] | tuple[SoftBox, ...] = DEFAULT_SOFTBOXES
    raw = r.raw("boxes")
    if raw is not None:
        if not isinstance(raw, Sequence) or isinstance(raw, str):
            raise r.error("boxes", f"must be a list of soft boxes, got {raw!r}")
        boxes = []
        for k, item in enumerate(raw):
            if not isinstance(item, Mapping):
                raise r.error("boxes", f"item {k} must be a mapping, got {item!r}")
            sub = ArgReader(f"{r.what} box {k}", item)
            direction = sub.vec("direction", (0.0, 1.0, 0.0), 3)
            if np.linalg.norm(direction) == 0:
                raise sub.error("direction", "must not be zero")
            boxes.append(
                SoftBox(
                    direction,
                    sub.vec("size", (30.0, 30.0), 2, scalar=True, positive=True, hi=179.0),
                    sub.number("intensity", 4.0, lo=0.0),
                    _color(sub, "color", (1.0, 1.0, 1.0)),
                    sub.number("softness", 0.15, lo=0.0, hi=1.0),
                )
            )
            sub.finish()
    r.finish()
    return env_studio(size, top, horizon, bottom, boxes, exposure), 4


def _gen_env_room(r: ArgReader) -> tuple[F32, int]:
    size = r.integer("size", 64, lo=1, hi=4096)
    kw: dict[str, object] = {
        "room": r.vec("room", (5.0, 3.0, 5.0), 3, positive=True),
        "eye": r.vec("eye", (0.0, 1.0, 0.0), 3),
        "floor": _color(r, "floor", (0.36, 0.25, 0.17)),
        "wall": _color(r, "wall", (0.62, 0.6, 0.56)),
        "ceiling": _color(r, "ceiling", (0.8, 0.8, 0.8)),
        "light": r.number("light", 5.0, lo=0.0),
        "window": r.flag("window", True),
        "toolbox": r.flag("toolbox", True),
        "toolbox_position": r.vec("toolbox_position", (1.2, 0.0, -1.5), 3),
        "toolbox_size": r.vec("toolbox_size", (0.5, 0.25, 0.22), 3, positive=True),
        "toolbox_color": _color(r, "toolbox_color", (0.75, 0.06, 0.04)),
    }
    r.finish()
    return env_room(size, **kw), 4


TEXTURE_GENERATORS: dict[str, Callable[[ArgReader], tuple[F32, int]]] = {
    "constant": _gen_constant,
    "ramp": _gen_ramp,
    "checker": _gen_checker,
    "noise": _gen_noise,
    "veins": _gen_veins,
    "normal_from_height": _gen_normal_from_height,
    "env_studio": _gen_env_studio,
    "env_room": _gen_env_room,
}
_CUBE_GENERATORS = frozenset({"env_studio", "env_room"})


def is_cube_generator(name: str) -> bool:
    """Whether `name` makes a cube map ([6][n][n][c]) rather than a 2d texture."""
    return name in _CUBE_GENERATORS


def generate_texture(name: str, args: Mapping[str, object] | None = None) -> F32:
    """Run texture generator `name` with `args`: float32 [h][w][c] (2d) or [6][n][n][c] (cube)."""
    if name not in TEXTURE_GENERATORS:
        raise SceneError(unknown_name_message("texture generator", str(name), TEXTURE_GENERATORS))
    reader = ArgReader(f"texture generator '{name}'", args)
    # Read channels first so a bad value is reported before any work.
    channels_given = reader.has("channels")
    channels = reader.integer("channels", 4, lo=1, hi=4)
    img, default_channels = TEXTURE_GENERATORS[name](reader)
    return to_channels(img, channels if channels_given else default_channels)
