"""Input textures kept across Renderers of one batch run, so every preset of an effect reuses them.

In `fxlab snapshot` every preset of an effect is a new Renderer, and each used to read, generate
(from the process's generated store), upload and mipmap every input texture again, although a
preset changes uniform values and not the textures. The pool hands out the texture made for the
first case to the next whose input has the same `fxlab.runtime.resources.input_key` (the
resource's spec without its line, the effect folder, and the files it reads with their
modification times and sizes): the same texels, sampling state and mip levels. Textures that a
pass writes are never pooled. Like `fxlab.runtime.programs.ProgramPool` it serves Renderers that
are alive one after another on one context, and owns what it holds until `release`; it keeps the
textures of the last few effect folders only, since a batch run goes through its effects in turn.
"""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Callable
from typing import Any

from fxlab.gl.textures import GpuTexture


class TexturePool:
    """Input textures by `input_key`, for Renderers that are alive one after another on one context."""

    def __init__(self, ctx: Any, folders: int = 2) -> None:
        self.ctx = ctx
        self.folders = max(1, folders)  # effect folders whose textures are kept
        self._by_folder: OrderedDict[str, list[tuple[tuple[Any, ...], GpuTexture]]] = OrderedDict()
        self.built = 0  # textures made for this pool
        self.reused = 0  # requests served from it

    def get(self, key: tuple[Any, ...], folder: str, build: Callable[[], GpuTexture]) -> GpuTexture:
        """The kept texture for `key` (made for an effect in `folder`), else `build()`'s; errors raise as usual.

        Asking for a folder beyond the last `folders` releases the textures of the oldest: no
        Renderer that used them may be alive any more."""
        kept = self._by_folder.get(folder)
        if kept is not None:
            self._by_folder.move_to_end(folder)
            for k, tex in kept:  # specs hold dicts, so keys are compared, not hashed; an effect has a few
                if k == key:
                    self.reused += 1
                    return tex
        tex = build()
        self.built += 1
        self._by_folder.setdefault(folder, []).append((key, tex))
        self._by_folder.move_to_end(folder)
        while len(self._by_folder) > self.folders:
            _, old = self._by_folder.popitem(last=False)
            for _, t in old:
                t.release()
        return tex

    def owns(self, tex: GpuTexture) -> bool:
        return any(t is tex for kept in self._by_folder.values() for _, t in kept)

    def release(self) -> None:
        for kept in self._by_folder.values():
            for _, t in kept:
                t.release()
        self._by_folder.clear()
