"""The 2d texture generators (constant, ramp, checker, noise, veins, normal_from_height) and channel fitting.

Split out of fxlab.scene.textures: these turn parameters into float32 [h][w][c] images in GL
texel order; the effect.yaml argument parsing stays in fxlab.scene.textures.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fxlab.scene.mesh import SceneError
from fxlab.scene.noise_fields import fbm, texel_grid, veins_field

F32 = NDArray[np.float32]
F64 = NDArray[np.float64]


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
