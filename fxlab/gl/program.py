"""Shader programs built from include-expanded sources, with errors mapped to original files."""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Any

import moderngl
import numpy as np

from fxlab.gl import rawgl
from fxlab.shaders.errors import Diagnostic, format_diagnostics, parse_log
from fxlab.shaders.source import ExpandedSource

_STAGE_HEADER = re.compile(r"^(vertex|fragment|geometry)_shader\s*$", re.M)


class ShaderBuildError(Exception):
    """Compile or link failure, with diagnostics at original file:line."""

    def __init__(self, diagnostics: list[Diagnostic], raw_log: str) -> None:
        self.diagnostics = diagnostics
        self.raw_log = raw_log
        super().__init__(format_diagnostics(diagnostics) if diagnostics else raw_log.strip())


class UniformError(ValueError):
    """A value that does not fit the uniform it is meant for (wrong count or type)."""


_DTYPES = {"f": np.float32, "i": np.int32, "I": np.uint32, "d": np.float64}


def _flatten(value: Any) -> list[Any]:
    """Every number of a value: nested tuples/lists (vectors, arrays), bools as ints."""
    if isinstance(value, tuple | list):
        out: list[Any] = []
        for v in value:
            out.extend(_flatten(v))
        return out
    if isinstance(value, bool):
        return [int(value)]
    if isinstance(value, int | float | np.number):
        return [value]
    raise UniformError(f"a {type(value).__name__} is not a uniform value")


def encode_uniform(name: str, fmt: str, array_length: int, value: Any) -> bytes:
    """Bytes for glUniform*v: `fmt` is moderngl's per-element format ('1f', '9f', '2i', ...).

    numpy 2-d arrays are matrices in math convention (row-major) and are transposed to GL's
    column-major; tuples are already in GL order (fxlab stores matrix values column-major).
    An array longer than the active part of a GLSL array (the compiler drops unused tail
    elements) is cut to what the program has.
    """
    per, kind = int(fmt[:-1]), fmt[-1]
    need = per * array_length
    dtype = _DTYPES.get(kind, np.float32)
    if isinstance(value, np.ndarray):
        if value.ndim == 2:
            flat = np.ascontiguousarray(value.T, dtype=dtype).reshape(-1)
        elif value.ndim == 3:
            flat = np.ascontiguousarray(value.transpose(0, 2, 1), dtype=dtype).reshape(-1)
        else:
            flat = np.ascontiguousarray(value, dtype=dtype).reshape(-1)
    else:
        if value is None:
            raise UniformError(f"uniform '{name}' has no value")
        try:
            flat = np.asarray(_flatten(value), dtype=dtype)
        except (OverflowError, ValueError) as exc:
            raise UniformError(f"uniform '{name}': {exc}") from None
    if flat.size > need and flat.size % per == 0 and array_length > 1:
        flat = flat[:need]
    if flat.size != need:
        shape = f"{array_length} x {per}" if array_length > 1 else str(per)
        raise UniformError(f"uniform '{name}' takes {shape} number(s), got {flat.size}")
    return flat.tobytes()


@dataclass(eq=False)
class Program:
    handle: Any  # moderngl.Program
    sources: dict[str, ExpandedSource]
    uniforms: dict[str, Any] = field(default_factory=dict)  # base name -> moderngl.Uniform
    attributes: frozenset[str] = frozenset()
    _written: dict[str, bytes] = field(default_factory=dict, repr=False)
    _objects: dict[str, Any] = field(default_factory=dict, repr=False)
    # Uploads so far: a replayed frame (fxlab.runtime.replay) skips uniforms it wrote last frame,
    # which is right only while nobody else (another Renderer lent the program) wrote since.
    writes: int = 0

    def active_uniforms(self) -> frozenset[str]:
        return frozenset(self.uniforms)

    def has(self, name: str) -> bool:
        return name in self.uniforms

    def uniform_type(self, name: str) -> tuple[str, int] | None:
        """(moderngl element format, array length) of an active uniform, e.g. ('9f', 1) for a mat3."""
        u = self.uniforms.get(name)
        return None if u is None else (str(u.fmt), int(u.array_length))

    def set(self, name: str, value: Any) -> None:
        """Set a uniform by base name; unknown (inactive) names are ignored, bad values raise UniformError.

        A program keeps its uniform values, so a value equal to the last one written is skipped.
        """
        u = self.uniforms.get(name)
        if u is None or self._objects.get(name) is value:  # the very object written last time
            return
        data = encode_uniform(name, u.fmt, u.array_length, value)
        if self._written.get(name) != data:
            if u.gl_type == rawgl.GL_SAMPLER_CUBE_SHADOW:
                rawgl.set_sampler_unit(self.handle.glo, name, int(value))
            else:
                u.write(data)
            self._written[name] = data
            self.writes += 1
        # remember only what cannot change behind our back: scalars, tuples, read-only arrays
        frozen = isinstance(value, tuple | int | float | bool) or (
            isinstance(value, np.ndarray) and not value.flags.writeable)
        self._objects[name] = value if frozen else None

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
    failed = {stage: log for stage, src in sources.items() if (log := rawgl.compile_error(stage, src.text)) is not None}
    if failed:  # never hand moderngl a stage that does not compile: it would leak the objects
        message = "\n\n".join(f"{stage}_shader\n{'=' * 16}\n{log}" for stage, log in failed.items())
        raise _build_error(message, sources)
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
