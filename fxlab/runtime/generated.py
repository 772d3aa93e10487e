"""Generated textures and meshes, built once per process for each generator and argument set.

`fxlab snapshot` renders every preset of an effect with a fresh Renderer, and the workbench
builds one on every preset switch and reload; the generators are pure functions of their name
and arguments, so their output is kept and shared, read-only, instead of being rebuilt (8 of
31 s of the snapshot suite went to texture generators and 5 to mesh generators). Generators
that read files in the effect folder are not kept here (their input can change on disk).
The store is bounded by bytes and drops the least recently used entry first.
"""

from __future__ import annotations

import json
from collections import OrderedDict
from collections.abc import Callable, Mapping
from typing import Any, TypeVar

import numpy as np

from fxlab.scene.mesh import MeshData

LIMIT_BYTES = 768 << 20
"""Cap on what the store keeps: the shipped effects' generated data is well under this."""

T = TypeVar("T")


def _key(kind: str, name: str, args: Mapping[str, object]) -> str:
    return json.dumps([kind, name, args], sort_keys=True, default=repr)


def _arrays(value: object) -> list[np.ndarray]:
    if isinstance(value, np.ndarray):
        return [value]
    return [a for a in vars(value).values() if isinstance(a, np.ndarray)]


def _nbytes(value: object) -> int:
    return sum(int(a.nbytes) for a in _arrays(value))


def _freeze(value: object) -> None:
    """Shared data must not change under another Renderer: writes to it raise."""
    for a in _arrays(value):
        a.setflags(write=False)


class GeneratedStore:
    """Least-recently-used store of generator output keyed by (kind, name, arguments)."""

    def __init__(self, limit_bytes: int = LIMIT_BYTES) -> None:
        self.limit = limit_bytes
        self._items: OrderedDict[str, tuple[Any, int]] = OrderedDict()
        self.bytes = 0
        self.hits = 0
        self.misses = 0

    def get(self, kind: str, name: str, args: Mapping[str, object], build: Callable[[], T]) -> T:
        key = _key(kind, name, args)
        found = self._items.get(key)
        if found is not None:
            self._items.move_to_end(key)
            self.hits += 1
            value: T = found[0]
            return value
        self.misses += 1
        made = build()
        size = _nbytes(made)
        if size > self.limit:
            return made
        _freeze(made)
        self._items[key] = (made, size)
        self.bytes += size
        while self.bytes > self.limit:
            _, (_, dropped) = self._items.popitem(last=False)
            self.bytes -= dropped
        return made

    def clear(self) -> None:
        self._items.clear()
        self.bytes = self.hits = self.misses = 0


STORE = GeneratedStore()
"""The process's store; shared by every Renderer in it."""


def generated_texture(name: str, args: Mapping[str, object], build: Callable[[], np.ndarray]) -> np.ndarray:
    return STORE.get("texture", name, args, build)


def generated_mesh(name: str, args: Mapping[str, object], build: Callable[[], MeshData]) -> MeshData:
    return STORE.get("mesh", name, args, build)
