"""Geometry on the GPU and per-pass fixed-function state."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import moderngl
import numpy as np

from fxlab.gl.program import Program

# Interleaved layout of fxlab.scene.mesh.MeshData.interleaved(): name, float count.
MESH_ATTRIBUTES = (("a_position", 3), ("a_normal", 3), ("a_uv", 2), ("a_tangent", 4))


@dataclass(eq=False)
class Geometry:
    """Vertex and index buffers of one mesh, shared by every program that draws it."""

    vbo: Any
    ibo: Any | None
    vertex_count: int
    index_count: int

    def release(self) -> None:
        self.vbo.release()
        if self.ibo is not None:
            self.ibo.release()


def upload_geometry(ctx: moderngl.Context, interleaved: np.ndarray, indices: np.ndarray | None) -> Geometry:
    vbo = ctx.buffer(np.ascontiguousarray(interleaved, dtype=np.float32).tobytes())
    ibo = (
        ctx.buffer(np.ascontiguousarray(indices, dtype=np.uint32).tobytes()) if indices is not None else None
    )
    return Geometry(vbo, ibo, int(interleaved.shape[0]), int(indices.size) if indices is not None else 0)


def mesh_vertex_array(ctx: moderngl.Context, program: Program, geo: Geometry) -> Any:
    """A VAO feeding only the attributes the program uses (unused ones become padding)."""
    fmt: list[str] = []
    names: list[str] = []
    for name, count in MESH_ATTRIBUTES:
        if name in program.attributes:
            fmt.append(f"{count}f")
            names.append(name)
        else:
            fmt.append(f"{count * 4}x")
    content = [(geo.vbo, " ".join(fmt), *names)] if names else []
    if geo.ibo is not None:
        return ctx.vertex_array(program.handle, content, index_buffer=geo.ibo, index_element_size=4)
    return ctx.vertex_array(program.handle, content)


def fullscreen_vertex_array(ctx: moderngl.Context, program: Program) -> Any:
    """A buffer-less VAO: the fullscreen-triangle vertex shader derives corners from gl_VertexID."""
    return ctx.vertex_array(program.handle, [])


_FACTORS = {
    "zero": moderngl.ZERO,
    "one": moderngl.ONE,
    "src_color": moderngl.SRC_COLOR,
    "one_minus_src_color": moderngl.ONE_MINUS_SRC_COLOR,
    "dst_color": moderngl.DST_COLOR,
    "one_minus_dst_color": moderngl.ONE_MINUS_DST_COLOR,
    "src_alpha": moderngl.SRC_ALPHA,
    "one_minus_src_alpha": moderngl.ONE_MINUS_SRC_ALPHA,
    "dst_alpha": moderngl.DST_ALPHA,
    "one_minus_dst_alpha": moderngl.ONE_MINUS_DST_ALPHA,
    "constant_color": 0x8001,
    "one_minus_constant_color": 0x8002,
    "constant_alpha": 0x8003,
    "one_minus_constant_alpha": 0x8004,
    "src_alpha_saturate": 0x0308,
}
_OPS = {
    "add": moderngl.FUNC_ADD,
    "subtract": moderngl.FUNC_SUBTRACT,
    "reverse_subtract": moderngl.FUNC_REVERSE_SUBTRACT,
    "min": moderngl.MIN,
    "max": moderngl.MAX,
}
_DEPTH_FUNCS = {
    "never": "0",
    "less": "<",
    "equal": "==",
    "less_equal": "<=",
    "greater": ">",
    "not_equal": "!=",
    "greater_equal": ">=",
    "always": "1",
}


@dataclass(frozen=True)
class PassState:
    """Everything fixed-function a pass sets; applied in full before each pass."""

    blend: tuple[str, str, str, str, str, str] | None = None  # src, dst, op, src_a, dst_a, op_a
    depth_test: bool = False
    depth_func: str = "less"
    depth_write: bool = True
    cull: str = "none"
    polygon_offset: tuple[float, float] | None = None
    color_mask: tuple[bool, bool, bool, bool] = (True, True, True, True)


def apply_state(ctx: moderngl.Context, fbo: Any, state: PassState) -> None:
    flags = 0
    if state.blend is not None:
        flags |= moderngl.BLEND
        src, dst, op, src_a, dst_a, op_a = state.blend
        ctx.blend_func = (_FACTORS[src], _FACTORS[dst], _FACTORS[src_a], _FACTORS[dst_a])
        ctx.blend_equation = (_OPS[op], _OPS[op_a])
    if state.depth_test:
        flags |= moderngl.DEPTH_TEST
        ctx.depth_func = _DEPTH_FUNCS[state.depth_func]
    if state.cull != "none":
        flags |= moderngl.CULL_FACE
        ctx.cull_face = state.cull
    ctx.enable_only(flags)
    ctx.polygon_offset = state.polygon_offset or (0.0, 0.0)
    fbo.depth_mask = state.depth_write
    fbo.color_mask = state.color_mask
