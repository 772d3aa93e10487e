"""Equirectangular (latitude-longitude) HDR images to cube maps with a mip chain prefiltered by roughness.

Convention: image row 0 is straight up (+Y), the last row straight down; the centre column is
-Z (where the default camera looks) and column 0 meets the last column at +Z. Precisely:
u = 0.5 + atan2(x, -z) / 2pi, v = acos(y) / pi, so the image centre is the direction -Z (the
default camera's view) and +X lies a quarter turn to the right. `rotation` turns the
environment about +Y by that many degrees (positive: counter-clockwise seen from above);
`intensity` scales the radiance.

Prefiltering (one cosine-power lobe per mip): mip m of L carries roughness r = m / (L - 1) and
is the source convolved with the normalised lobe max(n . l, 0)^e, e = 2 / r^4 - 2, the
Blinn-Phong exponent of GGX alpha = r^2 (the usual mapping). Mip 0 is the unfiltered mirror.
Each output texel's weights are normalised over the solid angle of the source texels, so a
constant environment stays constant at every mip and the integral over the sphere is kept.
A lobe under half a texel of its mip wide is the 2x2 box average itself (solid-angle
weighted); wider lobes integrate the source box-averaged to the mip's size (at least 16,
at most 32 texels a side: the lobe is then wider than those texels, and the cost stays
6 x 32^2 weights per output texel).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from fxlab.scene.camera import cube_texel_directions
from fxlab.scene.mesh import SceneError

F32 = NDArray[np.float32]
F64 = NDArray[np.float64]

MAX_CUBE_SIZE = 512  # the prefilter is numpy on the CPU: 6 x 512^2 texels is its sensible top


def direction_to_equirect(d: F64) -> tuple[F64, F64]:
    """(u, v) in [0, 1) x [0, 1] of unit directions [..., 3] (see the module's convention)."""
    x, y, z = d[..., 0], d[..., 1], d[..., 2]
    u = 0.5 + np.arctan2(x, -z) / (2 * math.pi)
    v = np.arccos(np.clip(y, -1.0, 1.0)) / math.pi
    return np.mod(u, 1.0), v


def equirect_to_direction(u: F64, v: F64) -> F64:
    """Unit directions of equirect coordinates (the inverse of direction_to_equirect)."""
    phi = (np.asarray(u) - 0.5) * 2 * math.pi
    theta = np.asarray(v) * math.pi
    s = np.sin(theta)
    return np.stack([s * np.sin(phi), np.cos(theta), -s * np.cos(phi)], axis=-1)


def rotate_y(d: F64, degrees: float) -> F64:
    """Directions turned about +Y by `degrees` (counter-clockwise seen from above)."""
    a = math.radians(degrees)
    c, s = math.cos(a), math.sin(a)
    x, z = d[..., 0], d[..., 2]
    return np.stack([c * x + s * z, d[..., 1], -s * x + c * z], axis=-1)


def sample_equirect(image: F64, d: F64) -> F64:
    """Bilinear lookup of an equirect image [h][w][c] (row 0 up) at directions [..., 3]."""
    h, w = image.shape[:2]
    u, v = direction_to_equirect(d)
    x = u * w - 0.5
    y = np.clip(v * h - 0.5, 0.0, h - 1.0)
    x0 = np.floor(x).astype(np.int64)
    y0 = np.floor(y).astype(np.int64)
    fx, fy = (x - x0)[..., None], (y - y0)[..., None]
    x1, y1 = (x0 + 1) % w, np.minimum(y0 + 1, h - 1)
    x0 %= w
    top = image[y0, x0] * (1 - fx) + image[y0, x1] * fx
    bottom = image[y1, x0] * (1 - fx) + image[y1, x1] * fx
    return np.asarray(top * (1 - fy) + bottom * fy)


def texel_solid_angles(size: int) -> F64:
    """[6][size][size] solid angle of each cube texel (they sum to 4 pi)."""
    edges = np.linspace(-1.0, 1.0, size + 1)

    def area(a: F64, b: F64) -> F64:  # the integral of dA / (1 + x^2 + y^2)^1.5 from the centre to (a, b)
        return np.asarray(np.arctan2(a * b, np.sqrt(a * a + b * b + 1)))

    a0, b0 = np.meshgrid(edges[:-1], edges[:-1])
    a1, b1 = np.meshgrid(edges[1:], edges[1:])
    face = area(a1, b1) - area(a0, b1) - area(a1, b0) + area(a0, b0)
    return np.broadcast_to(face, (6, size, size)).copy()


def lobe_exponent(roughness: float) -> float:
    """The cosine-power exponent of a roughness (GGX alpha = r^2 -> Blinn-Phong 2 / alpha^2 - 2)."""
    return 2.0 / max(roughness, 1e-3) ** 4 - 2.0


def _box_down(cube: F64) -> F64:
    """2x2 texels to one, weighted by their solid angles: the integral over the sphere is kept exactly."""
    s = cube.shape[1] // 2
    w = texel_solid_angles(2 * s)[..., None]
    num = (cube * w).reshape(6, s, 2, s, 2, -1).sum(axis=(2, 4))
    return np.asarray(num / w.reshape(6, s, 2, s, 2, 1).sum(axis=(2, 4)))


def prefilter(cube: F64, levels: int | None = None) -> list[F64]:
    """The mip chain of a cube [6][n][n][c] (n a power of two): mip m convolved with its roughness lobe."""
    n = cube.shape[1]
    if n & (n - 1) or cube.shape[2] != n:
        raise SceneError(f"prefilter: the cube size must be a power of two, got {n}")
    total = int(math.log2(n)) + 1
    levels = total if levels is None else max(1, min(levels, total))
    chain = [np.asarray(cube, dtype=np.float64)]
    sources = [chain[0]]
    while sources[-1].shape[1] > 1:
        sources.append(_box_down(sources[-1]))
    for m in range(1, levels):
        size = n >> m
        e = lobe_exponent(m / (total - 1))
        if 1.0 / math.sqrt(e + 1.0) < 0.5 * (math.pi / 2) / size:  # under half a texel wide: the box is it
            chain.append(sources[m])
            continue
        src = sources[int(math.log2(n)) - min(int(math.log2(n)), max(int(math.log2(size)), 4), 5)]
        sd = cube_texel_directions(src.shape[1]).reshape(-1, 3)
        sw = texel_solid_angles(src.shape[1]).reshape(-1)
        sv = src.reshape(-1, src.shape[-1])
        od = cube_texel_directions(size).reshape(-1, 3)
        out = np.empty((od.shape[0], sv.shape[1]))
        cut = math.exp(math.log(1e-9) / e) if e > 0 else 0.0  # below it the lobe is under 1e-9 of its peak
        for start in range(0, od.shape[0], 256):
            cos = od[start:start + 256] @ sd.T
            w = np.zeros_like(cos)
            near = cos > cut  # narrow lobes touch few texels: the power is only taken where it counts
            w[near] = np.power(cos[near], e) * np.broadcast_to(sw, cos.shape)[near]  # e = 0 (r = 1): a hemisphere
            w /= w.sum(axis=1, keepdims=True)
            out[start:start + 256] = w @ sv
        chain.append(out.reshape(6, size, size, -1))
    return chain


def equirect_to_cube(image: F64, size: int, rotation: float = 0.0, intensity: float = 1.0) -> F64:
    """A cube [6][size][size][c] sampled from an equirect image, turned by `rotation`, scaled by `intensity`.

    Each texel averages 2x2 bilinear samples, so a source finer than the cube is not aliased badly.
    """
    if not 1 <= size <= MAX_CUBE_SIZE:
        raise SceneError(f"equirect cube size must be 1..{MAX_CUBE_SIZE}, got {size}")
    img = np.asarray(image, dtype=np.float64)
    if img.ndim == 2:
        img = img[..., None]
    fine = cube_texel_directions(size * 2)
    faces = sample_equirect(img, rotate_y(fine, -rotation))
    return np.asarray(faces.reshape(6, size, 2, size, 2, -1).mean(axis=(2, 4)) * intensity)
