"""Regenerates the seven 2d textures of effects/suit (the eighth, the environment cube, is a
resource generator in its effect.yaml). Deterministic: the same bytes on every run.

    .venv/bin/python tools/make_suit_textures.py          # write effects/suit/textures/*.png
    .venv/bin/python tools/make_suit_textures.py --check  # exit 1 if the files differ from a fresh run

Every map tiles seamlessly. They share one layout so that colour, specular amount, bump, the
layer-2 inlays and the reflection mask line up: armour panels (2 around a limb, 3 along it per
tile) parted by recessed seams, a fine hexagon weave on every panel, and an inlay stripe plus a
few single hexagons where the sharp layer-2 metal shows through.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from fxlab import imageio  # noqa: E402
from fxlab.scene.textures import fbm, hash_u32, normal_from_height, texel_grid  # noqa: E402

F64 = NDArray[np.float64]
I64 = NDArray[np.int64]
OUT = ROOT / "effects" / "suit" / "textures"
SIZE = 256
HEX = (14, 8)  # hexagons across u and v per tile: 8 * sqrt(3) ~ 14 keeps them regular in uv
PANELS = (2, 3)  # armour panels across u (around a limb) and v (along it) per tile
SEAM = 0.007  # panel seam half-width, tile units
STRIPE = (0.18, 0.26)  # the layer-2 inlay stripe, u range within a panel


def _smoothstep(e0: float, e1: float, x: F64) -> F64:
    t = np.clip((x - e0) / (e1 - e0), 0.0, 1.0)
    return np.asarray(t * t * (3.0 - 2.0 * t))


def hexagons(u: F64, v: F64, counts: tuple[int, int] = HEX) -> tuple[F64, I64]:
    """(distance to the nearest hexagon edge in cell units, cell id) of a periodic hex lattice.

    Two offset rectangular lattices of period (1, sqrt 3): the nearer centre is the cell's.
    The tile maps to whole periods, so the pattern repeats exactly at the tile edges.
    """
    s = np.array([1.0, math.sqrt(3.0)])
    p = np.stack([u * counts[0], v * counts[1] * s[1]], axis=-1)
    a = np.mod(p, s) - s / 2
    b = np.mod(p - s / 2, s) - s / 2
    use_a = np.sum(a * a, axis=-1) < np.sum(b * b, axis=-1)
    g = np.where(use_a[..., None], a, b)
    ax, ay = np.abs(g[..., 0]), np.abs(g[..., 1])
    edge = 0.5 - np.maximum(ax, ax * 0.5 + ay * (math.sqrt(3.0) / 2))
    centre = p - g
    ix = np.mod(np.rint(centre[..., 0] * 2), 2 * counts[0]).astype(np.int64)
    iy = np.mod(np.rint(centre[..., 1] / s[1] * 2), 2 * counts[1]).astype(np.int64)
    return np.asarray(edge), ix * 4096 + iy


def panels(u: F64, v: F64, counts: tuple[int, int] = PANELS) -> tuple[F64, F64, I64]:
    """(distance to the nearest seam in tile units, u within the panel 0..1, panel id)."""
    pu, pv = u * counts[0], v * counts[1]
    fu, fv = pu - np.floor(pu), pv - np.floor(pv)
    du = np.minimum(fu, 1 - fu) / counts[0]
    dv = np.minimum(fv, 1 - fv) / counts[1]
    ident = np.floor(pv).astype(np.int64) * counts[0] + np.floor(pu).astype(np.int64)
    return np.minimum(du, dv), fu, ident


def _random(ident: I64, seed: int) -> F64:
    return np.asarray(hash_u32(ident, seed=seed).reshape(ident.shape) / 4294967296.0)


def build(size: int = SIZE) -> dict[str, F64]:
    """Every map as float arrays in GL order, keyed by file stem."""
    u, v = texel_grid(size, size)
    seam_d, in_u, panel = panels(u, v)
    hex_d, cell = hexagons(u, v)
    seam = _smoothstep(SEAM * 0.5, SEAM * 1.5, seam_d)  # 0 in a seam, 1 on a panel
    lip = _smoothstep(SEAM * 0.5, SEAM * 4.0, seam_d)  # rounded panel edge
    hex_line = _smoothstep(0.015, 0.06, hex_d)  # 0 on a hexagon edge
    grunge = fbm(u, v, frequency=6, octaves=5, seed=11)
    shade = _random(panel, 21)
    cell_r = _random(cell, 23)
    stripe = _smoothstep(STRIPE[0] - 0.01, STRIPE[0] + 0.01, in_u) * (
        1 - _smoothstep(STRIPE[1] - 0.01, STRIPE[1] + 0.01, in_u))

    value = (0.86 + 0.14 * shade) * (0.92 + 0.16 * grunge) * (0.82 + 0.18 * hex_line)
    colour = np.stack([value, value * 0.99, value * 0.98], axis=-1) * (0.25 + 0.75 * seam[..., None])

    amount = (0.5 + 0.5 * _smoothstep(0.3, 0.75, grunge)) * (0.75 + 0.25 * cell_r) * (0.6 + 0.4 * hex_line)
    amount = amount * (0.1 + 0.9 * seam)

    warm = np.array([1.0, 0.93, 0.84])
    cool = np.array([0.86, 0.93, 1.0])
    t = _smoothstep(0.35, 0.65, fbm(u, v, frequency=3, octaves=3, seed=13))
    spec_colour = warm + (cool - warm) * (0.6 * t + 0.4 * shade)[..., None]

    height = 0.6 * lip + 0.4 * seam - 0.08 * (1 - hex_line) - 0.04 * stripe
    normal = normal_from_height(height, depth=0.006)

    sparkle = _smoothstep(0.2, 0.8, fbm(u, v, frequency=32, octaves=2, persistence=0.6, seed=14))

    inlay = np.maximum(stripe, (cell_r < 0.08).astype(np.float64) * hex_line)
    ratio = seam * (0.2 + 0.8 * inlay) * (0.9 + 0.2 * (grunge - 0.5))
    reflect = seam * (0.6 + 0.4 * inlay) * (0.8 + 0.2 * _smoothstep(0.25, 0.7, grunge)) * (0.8 + 0.2 * hex_line)
    return {
        "color": np.clip(colour, 0.0, 1.0),
        "spec_amount": np.clip(amount, 0.0, 1.0)[..., None],
        "spec_color": np.clip(spec_colour, 0.0, 1.0),
        "normal": np.asarray(normal, dtype=np.float64),
        "spec_noise": np.clip(sparkle, 0.0, 1.0)[..., None],
        "layer2_ratio": np.clip(ratio, 0.0, 1.0)[..., None],
        "reflect_mask": np.clip(reflect, 0.0, 1.0)[..., None],
    }


def _quantised(maps: dict[str, F64]) -> dict[str, NDArray[np.uint8]]:
    return {k: imageio.to_uint8(v) for k, v in maps.items()}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="compare with the files instead of writing")
    args = parser.parse_args(argv)
    maps = _quantised(build())
    if args.check:
        stale = []
        for stem, data in maps.items():
            path = OUT / f"{stem}.png"
            have = imageio.to_uint8(imageio.load_image(path, data.shape[-1])) if path.is_file() else None
            if have is None or not np.array_equal(have, data):
                stale.append(path.name)
        if stale:
            print(f"stale or missing: {', '.join(stale)} (run tools/make_suit_textures.py)", file=sys.stderr)
            return 1
        print(f"{len(maps)} textures up to date")
        return 0
    for stem, data in maps.items():
        path = imageio.save_png(OUT / f"{stem}.png", data)
        print(f"wrote {path.relative_to(ROOT)} ({data.shape[1]}x{data.shape[0]}, {data.shape[-1]} channels)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
