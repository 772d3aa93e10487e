"""The distance-map tracer in numpy: the oracle for effects/displacement/trace.glsl.

Every function mirrors its GLSL namesake on arrays of rays, with the GL fetch emulated in
float64: LINEAR filtering, REPEAT (or CLAMP_TO_EDGE) across u and v, and depth clamped to
the outer voxel centres, as the shader does. Texture coordinates are (u, v, w): w = 1 at the
top of the relief, 0 at the bottom; the volume is [d][h][w] as uploaded, or `layers` volumes
of depth d / layers stacked along its depth (trace.glsl's volumeLayer), `layer` 0 at the bottom.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

F64 = NDArray[np.float64]


def _axis(coord: F64, n: int, repeat: bool) -> tuple[NDArray[np.int64], NDArray[np.int64], F64]:
    """Lower and upper texel index and weight of a LINEAR fetch along one axis."""
    x = coord * n - 0.5
    x0 = np.floor(x)
    f = x - x0
    i0 = x0.astype(np.int64)
    i1 = i0 + 1
    if repeat:
        return np.mod(i0, n), np.mod(i1, n), f
    return np.clip(i0, 0, n - 1), np.clip(i1, 0, n - 1), f


def distance_at(vol: np.ndarray, p: F64, repeat: bool = True, layer: int = 0, layers: int = 1) -> F64:
    """Trilinear fetch of `vol` [d][h][w] at texture coordinates p [..., 3] (distanceAt)."""
    d, h, w = vol.shape
    bias, half = layer / layers, 0.5 / d
    z = np.clip(p[..., 2] / layers + bias, bias + half, bias + 1.0 / layers - half)
    x0, x1, fx = _axis(p[..., 0], w, repeat)
    y0, y1, fy = _axis(p[..., 1], h, repeat)
    z0, z1, fz = _axis(z, d, False)
    v = np.asarray(vol, dtype=np.float64)

    def lerp_x(zi: NDArray[np.int64], yi: NDArray[np.int64]) -> F64:
        return np.asarray(v[zi, yi, x0] * (1 - fx) + v[zi, yi, x1] * fx)

    c0 = lerp_x(z0, y0) * (1 - fy) + lerp_x(z0, y1) * fy
    c1 = lerp_x(z1, y0) * (1 - fy) + lerp_x(z1, y1) * fy
    return np.asarray(c0 * (1 - fz) + c1 * fz)


def trace_offset(shape: tuple[int, int, int], dir_tex: F64, layers: int = 1) -> F64:
    """Per-step offset for texture-space directions [..., 3] (traceOffset)."""
    d, h, w = shape[0] / layers, shape[1], shape[2]
    size = np.array([w, h, d], dtype=np.float64)
    voxel = dir_tex * size
    voxel = voxel / np.linalg.norm(voxel, axis=-1, keepdims=True)
    return np.asarray(voxel * np.array([d / w, d / h, 1.0]))


def trace_distance(vol: np.ndarray, start: F64, offset: F64, iterations: int, repeat: bool = True,
                   layer: int = 0, layers: int = 1) -> tuple[F64, NDArray[np.int64]]:
    """(hit, steps): `iterations` distance steps (traceDistance); steps moved > 0.01 voxel."""
    eps = 0.01 / (vol.shape[0] / layers)
    tc = np.array(start, dtype=np.float64)
    steps = np.zeros(tc.shape[:-1], dtype=np.int64)
    for i in range(iterations):
        dist = distance_at(vol, tc, repeat, layer, layers)
        steps = np.where(dist > eps, i + 1, steps)
        tc = tc + dist[..., None] * offset
    return tc, steps


def trace_brute(vol: np.ndarray, start: F64, offset: F64, count: int = 1024, repeat: bool = True,
                refine: int = 8, layer: int = 0, layers: int = 1) -> F64:
    """Reference march (traceBrute): `count` equal steps to the bottom, first sample within
    0.02 voxel of the surface, then `refine` bisection halvings."""
    eps = 0.02 / (vol.shape[0] / layers)
    start = np.asarray(start, dtype=np.float64)
    t_end = start[..., 2] / np.maximum(-offset[..., 2], 1e-6)
    dt = t_end / count
    t0 = np.zeros_like(t_end)
    t1 = t_end.copy()
    found = np.zeros(t_end.shape, dtype=bool)
    for i in range(1, count + 1):
        t = dt * i
        inside = distance_at(vol, start + t[..., None] * offset, repeat, layer, layers) <= eps
        new = inside & ~found
        t1 = np.where(new, t, t1)
        found |= inside
        t0 = np.where(found, t0, t)
        if found.all():
            break
    for _ in range(refine):
        tm = 0.5 * (t0 + t1)
        inside = distance_at(vol, start + tm[..., None] * offset, repeat, layer, layers) <= eps
        t1 = np.where(inside, tm, t1)
        t0 = np.where(inside, t0, tm)
    return np.asarray(start + t1[..., None] * offset)


def direction_at_angle(theta_deg: float, azimuth_deg: float, shape: tuple[int, int, int]) -> F64:
    """A texture-space ray direction (into the surface) at `theta_deg` from the normal, measured
    in voxel space (isotropic voxels), so that tests speak of real viewing angles."""
    d, h, w = shape
    t, a = np.radians(theta_deg), np.radians(azimuth_deg)
    voxel = np.array([np.sin(t) * np.cos(a), np.sin(t) * np.sin(a), -np.cos(t)])
    return np.asarray(voxel / np.array([w, h, d], dtype=np.float64))
