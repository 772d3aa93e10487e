"""Supersampling: render at N times the size, then average each N x N block into one pixel.

The brute-force antialiasing a look is judged with (`--ss 2|4` on render and the workbench):
every pixel becomes the mean of N² samples, so silhouettes and thin highlights stop stepping
and sparkling. 8-bit outputs hold display (sRGB-encoded) values, so their blocks are averaged
in linear light and encoded again; a box of sRGB codes would darken every edge. Float
outputs are linear already and are averaged as they are.
"""

from __future__ import annotations

import numpy as np

SS_FACTORS = (1, 2, 4)
MAX_SS_SIDE = 8192  # the supersampled target, per side: a 4x 1920x1080 render is 7680x4320


class SupersampleError(ValueError):
    pass


def supersampled_size(size: tuple[int, int], ss: int) -> tuple[int, int]:
    """The size to render at for `ss` samples per side; SupersampleError when it is not allowed."""
    if ss not in SS_FACTORS:
        raise SupersampleError(f"supersampling must be one of {', '.join(map(str, SS_FACTORS))}, not {ss}")
    w, h = size[0] * ss, size[1] * ss
    if max(w, h) > MAX_SS_SIDE:
        raise SupersampleError(f"{size[0]}x{size[1]} at --ss {ss} needs a {w}x{h} target, over the "
                               f"{MAX_SS_SIDE} pixel limit per side; use a smaller size or factor")
    return w, h


def _to_linear(c: np.ndarray) -> np.ndarray:
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def _to_srgb(c: np.ndarray) -> np.ndarray:
    c = np.clip(c, 0.0, 1.0)
    return np.where(c <= 0.0031308, c * 12.92, 1.055 * c ** (1.0 / 2.4) - 0.055)


def downsample(image: np.ndarray, ss: int) -> np.ndarray:
    """Average `ss` x `ss` blocks of an (H, W, C) image (or (L, H, W, C) layers); same dtype out.

    uint8 images are averaged in linear light (colour channels; alpha as it is).
    """
    if ss == 1:
        return image
    *lead, h, w, c = image.shape
    if h % ss or w % ss:
        raise SupersampleError(f"a {w}x{h} image does not divide into {ss}x{ss} blocks")
    data = image.astype(np.float64)
    if image.dtype == np.uint8:
        data = data / 255.0
        colour = min(c, 3)
        data[..., :colour] = _to_linear(data[..., :colour])
    blocks = data.reshape(*lead, h // ss, ss, w // ss, ss, c).mean(axis=(-4, -2))
    if image.dtype != np.uint8:
        out: np.ndarray = blocks.astype(image.dtype)
        return out
    blocks[..., :colour] = _to_srgb(blocks[..., :colour])
    encoded: np.ndarray = np.clip(np.rint(blocks * 255.0), 0, 255).astype(np.uint8)
    return encoded
