"""Shader programs built from include-expanded sources, with errors mapped to original files."""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Any

import moderngl
import numpy as np

from fxlab.shaders.errors import Diagnostic, format_diagnostics, parse_log
from fxlab.shaders.source import ExpandedSource

_STAGE_HEADER = re.compile(r"^(vertex|fragment|geometry)_shader\s*$", re.M)


class ShaderBuildError(Exception):
    """Compile or link failure, with diagnostics at original file:line."""

    def __init__(self, diagnostics: list[Diagnostic], raw_log: str) -> None:
        self.diagnostics = diagnostics
        self.raw_log = raw_log
        super().__init__(format_diagnostics(diagnostics) if diagnostics else raw_log.strip())


@dataclass(eq=False)
class Program:
    handle: Any  # moderngl.Program
    sources: dict[str, ExpandedSource]
    uniforms: dict[str, Any] = field(default_factory=dict)  # base name -> moderngl.Uniform
    attributes: frozenset[str] = frozenset()

    def active_uniforms(self) -> frozenset[str]:
        return frozenset(self.uniforms)

    def has(self, name: str) -> bool:
        return name in self.uniforms

    def set(self, name: str, value: Any) -> None:
        """Set a uniform by base name from fxlab values or numpy matrices; unknown names are ignored."""
        u = self.uniforms.get(name)
        if u is None:
            return
        if isinstance(value, np.ndarray):
            if value.ndim == 2:  # a math-convention matrix: GL wants column-major
                u.write(np.ascontiguousarray(value.T, dtype=np.float32).tobytes())
                return
            if value.ndim == 3:  # an array of matrices
                u.write(np.ascontiguousarray(value.transpose(0, 2, 1), dtype=np.float32).tobytes())
                return
            value = tuple(value.tolist())
        if u.array_length > 1 and isinstance(value, tuple) and u.dimension > 1:
            value = [tuple(v) if isinstance(v, tuple | list) else v for v in value]
        u.value = value

    def release(self) -> None:
        self.handle.release()


def build_program(
    ctx: moderngl.Context,
    vertex: ExpandedSource,
    fragment: ExpandedSource,
    geometry: ExpandedSource | None = None,
) -> Program:
    sources = {"vertex": vertex, "fragment": fragment}
    if geometry is not None:
        sources["geometry"] = geometry
    try:
        handle = ctx.program(
            vertex_shader=vertex.text,
            fragment_shader=fragment.text,
            geometry_shader=geometry.text if geometry else None,
        )
    except moderngl.Error as exc:
        raise _build_error(str(exc), sources) from None
    uniforms: dict[str, Any] = {}
    attributes: set[str] = set()
    for name in handle:
        member = handle[name]
        if isinstance(member, moderngl.Uniform):
            uniforms[name.split("[", 1)[0]] = member
        elif isinstance(member, moderngl.Attribute):
            attributes.add(name)
    return Program(handle, sources, uniforms, frozenset(attributes))


def _build_error(message: str, sources: dict[str, ExpandedSource]) -> ShaderBuildError:
    """Split moderngl's message by stage and map each log to its own source."""
    diags: list[Diagnostic] = []
    headers = list(_STAGE_HEADER.finditer(message))
    if headers:
        for n, m in enumerate(headers):
            end = headers[n + 1].start() if n + 1 < len(headers) else len(message)
            stage = m.group(1)
            diags += parse_log(message[m.end() : end], sources.get(stage), stage)
    else:  # link errors carry no stage; map through the fragment source's table
        diags += parse_log(message, sources.get("fragment"), "link")
    return ShaderBuildError(diags, message)
