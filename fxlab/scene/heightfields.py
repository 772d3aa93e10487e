"""Tileable height fields for displacement (bricks, riveted panels, rock) and their colour maps.

Each field is a pure function of its arguments returning a [h][w] height in 0..1 (1 = the top
of the displaced layer) in GL texel order, and the colour map painted from the same layout,
so that the distance volume, the normal map and the colour map of one surface always agree.
As texture generators (`bricks`, `rivets`, `rock`) they take `output: height | color`.

An effect asks for each field three times (its distance volume, its normal map, its colour
map), so the layouts are memoised per process and returned read-only.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from numpy.typing import NDArray

from fxlab.scene.mesh import ArgReader
from fxlab.scene.noise_fields import fbm, hash_u32, texel_grid

F32 = NDArray[np.float32]
F64 = NDArray[np.float64]

FIELDS = ("bricks", "rivets", "rock")


def _frozen(*arrays: F64) -> tuple[F64, ...]:
    for a in arrays:
        a.setflags(write=False)  # shared through the memo: nobody may change them
    return arrays


def _smooth(e0: float, e1: float, x: F64) -> F64:
    t = np.clip((x - e0) / (e1 - e0), 0.0, 1.0)
    return np.asarray(t * t * (3.0 - 2.0 * t))


def _cell_random(ix: NDArray[np.int64], iy: NDArray[np.int64], seed: int) -> F64:
    return np.asarray(hash_u32(ix, iy, seed=seed).reshape(ix.shape) / 4294967296.0)


@lru_cache(maxsize=8)
def brick_layout(size: tuple[int, int], rows: int, columns: int, mortar: float, bevel: float,
                 seed: int) -> tuple[F64, F64, F64]:
    """(height, brick id in 0..1, mortar mask) of a running-bond wall; tiles when columns is whole."""
    uu, vv = texel_grid(*size)
    y = vv * rows
    row = np.floor(y).astype(np.int64)
    x = uu * columns + 0.5 * (row % 2)
    col = np.floor(x).astype(np.int64) % columns
    fx, fy = x - np.floor(x), y - row
    # Distance to the brick edge in brick heights (a brick is 1/columns wide and 1/rows high in uv).
    edge = np.minimum(np.minimum(fx, 1 - fx) * (rows / columns), np.minimum(fy, 1 - fy))
    rnd = _cell_random(col, row % rows, seed)
    grain = fbm(uu, vv, frequency=16, octaves=3, seed=seed + 1)
    top = 0.86 + 0.1 * rnd + 0.06 * (grain - 0.5)
    profile = _smooth(mortar, mortar + bevel, edge)
    mortar_h = 0.18 + 0.05 * fbm(uu, vv, frequency=32, octaves=2, seed=seed + 2)
    height = mortar_h + (top - mortar_h) * profile
    a, b, c = _frozen(np.clip(height, 0.0, 1.0), rnd, 1.0 - profile)
    return a, b, c


@lru_cache(maxsize=8)
def rivet_layout(size: tuple[int, int], panels: int, seam: float, rivets: int, radius: float,
                 seed: int) -> tuple[F64, F64, F64]:
    """(height, panel id, rivet mask) of riveted metal panels with grooved seams."""
    uu, vv = texel_grid(*size)
    px, py = uu * panels, vv * panels
    fx, fy = px - np.floor(px), py - np.floor(py)
    ix, iy = np.floor(px).astype(np.int64), np.floor(py).astype(np.int64)
    edge = np.minimum(np.minimum(fx, 1 - fx), np.minimum(fy, 1 - fy))
    rnd = _cell_random(ix, iy, seed)
    plate = 0.55 + 0.06 * rnd + 0.02 * (fbm(uu, vv, frequency=8, octaves=3, seed=seed + 3) - 0.5)
    groove = _smooth(seam * 0.5, seam, edge)
    height = 0.3 + (plate - 0.3) * groove
    # Rivets: a row along each panel edge, inset from the seam, as round domes.
    inset = seam * 1.8
    spacing = (1.0 - 2 * inset) / max(rivets - 1, 1)
    mask = np.zeros_like(uu)
    for a, b in ((fx, fy), (fy, fx)):
        for line in (inset, 1.0 - inset):
            t = np.clip(np.round((b - inset) / spacing), 0, rivets - 1) * spacing + inset
            r2 = ((a - line) ** 2 + (b - t) ** 2) / radius**2
            dome = np.sqrt(np.clip(1.0 - r2, 0.0, 1.0))
            mask = np.maximum(mask, dome)
    height = np.where(mask > 0, np.maximum(height, plate + (0.98 - plate) * mask), height)
    a, b, c = _frozen(np.clip(height, 0.0, 1.0), rnd, mask)
    return a, b, c


@lru_cache(maxsize=8)
def rock_layout(size: tuple[int, int], frequency: int, octaves: int, sharpness: float,
                seed: int) -> tuple[F64, F64]:
    """(height, mineral tint) of ridged rock: fractal noise folded into crests and cracks."""
    uu, vv = texel_grid(*size)
    n = fbm(uu, vv, frequency=frequency, octaves=octaves, seed=seed, signed=True)
    ridged = 1.0 - np.abs(n)
    h = ridged**sharpness
    h = (h - h.min()) / max(float(h.max() - h.min()), 1e-9)
    tint = fbm(uu, vv, frequency=4, octaves=2, seed=seed + 5)
    h2, t2 = _frozen(0.05 + 0.93 * h, tint)
    return h2, t2


def _bricks(r: ArgReader) -> tuple[F64, F64]:
    size = r.integer("size", 256, lo=8, hi=4096)
    rows = r.integer("rows", 8, lo=1, hi=256)
    columns = r.integer("columns", 4, lo=1, hi=256)
    mortar = r.number("mortar", 0.06, lo=0.0, hi=0.45)
    bevel = r.number("bevel", 0.06, lo=0.001, hi=0.5)
    seed = r.integer("seed", 0, lo=0)
    height, rnd, mortar_mask = brick_layout((size, size), rows, columns, mortar, bevel, seed)
    brick = np.array([0.55, 0.2, 0.12]) * (0.75 + 0.5 * rnd[..., None])
    grey = np.array([0.55, 0.53, 0.5]) * (0.7 + 0.6 * height[..., None])
    color = brick * (1 - mortar_mask[..., None]) + grey * mortar_mask[..., None]
    return height, color


def _rivets(r: ArgReader) -> tuple[F64, F64]:
    size = r.integer("size", 256, lo=8, hi=4096)
    panels = r.integer("panels", 2, lo=1, hi=64)
    seam = r.number("seam", 0.03, lo=0.005, hi=0.2)
    rivets = r.integer("rivets", 6, lo=1, hi=64)
    radius = r.number("radius", 0.025, lo=0.005, hi=0.2)
    seed = r.integer("seed", 0, lo=0)
    height, rnd, mask = rivet_layout((size, size), panels, seam, rivets, radius, seed)
    steel = np.array([0.5, 0.52, 0.55]) * (0.85 + 0.3 * rnd[..., None])
    brass = np.array([0.75, 0.6, 0.3])
    low = np.clip((0.5 - height) * 3.0, 0.0, 1.0)[..., None]  # grime in the seams
    color = steel * (1 - 0.6 * low)
    color = color * (1 - mask[..., None]) + brass * mask[..., None]
    return height, color


def _rock(r: ArgReader) -> tuple[F64, F64]:
    size = r.integer("size", 256, lo=8, hi=4096)
    frequency = r.integer("frequency", 4, lo=1, hi=256)
    octaves = r.integer("octaves", 5, lo=1, hi=10)
    sharpness = r.number("sharpness", 2.0, lo=0.25, hi=8.0)
    seed = r.integer("seed", 0, lo=0)
    height, tint = rock_layout((size, size), frequency, octaves, sharpness, seed)
    dark, light = np.array([0.22, 0.2, 0.18]), np.array([0.62, 0.56, 0.48])
    rust = np.array([0.5, 0.32, 0.2])
    base = dark + (light - dark) * height[..., None]
    color = base * (1 - 0.5 * tint[..., None]) + rust * 0.5 * tint[..., None]
    return height, color


_PARSERS = {"bricks": _bricks, "rivets": _rivets, "rock": _rock}


def generate_field(name: str, r: ArgReader) -> tuple[F32, int]:
    """Texture generator body: the field's height ([h][w][1]) or colour ([h][w][3]) by `output`."""
    output = r.choice("output", "height", ("height", "color"))
    height, color = _PARSERS[name](r)
    r.finish()
    if output == "color":
        return np.clip(color, 0.0, 1.0).astype(np.float32), 3
    return height[..., None].astype(np.float32), 1
