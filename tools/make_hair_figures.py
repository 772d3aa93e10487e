"""Pictures for docs/hair.md: the presets, and the hair's resources (scalp maps, shadow slices, tables).

.venv/bin/python tools/make_hair_figures.py      (needs EGL; writes docs/images/hair*.png)
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from PIL import Image

from fxlab.app.opening import load_values
from fxlab.effects import load_effect
from fxlab.imageio import load_image, to_uint8
from fxlab.runtime.executor import Renderer
from fxlab.runtime.render import render_effect, shared_context

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "docs" / "images"
TILE = 192


PNG_BUDGET = 300_000  # bytes: the repository keeps its pictures small


def _within_budget(path: Path) -> None:
    """A picture over the budget is stored with 256 dithered colours (the supersampled noise of a
    textured look does not compress losslessly)."""
    if path.stat().st_size > PNG_BUDGET:
        Image.open(path).convert("RGB").quantize(256, dither=Image.Dither.FLOYDSTEINBERG).save(path, optimize=True)


def _tile(gl: np.ndarray) -> Image.Image:
    """A GL-order (row 0 at the bottom) float image as a TILE x TILE picture."""
    img = np.asarray(gl, np.float64)
    if img.ndim == 2:
        img = img[..., None]
    img = np.repeat(img[..., :1], 3, -1) if img.shape[-1] < 3 else img[..., :3]
    return Image.fromarray(to_uint8(img[::-1])).resize((TILE, TILE), Image.Resampling.NEAREST)


def _row(tiles: list[Image.Image]) -> Image.Image:
    out = Image.new("RGB", (TILE * len(tiles), TILE))
    for i, t in enumerate(tiles):
        out.paste(t, (i * TILE, 0))
    return out


def main() -> None:
    ctx = shared_context()
    effect = load_effect(ROOT / "effects" / "hair")
    shots = []
    for preset in ("default", "luna-turn", "mike", "luna-marschner"):
        values, _ = load_values(effect, preset, strict=True)
        image = render_effect(effect, values, size=(384, 384), ctx=ctx, ss=4).image  # antialiased, as --ss 4
        shots.append(Image.fromarray(to_uint8(np.asarray(image)[::-1, :, :3])))
    strip = Image.new("RGB", (384 * len(shots), 384))
    for i, s in enumerate(shots):
        strip.paste(s, (i * 384, 0))
    strip.save(OUT / "hair.png")
    _within_budget(OUT / "hair.png")
    maps = [load_image(ROOT / "effects" / "hair" / "maps" / f"luna_{m}.png", 3)
            for m in ("density", "clump", "length", "cut", "colour")]  # fmt: skip
    maps[-1] = np.clip(maps[-1] * 4, 0, 1)  # the dark hair colour, brightened to be seen
    r = Renderer(ctx, effect, (256, 256), keep=("shadow_luna",))
    try:
        res = r.render({}, capture=("shadow_luna",))
        slices = [np.asarray(res.captures[f"shadow_luna:osm{k}"]) for k in range(4)]
        m = np.asarray(r.read("mTable"))
        n = np.asarray(r.read("nTable"))
    finally:
        r.release()
    omega = [slices[k // 4][..., k % 4] / 12.0 for k in (3, 7, 11, 15)]
    tables = [m[..., 0] / m[..., 0].max(), m[..., 1] / m[..., 1].max(), m[..., 2] / m[..., 2].max(),
              n[..., :3] / n[..., :3].max(axis=(0, 1))]  # fmt: skip
    grid = [_row([_tile(x) for x in maps]), _row([_tile(np.clip(x, 0, 1)) for x in omega] + [_tile(tables[3])]),
            _row([_tile(x) for x in tables[:3]] + [_tile(np.zeros((2, 2))), _tile(np.zeros((2, 2)))])]  # fmt: skip
    sheet = Image.new("RGB", (TILE * 5, TILE * 3))
    for i, g in enumerate(grid):
        sheet.paste(g, (0, i * TILE))
    sheet.save(OUT / "hair-resources.png")
    print(f"wrote {OUT / 'hair.png'} and {OUT / 'hair-resources.png'}")


if __name__ == "__main__":
    main()
