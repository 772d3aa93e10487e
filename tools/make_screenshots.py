"""The screenshots of the README and docs: every shipped effect's default look, supersampled 4x.

    EGL_PLATFORM=surfaceless .venv/bin/python tools/make_screenshots.py [EFFECT ...]

The same as `fxlab render EFFECT --preset default --ss 4 --size WxH` (no preset where the
effect has none: its shader defaults are its look). Writes docs/images/<file> per effect and
prints each size in bytes: keep them under ~300 KB so the repository stays small.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

from fxlab.app.opening import open_effect
from fxlab.effects import list_effects
from fxlab.imageio import save_png
from fxlab.runtime.render import render_effect

REPO_ROOT = Path(__file__).resolve().parent.parent
OUT = REPO_ROOT / "docs" / "images"
PRESETS = REPO_ROOT / "presets"
SS = 4
# effect -> (file under docs/images, size); the others are 640x360 as <effect>-default.png
SHOTS: dict[str, tuple[str, tuple[int, int]]] = {
    "suit": ("suit-default.png", (640, 360)),
    "lookdev": ("lookdev.png", (640, 360)),
    "iris": ("eye.png", (640, 400)),
    "translucency": ("translucency.png", (768, 576)),
    "hair": ("hair-default.png", (512, 512)),
}


def main(argv: list[str]) -> int:
    names = argv or sorted(list_effects())
    for name in names:
        file, size = SHOTS.get(name, (f"{name}-default.png", (640, 360)))
        preset = "default" if (PRESETS / name / "default.yaml").is_file() else None
        start = time.perf_counter()
        opened = open_effect(name, preset, strict=True)
        out = render_effect(opened.effect, opened.values, size=size, ss=SS)
        path = save_png(OUT / file, out.image)
        took = time.perf_counter() - start
        print(
            f"{name:13s} {preset or '(shader defaults)':18s} {size[0]}x{size[1]} ss{SS} -> {path.name} "
            f"{path.stat().st_size // 1024} KB ({took:.1f} s)"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
