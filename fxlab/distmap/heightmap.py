"""Reading heightmaps for the distance-volume builder: 8/16-bit PNG and float .npy.

Heights come back as float64 [h][w] in 0..1 in GL texel order (row 0 = v = 0, the bottom
of the picture), the order the volume is uploaded in. PNG rows are flipped like every image
fxlab loads; a .npy array is taken as it is (the layout `fxlab render --raw` writes).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from fxlab.distmap.build import DistmapError, check_height

MAX_FILE_BYTES = 256 << 20
SUFFIXES = (".png", ".npy")


def load_heightmap(path: Path) -> NDArray[np.float64]:
    """A heightmap file as [h][w] float64 in 0..1; DistmapError (naming the file) otherwise."""
    p = Path(path)
    if p.suffix.lower() not in SUFFIXES:
        raise DistmapError(f"{p.name}: heightmaps are read from PNG (8 or 16 bit) or .npy (float) files, "
                           f"not '{p.suffix or 'no suffix'}'; save EXR heights as a float32 .npy")
    try:
        size = p.stat().st_size
    except OSError as exc:
        raise DistmapError(f"{p}: {exc.strerror or exc}") from None
    if size > MAX_FILE_BYTES:
        raise DistmapError(f"{p.name}: {size} bytes is more than the {MAX_FILE_BYTES} a heightmap may have")
    try:
        if p.suffix.lower() == ".npy":
            arr = np.load(p, allow_pickle=False)
            return check_height(arr)
        return check_height(_read_png(p))
    except DistmapError as exc:
        raise DistmapError(f"{p.name}: {exc}") from None
    except (OSError, ValueError) as exc:
        raise DistmapError(f"{p.name}: cannot read it as a heightmap ({exc})") from None


def _read_png(path: Path) -> NDArray[np.float64]:
    from PIL import Image

    with Image.open(path) as img:
        img.load()
        if img.mode in ("I;16", "I;16B", "I;16L", "I"):
            data = np.asarray(img, dtype=np.float64)
            scale = 65535.0  # 16-bit grey PNGs open as I;16 (or I in older Pillow)
        else:
            data = np.asarray(img.convert("L"), dtype=np.float64)
            scale = 255.0
    return np.ascontiguousarray(data[::-1] / scale)
