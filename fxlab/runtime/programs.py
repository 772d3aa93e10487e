"""Linked programs kept across Renderers of one batch run, so every preset of an effect reuses them.

On llvmpipe a program costs its compile and link and, at its first draws, the JIT of its
shader variants: for `fxlab snapshot`'s small renders that is most of a case. Presets change
uniform values, not sources, and a Renderer writes every parameter uniform each frame (and
binds every sampler), so a program left by the previous case draws the next exactly as a
fresh one would. The pool is keyed by pass name and the sources' texts; it owns what it holds
until `release`.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from fxlab.gl.program import Program

ProgramKey = tuple[str, str, str, str | None]
"""(pass name, vertex text, fragment text, geometry text or None)."""


class ProgramPool:
    """Programs by pass and source text, for Renderers that are alive one after another on one context."""

    def __init__(self, ctx: Any) -> None:
        self.ctx = ctx
        self._programs: dict[ProgramKey, Program] = {}
        self.built = 0  # programs compiled and linked for this pool
        self.reused = 0  # requests served from it

    def get(self, key: ProgramKey, build: Callable[[], Program]) -> Program:
        """The kept program for `key`, else `build()`'s (kept only when it builds: errors raise as usual)."""
        found = self._programs.get(key)
        if found is not None:
            self.reused += 1
            return found
        program = self._programs[key] = build()
        self.built += 1
        return program

    def owns(self, program: Program) -> bool:
        return any(p is program for p in self._programs.values())

    def release(self) -> None:
        for p in self._programs.values():
            p.release()
        self._programs.clear()
