"""The per-process store of generated textures and meshes: built once per arguments, read-only, bounded."""

from __future__ import annotations

import numpy as np
import pytest

from fxlab.runtime.generated import GeneratedStore
from fxlab.scene.primitives import generate
from fxlab.scene.textures import generate_texture


def test_same_arguments_build_once_and_share_read_only_data() -> None:
    store = GeneratedStore()
    calls: list[int] = []

    def build() -> np.ndarray:
        calls.append(1)
        return generate_texture("checker", {"size": 16, "channels": 4})

    a = store.get("texture", "checker", {"size": 16, "channels": 4}, build)
    b = store.get("texture", "checker", {"channels": 4, "size": 16}, build)  # key order does not matter
    assert a is b and len(calls) == 1 and (store.hits, store.misses) == (1, 1)
    with pytest.raises(ValueError):
        a[0, 0, 0] = 5.0  # another Renderer shares it: writes must fail loudly
    store.get("texture", "checker", {"size": 32, "channels": 4}, build)
    assert len(calls) == 2  # other arguments, other entry


def test_meshes_are_kept_and_frozen_too() -> None:
    store = GeneratedStore()
    mesh = store.get("mesh", "sphere", {"segments": [8, 4]}, lambda: generate("sphere", {"segments": [8, 4]}))
    again = store.get("mesh", "sphere", {"segments": [8, 4]}, lambda: generate("sphere", {"segments": [9, 4]}))
    assert again is mesh and not mesh.positions.flags.writeable and not mesh.indices.flags.writeable


def test_the_store_drops_least_recently_used_entries_past_its_limit() -> None:
    store = GeneratedStore(limit_bytes=3 * 1024)
    for n in range(4):  # 1 KiB each: the fourth pushes out the first
        store.get("texture", "t", {"n": n}, lambda: np.zeros(256, np.float32))
    assert store.bytes <= 3 * 1024
    built: list[int] = []
    store.get("texture", "t", {"n": 0}, lambda: (built.append(0), np.zeros(256, np.float32))[1])
    store.get("texture", "t", {"n": 3}, lambda: (built.append(3), np.zeros(256, np.float32))[1])
    assert built == [0]  # 0 was dropped and is rebuilt; 3 is still there
    huge = store.get("texture", "big", {}, lambda: np.zeros(4096, np.float32))
    assert huge.flags.writeable and store.bytes <= 3 * 1024  # too big to keep: handed back, not stored
