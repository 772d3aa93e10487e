"""Deterministic noise building blocks: the integer hash, value and gradient noise, fbm, veins.

Split out of fxlab.scene.textures so the tileable noise fields (pure functions of tile
coordinates, no global random state) can be used on their own, e.g. by tools that bake
textures, without the generator table and the cube environments.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fxlab.scene.mesh import SceneError

F64 = NDArray[np.float64]
U32 = NDArray[np.uint32]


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


def _smoothstep(e0: float | F64, e1: float | F64, x: F64) -> F64:
    t = np.clip((x - e0) / (np.asarray(e1) - e0), 0.0, 1.0)
    return np.asarray(t * t * (3.0 - 2.0 * t))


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
