"""Content-addressed cache of distance volumes, kept beside the effect that declares them.

A volume costs about a second to build and nothing to load, so the first render builds it
and later ones read `<effect>/.fxlab-cache/distmap-<key>.npy`. The key hashes the heightmap's
values (not its file name or time stamp) together with every build parameter and the
builder's version, so an edited heightmap, a new D or a switch to --exact each get a fresh
volume, and an unchanged one is never rebuilt. Writes are atomic; an unreadable cache entry
is rebuilt, never trusted.
"""

from __future__ import annotations

import hashlib
import io
import json
from collections.abc import Callable
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from fxlab.atomic import atomic_write_bytes

CACHE_DIR = ".fxlab-cache"
BUILDER_VERSION = 1  # bump when build_volume's output changes for the same inputs
F32 = NDArray[np.float32]


def volume_key(height: NDArray[np.float64], depth: int, tile: bool, exact: bool) -> str:
    """Hex key of a build: the heightmap's shape and float32 values plus the parameters."""
    h = hashlib.sha256()
    h.update(json.dumps({"v": BUILDER_VERSION, "depth": int(depth), "tile": bool(tile), "exact": bool(exact),
                         "shape": list(height.shape)}, sort_keys=True).encode())  # fmt: skip
    h.update(np.ascontiguousarray(height, dtype=np.float32).tobytes())
    return h.hexdigest()[:24]


def cache_path(root: Path, key: str) -> Path:
    return Path(root) / CACHE_DIR / f"distmap-{key}.npy"


def cached_volume(root: Path, key: str, shape: tuple[int, int, int], build: Callable[[], F32]) -> tuple[F32, bool]:
    """(volume, built): the cached [d][h][w] volume for `key`, or `build()` saved under it.

    A cache file of the wrong shape or dtype, or one numpy cannot read, counts as missing.
    """
    path = cache_path(root, key)
    try:
        vol = np.load(path, allow_pickle=False)
        if vol.shape == shape and vol.dtype == np.float32:
            return vol, False
    except (OSError, ValueError, EOFError):
        pass
    vol = build()
    buffer = io.BytesIO()
    np.save(buffer, vol, allow_pickle=False)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        atomic_write_bytes(path, buffer.getvalue())
    except OSError:
        pass  # a read-only effect folder still renders; it only rebuilds next time
    return vol, True
