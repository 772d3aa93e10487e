"""Regenerates the hair effect's hairstyles and scalp maps (deterministic: same bytes every run).

.venv/bin/python tools/make_hair_assets.py

Luna: long guides over the scalp, parted at the front and falling behind the ears; her density
map is densest along the hairline and sparse on the crown. Mike: short beard guides on the
jaw and chin, a bare patch at the mouth (cut map). The maps are 128x128 PNGs in the head's uv
square (u around the head, 0.5 at the face; v from the neck up) and can be repainted in any editor.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from fxlab.imageio import save_png
from fxlab.scene.hair_style import format_style
from fxlab.scene.head import RADII, head_surface

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "effects" / "hair"
MAP = 128


def _outward(p: np.ndarray) -> np.ndarray:
    n = p / np.asarray(RADII) ** 2
    return n / np.linalg.norm(n)


def _hash(i: int, j: int) -> float:
    h = (i * 73856093) ^ (j * 19349663) ^ 0x5BD1E995
    h = (h ^ (h >> 13)) * 0x27D4EB2D & 0xFFFFFFFF
    return (h & 0xFFFF) / 65535.0


def luna_strands() -> list[np.ndarray]:
    strands = []
    for j, v in enumerate(np.linspace(0.56, 0.97, 9)):
        count = max(6, round(30 * math.sin((1 - v) * 0.86 * math.pi)))
        for i in range(count):
            u = (i + 0.5 * (j % 2)) / count
            side = -1.0 if u < 0.5 else 1.0
            front = max(0.0, -math.cos(2 * math.pi * u))  # 1 at the face, 0 at the back
            p0 = head_surface(np.array(u), np.array(v))
            n0 = _outward(p0)
            # Along the scalp: sideways away from the parting at the front, down at the back.
            u1 = u + side * 0.16 * front
            v1 = max(0.3, v - 0.3 - 0.05 * _hash(i, j))
            mid = head_surface(np.array(u1), np.array(v1))
            mid = mid + _outward(mid) * 0.07
            fall = 0.35 + 0.35 * (1 - front) + 0.1 * _hash(j, i)
            tip = mid * np.array([1.08, 1.0, 1.02]) + np.array([0.0, -fall, -0.1])
            c = [p0, p0 + n0 * 0.12, mid + (p0 - tip) * 0.15 + n0 * 0.06, mid,
                 mid + (tip - p0) * 0.18, tip + np.array([0.0, 0.25 * fall, 0.0]), tip]
            strands.append(np.asarray(c))
    return strands


def mike_strands() -> list[np.ndarray]:
    strands = []
    for j, v in enumerate(np.linspace(0.09, 0.33, 7)):
        for i, u in enumerate(np.linspace(0.3, 0.7, 15)):
            p0 = head_surface(np.array(u), np.array(v))
            n0 = _outward(p0)
            down = np.array([0.0, -1.0, 0.0])
            length = 0.05 + 0.03 * _hash(i, j)
            c = [p0, p0 + n0 * length * 0.5, p0 + n0 * length * 0.8 + down * length * 0.3,
                 p0 + n0 * length + down * length * 0.7]
            strands.append(np.asarray(c))
    return strands


def _uv() -> tuple[np.ndarray, np.ndarray]:
    c = (np.arange(MAP) + 0.5) / MAP
    u, v = np.meshgrid(c, c)  # [v][u]: GL order, row 0 is v = 0
    return u, v


def _smooth(e0: float, e1: float, x: np.ndarray) -> np.ndarray:
    t = np.clip((x - e0) / (e1 - e0), 0, 1)
    return t * t * (3 - 2 * t)


def luna_maps() -> dict[str, np.ndarray]:
    u, v = _uv()
    front = np.clip(-np.cos(2 * np.pi * u), 0, 1)
    scalp = _smooth(0.48, 0.52, v)
    hairline = np.exp(-(((v - 0.56) / 0.06) ** 2))
    density = scalp * (0.3 + 0.7 * np.maximum(hairline, 0.4 * _smooth(0.8, 0.6, v)))
    clump = 0.35 + 0.4 * _smooth(0.6, 0.9, v)
    n = np.sin(u * 40) * np.sin(v * 31) * 0.04
    colour = np.stack([0.16 + n, 0.09 + n * 0.7, 0.06 + n * 0.5], -1)
    cut = np.ones_like(u)
    cut[(v < 0.6) & (front < 0.05) & (np.abs(u - 0.0) < 0.06)] = 0.0  # a bare nape seam
    length = 1.0 - 0.45 * front * hairline
    return {"density": density, "clump": clump, "colour": colour, "cut": cut, "length": length}


def mike_maps() -> dict[str, np.ndarray]:
    u, v = _uv()
    beard = _smooth(0.05, 0.1, v) * _smooth(0.37, 0.3, v) * _smooth(0.26, 0.32, u) * _smooth(0.74, 0.68, u)
    density = beard * (0.6 + 0.4 * _smooth(0.3, 0.15, v))
    clump = np.full_like(u, 0.5)
    colour = np.stack([0.42 + 0 * u, 0.2 + 0 * u, 0.08 + 0 * u], -1)
    mouth = ((u - 0.5) / 0.075) ** 2 + ((v - 0.235) / 0.03) ** 2 < 1.0  # around the lips (y = -0.475)
    cut = np.where(mouth, 0.0, 1.0)
    length = 0.7 + 0.3 * _smooth(0.3, 0.12, v)
    return {"density": density, "clump": clump, "colour": colour, "cut": cut, "length": length}


def main() -> None:
    styles = OUT / "styles"
    styles.mkdir(parents=True, exist_ok=True)
    header = "fxlab hairstyle: one strand per line, 3k + 1 control points (x y z, head space); see docs/hair.md"
    for name, strands in (("luna", luna_strands()), ("mike", mike_strands())):
        path = styles / f"{name}.hair"
        path.write_text(format_style(strands, f"{header}\n{name}: {len(strands)} guides"))
        print(f"wrote {path} ({len(strands)} strands)")
    maps = OUT / "maps"
    maps.mkdir(parents=True, exist_ok=True)
    for name, layers in (("luna", luna_maps()), ("mike", mike_maps())):
        for layer, img in layers.items():
            img = np.clip(img, 0, 1)
            if img.ndim == 2:
                img = np.repeat(img[..., None], 3, -1)
            save_png(maps / f"{name}_{layer}.png", img)
        print(f"wrote {maps}/{name}_*.png")


if __name__ == "__main__":
    main()
