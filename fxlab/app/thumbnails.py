"""Preset thumbnails: each preset rendered small once, kept by the hash of what it depends on.

The key is the SHA-256 of the preset file's bytes together with the renderer generation (a
rebuilt shader or a new render size makes every thumbnail stale), so an edit of the file on
disk renders a new thumbnail and an unchanged one is never rendered twice. Thumbnails are
rendered by the session's own renderer, one per frame at most, with the preset's camera when it
has one and the effect's otherwise, at time 0; float outputs go through the session's view.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np

THUMB_WIDTH = 48
MAX_PRESET_BYTES = 1 << 20
MAX_CACHED = 256


def thumbnail_key(path: Path, generation: int) -> str | None:
    """The content hash a preset's thumbnail is kept under, None when the file cannot be read."""
    try:
        if path.stat().st_size > MAX_PRESET_BYTES:
            return None
        data = path.read_bytes()
    except OSError:
        return None
    return hashlib.sha256(data + f"\0generation {generation}".encode()).hexdigest()


def shrink(image: np.ndarray, width: int = THUMB_WIDTH) -> np.ndarray:
    """Box-filter an image [h][w][c] down to about `width` columns (averaging whole blocks, in floats)."""
    h, w = image.shape[:2]
    k = max(1, -(-w // width))  # ceil(w / width)
    hh, ww = max(h // k, 1) * k, max(w // k, 1) * k
    data = image[:hh, :ww].astype(np.float64)
    if k == 1:
        return data
    return np.asarray(data.reshape(hh // k, k, ww // k, k, -1).mean(axis=(1, 3)))


class ThumbnailCache:
    """Content hash -> RGBA8 thumbnail (GL order); the oldest go once MAX_CACHED are kept."""

    def __init__(self) -> None:
        self.images: dict[str, np.ndarray] = {}
        self.renders = 0  # how many thumbnails were rendered (tests: an unchanged preset is not re-rendered)

    def get(self, key: str) -> np.ndarray | None:
        return self.images.get(key)

    def put(self, key: str, image: np.ndarray) -> None:
        self.images[key] = image
        self.renders += 1
        while len(self.images) > MAX_CACHED:
            self.images.pop(next(iter(self.images)))
