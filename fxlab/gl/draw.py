"""Geometry on the GPU and per-pass fixed-function state."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import partial
from typing import Any

import moderngl
import numpy as np

from fxlab.gl import rawgl
from fxlab.gl.multisample import ALPHA_TO_COVERAGE, set_alpha_to_coverage
from fxlab.gl.program import Program
from fxlab.gl.targets import RenderTarget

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


def draw_call(vao: Any, *, vertices: int = -1, instances: int = -1) -> Callable[[], None]:
    """`vao.render(vertices=..., instances=...)` as a prepared call: moderngl's render is a Python
    wrapper around its C object, and a replayed frame of small passes is mostly such wrappers."""
    if vao.scope is None:
        return partial(vao.mglo.render, vao.mode, vertices, 0, instances)
    return partial(vao.render, vertices=vertices, instances=instances)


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


_CONSTANT_FACTORS = frozenset(("constant_color", "one_minus_constant_color", "constant_alpha",
                               "one_minus_constant_alpha"))  # fmt: skip


@dataclass(frozen=True)
class PassState:
    """Everything fixed-function a pass sets; applied in full before each pass."""

    blend: tuple[str, str, str, str, str, str] | None = None  # src, dst, op, src_a, dst_a, op_a
    blend_constant: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
    depth_test: bool = False
    depth_func: str = "less"
    depth_write: bool = True
    cull: str = "none"
    polygon_offset: tuple[float, float] | None = None
    color_mask: tuple[bool, bool, bool, bool] = (True, True, True, True)
    alpha_to_coverage: bool = False  # the fragment's alpha picks the samples it covers (MSAA targets)


def check_state(state: PassState) -> None:
    """Refuse names GL does not know before anything is drawn (ValueError names the bad one)."""
    if state.blend is not None:
        src, dst, op, src_a, dst_a, op_a = state.blend
        for f in (src, dst, src_a, dst_a):
            if f not in _FACTORS:
                raise ValueError(f"unknown blend factor '{f}'")
        for o in (op, op_a):
            if o not in _OPS:
                raise ValueError(f"unknown blend equation '{o}'")
    if state.depth_func not in _DEPTH_FUNCS:
        raise ValueError(f"unknown depth function '{state.depth_func}'")
    if state.cull not in ("none", "back", "front"):
        raise ValueError(f"unknown cull mode '{state.cull}'")


POLYGON_OFFSET: dict[int, tuple[float, float]] = {}  # id(context) -> the offset TargetState set last (only it sets one)
FRAME_STATE: dict[int, tuple[Any, ...]] = {}  # id(context) -> the fixed-function state a bind set last this frame


def frame_start(ctx: moderngl.Context) -> None:
    """Forget what the binds of the last frame set: code outside fxlab (the window's UI, another
    library) may have changed blending, enables or the depth function since, so the first bind of
    a frame sets all of it."""
    FRAME_STATE.pop(id(ctx), None)


class TargetState:
    """A pass's framebuffer, viewport and fixed-function state, prepared once and applied by calling it.

    Everything a pass sets before it draws, with GL's names looked up at construction: a pass
    calls it on every draw, and a replayed frame (fxlab.runtime.replay) calls nothing else to
    bind. Within a frame (from `frame_start`) only fxlab's binds touch GL state, so a bind whose
    enables, blending, depth function, cull face, alpha-to-coverage and polygon offset are the
    ones the bind before it set leaves them; the first bind of a frame sets them all, whatever
    other code did between frames. The polygon offset and the write masks, which moderngl keeps
    and which make Mesa revalidate when set, are set only when they differ from what fxlab set.
    """

    def __init__(self, ctx: moderngl.Context, target: RenderTarget, viewport: tuple[int, int, int, int] | None,
                 state: PassState, clear: tuple[Any, float | None] | None = None) -> None:  # fmt: skip
        """`clear` (colour, depth): glClear the bound target once the state is set (its write masks must be full)."""
        self.ctx = ctx
        # moderngl's clear is glClear with the framebuffer's (here: full) masks, and costs half of two ctypes calls
        self.clear = None if clear is None else ((*(clear[0] or (0.0, 0.0, 0.0, 0.0)),), clear[1])
        self._key = id(ctx)
        self.target, self.state = target, state
        self.fbo = target.fbo
        self._use = self.fbo.mglo.use  # Framebuffer.use less its Python wrapper (which notes ctx.fbo: done here)
        self._clear: Callable[[], None] | None = None  # the same for Framebuffer.clear, arguments bound
        if self.clear is not None:
            rgba, depth = self.clear
            self._clear = partial(self.fbo.mglo.clear, *rgba, 1.0 if depth is None else depth, None)
        self.viewport = viewport or (0, 0, target.size[0], target.size[1])
        flags = 0
        self.blend: tuple[tuple[int, int, int, int], tuple[int, int]] | None = None
        self.blend_constant: tuple[float, float, float, float] | None = None
        if state.blend is not None:
            flags |= moderngl.BLEND
            src, dst, op, src_a, dst_a, op_a = state.blend
            self.blend = ((_FACTORS[src], _FACTORS[dst], _FACTORS[src_a], _FACTORS[dst_a]), (_OPS[op], _OPS[op_a]))
            if _CONSTANT_FACTORS.intersection((src, dst, src_a, dst_a)):
                self.blend_constant = state.blend_constant
        self.depth_func = _DEPTH_FUNCS[state.depth_func] if state.depth_test else None
        if state.depth_test:
            flags |= moderngl.DEPTH_TEST
        self.cull = state.cull if state.cull != "none" else None
        if self.cull is not None:
            flags |= moderngl.CULL_FACE
        self.flags = flags
        self.alpha_to_coverage = state.alpha_to_coverage
        self.offset = state.polygon_offset or (0.0, 0.0)
        self.depth_mask = state.depth_write
        # moderngl wants one colour mask per attachment when there are several
        n = target.colors
        self.color_mask: Any = state.color_mask if n == 1 else tuple(state.color_mask for _ in range(n)) if n else None
        # what FRAME_STATE compares: all the fixed-function state this bind sets
        self.fixed = (flags, self.blend, self.blend_constant, self.depth_func, self.cull, self.alpha_to_coverage,
                      self.offset)  # fmt: skip

    def __call__(self) -> None:
        """Bind the framebuffer with the viewport, then set the state (binding again only if a write mask changed).

        Each use() is six GL calls, and Mesa revalidates after each.
        """
        fbo, target = self.fbo, self.target
        if target.viewport != self.viewport:
            fbo.viewport = target.viewport = self.viewport
        self.ctx.fbo = fbo
        self._use()
        if FRAME_STATE.get(self._key) != self.fixed:
            self._set_fixed()
        color = self.color_mask
        if target.depth_mask != self.depth_mask or (color is not None and target.color_mask != color):
            target.set_masks(color, self.depth_mask)
            fbo.use()  # moderngl 5.13 sends write masks to GL only when a framebuffer is bound, not when set
        if self._clear is not None:
            self._clear()

    def _set_fixed(self) -> None:
        ctx = self.ctx
        if self.blend is not None:
            ctx.blend_func, ctx.blend_equation = self.blend  # type: ignore[assignment]
            if self.blend_constant is not None:
                rawgl.blend_color(self.blend_constant)
        if self.depth_func is not None:
            ctx.depth_func = self.depth_func
        if self.cull is not None:
            ctx.cull_face = self.cull
        ctx.enable_only(self.flags)
        if ALPHA_TO_COVERAGE.get(self._key, False) != self.alpha_to_coverage:
            set_alpha_to_coverage(ctx, self.alpha_to_coverage)
        if POLYGON_OFFSET.get(self._key) != self.offset:
            ctx.polygon_offset = POLYGON_OFFSET[self._key] = self.offset
        FRAME_STATE[self._key] = self.fixed
