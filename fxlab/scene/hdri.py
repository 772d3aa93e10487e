"""The designer's own HDRI: an equirectangular .hdr (Radiance) or .exr file as a prefiltered cube mip chain.

EXR is read by the OpenEXR bindings (already used for heightmaps), Radiance .hdr by OpenCV
(no other installed library reads it). The image keeps its own convention, row 0 up (see
fxlab.scene.equirect); the cube chain comes back in GL texel order like every generated cube.
Limits: the file's bytes before decoding (fxlab.limits.HDRI_FILE_BYTES), its pixels after
(IMAGE_PIXELS), and the cube size (equirect.MAX_CUBE_SIZE, a power of two).
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from fxlab import limits
from fxlab.scene.equirect import MAX_CUBE_SIZE, equirect_to_cube, prefilter
from fxlab.scene.mesh import ArgReader

SUFFIXES = (".hdr", ".exr")
F32 = NDArray[np.float32]
F64 = NDArray[np.float64]


class HdriError(ValueError):
    """An environment file that cannot be used: missing, too big, not an image, or bad arguments."""


def read_equirect(path: Path) -> F64:
    """The linear RGB [h][w][3] of an equirect .hdr/.exr, row 0 the top of the picture (straight up)."""
    p = Path(path)
    if p.suffix.lower() not in SUFFIXES:
        raise HdriError(f"{p}: environment images are .hdr (Radiance) or .exr files, not '{p.suffix}'")
    if not p.is_file():
        raise HdriError(f"{p}: no such file")
    limits.HDRI_FILE_BYTES.check(str(p), p.stat().st_size)
    try:
        data = _read_exr(p) if p.suffix.lower() == ".exr" else _read_hdr(p)
    except (OSError, ValueError, RuntimeError) as exc:  # OpenEXR reports a corrupt file as RuntimeError
        raise HdriError(f"{p}: cannot read it as an image ({exc})") from None
    if data.ndim != 3 or data.shape[0] < 1 or data.shape[1] < 1:
        raise HdriError(f"{p}: expected a colour image, got shape {data.shape}")
    limits.IMAGE_PIXELS.check(str(p), data.shape[0] * data.shape[1])
    if not np.isfinite(data).all():
        raise HdriError(f"{p}: the image holds NaN or infinite values")
    return data


def _read_hdr(path: Path) -> F64:
    import cv2

    img = cv2.imread(str(path), cv2.IMREAD_UNCHANGED)
    if img is None:
        raise ValueError("not a Radiance HDR image")
    if img.ndim == 2:
        img = img[..., None]
    rgb = img[..., 2::-1] if img.shape[2] >= 3 else np.repeat(img[..., :1], 3, axis=2)  # OpenCV keeps BGR
    return np.ascontiguousarray(rgb, dtype=np.float64)


def _read_exr(path: Path) -> F64:
    import OpenEXR

    with OpenEXR.File(str(path)) as exr:
        channels = exr.channels()
        if "RGBA" in channels or "RGB" in channels:
            data = np.asarray(channels["RGBA" if "RGBA" in channels else "RGB"].pixels, dtype=np.float64)[..., :3]
        elif all(c in channels for c in "RGB"):
            data = np.stack([np.asarray(channels[c].pixels, dtype=np.float64) for c in "RGB"], axis=-1)
        elif "Y" in channels:
            data = np.repeat(np.asarray(channels["Y"].pixels, dtype=np.float64)[..., None], 3, axis=2)
        else:
            raise ValueError(f"no R, G, B or Y channels (it has {', '.join(sorted(channels))})")
    return np.ascontiguousarray(data)


def environment_chain(path: Path, size: int, rotation: float = 0.0, intensity: float = 1.0) -> list[F32]:
    """The cube mip chain [6][n][n][4] (float32, GL order) of an HDRI file: mip m has roughness m / (L - 1)."""
    if size < 1 or size > MAX_CUBE_SIZE or size & (size - 1):
        raise HdriError(f"environment size must be a power of two in 1..{MAX_CUBE_SIZE}, got {size}")
    if not np.isfinite(rotation) or not np.isfinite(intensity) or intensity < 0:
        raise HdriError(f"rotation must be finite and intensity >= 0, got {rotation}, {intensity}")
    cube = equirect_to_cube(read_equirect(path), size, rotation, intensity)
    out = []
    for level in prefilter(cube):
        rgba = np.concatenate([level, np.ones((*level.shape[:-1], 1))], axis=-1)
        out.append(np.ascontiguousarray(rgba, dtype=np.float32))
    return out


def equirect_generator(args: Mapping[str, object], root: Path) -> list[F32]:
    """The `generator: equirect` of a cube resource: args file, size 128, rotation 0 (degrees), intensity 1."""
    r = ArgReader("texture generator 'equirect'", args)
    file = r.raw("file")
    size = r.integer("size", 128, lo=1, hi=MAX_CUBE_SIZE)
    rotation = r.number("rotation", 0.0)
    intensity = r.number("intensity", 1.0, lo=0.0)
    r.integer("channels", 4, lo=1, hi=4)
    r.finish()
    if not isinstance(file, str) or not file:
        raise HdriError("texture generator 'equirect': 'file' must name an .hdr or .exr image")
    return environment_chain(root / Path(file).expanduser(), size, rotation, intensity)
