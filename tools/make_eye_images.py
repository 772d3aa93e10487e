"""The pictures of docs/eye.md, rendered from the shipped effect (llvmpipe here).

    .venv/bin/python tools/make_eye_images.py            # writes docs/images/eye*.png
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import numpy as np
from PIL import Image

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from fxlab.app.opening import open_effect  # noqa: E402
from fxlab.runtime.render import render_effect, shared_context  # noqa: E402

IMAGES = ROOT / "docs" / "images"


def _render(ctx: Any, values: dict[str, Any], size: tuple[int, int], preset: str | None = None) -> np.ndarray:
    opened = open_effect("iris", preset)
    img = render_effect(opened.effect, {**opened.values, **values}, size, ctx=ctx).image
    return np.asarray(img)[::-1, :, :3]  # GL rows run bottom up


def _grid(rows: list[list[np.ndarray]]) -> np.ndarray:
    return np.concatenate([np.concatenate(r, 1) for r in rows], 0)


def main() -> int:
    ctx = shared_context()
    Image.fromarray(_render(ctx, {}, (640, 400))).save(IMAGES / "eye.png")
    tile = (240, 240)
    presets = [_render(ctx, {}, tile, p) for p in ("default", "hazel", "brown", "blue", "dilated", "side_light",
                                                    "photo")]  # fmt: skip
    presets.append(_render(ctx, {"showFace": False}, tile))
    Image.fromarray(_grid([presets[:4], presets[4:]])).save(IMAGES / "eye-presets.png")
    gaze = [_render(ctx, {"gaze": g}, tile) for g in ((0.0, -25.0), (0.0, 0.0), (0.0, 20.0), (30.0, -8.0))]
    Image.fromarray(_grid([gaze])).save(IMAGES / "eye-gaze.png")
    debug = [_render(ctx, {"debugView": v}, tile, "side_light") for v in (1, 2, 4, 8)]
    Image.fromarray(_grid([debug])).save(IMAGES / "eye-debug.png")
    print(f"wrote {IMAGES}/eye.png, eye-presets.png, eye-gaze.png, eye-debug.png")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
