"""Regenerates the small texture files shipped with effects (deterministic: same bytes every run).

.venv/bin/python tools/make_textures.py
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from PIL import Image

ROOT = Path(__file__).resolve().parent.parent


def checker(size: int = 64, cells: int = 8) -> np.ndarray:
    y, x = np.indices((size, size)) * cells // size
    c = ((x + y) % 2).astype(np.float64)
    img = np.stack([0.55 + 0.45 * c, 0.55 + 0.45 * c, 0.6 + 0.4 * c], axis=-1)
    return np.rint(img * 255).astype(np.uint8)


def main() -> None:
    out = ROOT / "effects" / "lookdev" / "textures"
    out.mkdir(parents=True, exist_ok=True)
    Image.fromarray(checker(), "RGB").save(out / "checker.png", optimize=False)
    print(f"wrote {out / 'checker.png'}")


if __name__ == "__main__":
    main()
