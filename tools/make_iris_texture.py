"""Writes effects/iris/textures/iris.png: a stand-in for a photographed iris, the default image of
the eye's iris texture slot (useIrisMap). Deterministic: the same bytes on every run.

    .venv/bin/python tools/make_iris_texture.py          # write the file
    .venv/bin/python tools/make_iris_texture.py --check  # exit 1 if the file differs from a fresh run

Layout, as the shader expects of any iris photograph: the iris fills the square (its rim touches
the edges), the pupil is a black disc of radius 0.3 of the iris radius (irisMapPupil), sRGB colour.
Green-brown with radial streaks, a collarette and darker crypts; tileable noise in angle, so the
picture itself has no seam.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from fxlab import imageio  # noqa: E402
from fxlab.scene.textures import fbm  # noqa: E402

OUT = ROOT / "effects" / "iris" / "textures" / "iris.png"
SIZE = 256
PUPIL = 0.3


def iris_image(size: int = SIZE) -> np.ndarray:
    c = (np.arange(size) + 0.5) / size * 2 - 1
    x, y = np.meshgrid(c, c)
    r = np.hypot(x, y)
    turns = (np.arctan2(y, x) / (2 * np.pi)) % 1.0
    band = np.clip((r - PUPIL) / (1 - PUPIL), 0, 1)
    streaks = fbm(turns, band * 0.25, frequency=64, octaves=3, seed=7)
    coarse = fbm(turns, band * 0.5, frequency=12, octaves=2, seed=11)
    crypt = np.clip((fbm(turns, band * 0.5, frequency=24, octaves=2, seed=3) - 0.62) * 5, 0, 1)
    inner = np.array([0.55, 0.36, 0.14])
    outer = np.array([0.32, 0.42, 0.25])
    t = np.clip((band - 0.25) / 0.2, 0, 1)[..., None]
    col = inner * (1 - t) + outer * t
    col = col * (0.55 + 0.8 * streaks[..., None]) * (0.8 + 0.4 * coarse[..., None])
    col = col * (1 - 0.5 * crypt[..., None] * (band > 0.35)[..., None])
    col = col * (1 - 0.6 * np.clip((band - 0.85) / 0.15, 0, 1))[..., None]  # darker towards the rim
    col = np.where((r < PUPIL)[..., None], 0.02, col)
    rgba = np.concatenate([np.clip(col, 0, 1), np.ones((size, size, 1))], axis=-1)
    return rgba.astype(np.float32)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="compare with the file instead of writing it")
    args = ap.parse_args()
    img = iris_image()
    if args.check:
        same = OUT.is_file() and np.array_equal(imageio.to_uint8(imageio.load_image(OUT)), imageio.to_uint8(img))
        print("up to date" if same else f"{OUT} differs from a fresh run")
        return 0 if same else 1
    OUT.parent.mkdir(parents=True, exist_ok=True)
    imageio.save_png(OUT, img)
    print(f"wrote {OUT}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
