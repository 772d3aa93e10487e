"""Reading heightmaps for the distance-volume builder: 8/16-bit PNG, float EXR and float .npy.

Heights come back as float64 [h][w] in 0..1 in GL texel order (row 0 = v = 0, the bottom
of the picture), the order the volume is uploaded in. PNG and EXR rows are flipped like every
image fxlab loads (both store the top row first); a .npy array is taken as it is (the layout
`fxlab render --raw` writes).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from fxlab.distmap.build import DistmapError, check_height
from fxlab.imageio import require_regular_file

MAX_FILE_BYTES = 256 << 20
SUFFIXES = (".png", ".exr", ".npy")


def load_heightmap(path: Path) -> NDArray[np.float64]:
    """A heightmap file as [h][w] float64 in 0..1; DistmapError (naming the file) otherwise."""
    p = Path(path)
    if p.suffix.lower() not in SUFFIXES:
        raise DistmapError(f"{p.name}: heightmaps are read from PNG (8 or 16 bit), EXR or .npy (float) files, "
                           f"not '{p.suffix or 'no suffix'}'")
    try:
        size = p.stat().st_size
        require_regular_file(p, "heightmap")
    except OSError as exc:
        raise DistmapError(f"{p}: {exc.strerror or exc}") from None
    except ValueError as exc:
        raise DistmapError(str(exc)) from None
    if size > MAX_FILE_BYTES:
        raise DistmapError(f"{p.name}: {size} bytes is more than the {MAX_FILE_BYTES} a heightmap may have")
    try:
        if p.suffix.lower() == ".npy":
            arr = np.load(p, allow_pickle=False)
            return check_height(arr)
        if p.suffix.lower() == ".exr":
            return check_height(_read_exr(p))
        return check_height(_read_png(p))
    except DistmapError as exc:
        raise DistmapError(f"{p.name}: {exc}") from None
    except (OSError, ValueError, RuntimeError) as exc:  # OpenEXR reports a corrupt file as RuntimeError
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


def _read_exr(path: Path) -> NDArray[np.float64]:
    """The height channel of an EXR: Y (luminance) when there is one, else the first colour channel."""
    import OpenEXR

    with OpenEXR.File(str(path)) as exr:
        channels = exr.channels()
        name = next((n for n in ("Y", "R", "RGB", "RGBA", "Z") if n in channels), None) or sorted(channels)[0]
        data = np.asarray(channels[name].pixels, dtype=np.float64)
    if data.ndim == 3:  # an interleaved RGB(A) group: its red channel
        data = data[..., 0]
    return np.ascontiguousarray(data[::-1])
