"""Putting GPU textures on the workbench's window: UI draw lists, resource previews, screenshots.

The renderer draws into its own textures at render resolution; the window only presents
them. This module is the GL half of that: it draws UI geometry handed over as plain bytes
(the ui package converts Dear ImGui's draw data, so no imgui import is needed here), turns
any resource — cube faces, 3d slices, depth, float ranges — into an 8-bit preview the UI can
show, and reads the window's framebuffer back for screenshots.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

import moderngl
import numpy as np

from fxlab.gl.context import wrap_current_context
from fxlab.gl.textures import GpuTexture

__all__ = ["DrawCommand", "DrawList", "ResourcePreview", "UiDrawer", "display_range", "read_screen",
           "wrap_window_context"]

_UI_VERT = """#version 330
uniform mat4 u_proj;
in vec2 a_pos; in vec2 a_uv; in vec4 a_col;
out vec2 v_uv; out vec4 v_col;
void main() { v_uv = a_uv; v_col = a_col; gl_Position = u_proj * vec4(a_pos, 0.0, 1.0); }
"""
_UI_FRAG = """#version 330
uniform sampler2D u_tex;
in vec2 v_uv; in vec4 v_col;
out vec4 o_col;
void main() { o_col = v_col * texture(u_tex, v_uv); }
"""


def wrap_window_context() -> moderngl.Context:
    """The context of the window made current by the caller (glfw), adopted by moderngl."""
    return wrap_current_context()


def screen(ctx: moderngl.Context) -> Any:
    """The default framebuffer (the window's back buffer; an empty one on a headless context)."""
    if ctx.screen is not None:
        return ctx.screen
    extra = ctx.extra if isinstance(ctx.extra, dict) else {}
    fbo = extra.get("fxlab_screen")
    if fbo is None:
        fbo = ctx.detect_framebuffer(0)
        _ = ctx.error  # detecting framebuffer 0 of a surfaceless context leaves a harmless error
        extra["fxlab_screen"] = fbo
        ctx.extra = extra
    return fbo


def bind_screen(ctx: moderngl.Context) -> None:
    """Bind the default framebuffer, so that releasing render targets never leaves a dead one bound.

    moderngl restores "the bound framebuffer" after creating a new one; if that one was just
    released, GL answers GL_INVALID_OPERATION on the next framebuffer creation.
    """
    screen(ctx).use()


def upload_image(ctx: moderngl.Context, image: np.ndarray) -> Any:
    """An RGBA8 texture from a [h][w][c] image in GL order (floats 0..1 or uint8): thumbnails."""
    data = np.asarray(image)
    if data.dtype != np.uint8:
        data = np.clip(np.rint(data * 255.0), 0, 255).astype(np.uint8)
    if data.ndim == 2:
        data = data[:, :, None]
    if data.shape[2] < 4:
        pad = [data] + [data[:, :, :1]] * (3 - data.shape[2]) if data.shape[2] < 3 else [data]
        rgb = np.concatenate(pad, axis=2)[:, :, :3]
        data = np.concatenate([rgb, np.full(rgb.shape[:2] + (1,), 255, np.uint8)], axis=2)
    tex = ctx.texture((data.shape[1], data.shape[0]), 4, np.ascontiguousarray(data).tobytes())
    tex.filter = (moderngl.LINEAR, moderngl.LINEAR)
    return tex


@dataclass(frozen=True)
class DrawCommand:
    texture: int  # GL texture name
    clip: tuple[float, float, float, float]  # x0, y0, x1, y1 in display coordinates
    count: int  # indices
    offset: int  # first index


@dataclass(frozen=True)
class DrawList:
    vertices: bytes  # interleaved: 2 float pos, 2 float uv, 4 unorm8 colour (20 bytes)
    indices: bytes  # uint32 (or uint16 with index_size=2)
    commands: Sequence[DrawCommand] = field(default_factory=tuple)


class UiDrawer:
    """Draws triangle lists with per-command texture and scissor: what an immediate-mode UI emits."""

    def __init__(self, ctx: moderngl.Context, index_size: int = 4) -> None:
        self.ctx = ctx
        self.index_size = index_size
        self.program: Any = ctx.program(vertex_shader=_UI_VERT, fragment_shader=_UI_FRAG)
        self._vbo = ctx.buffer(reserve=1 << 16, dynamic=True)
        self._ibo = ctx.buffer(reserve=1 << 16, dynamic=True)
        self._vao = ctx.vertex_array(
            self.program, [(self._vbo, "2f 2f 4f1", "a_pos", "a_uv", "a_col")],
            index_buffer=self._ibo, index_element_size=index_size,
        )
        self._textures: dict[int, Any] = {}  # GL name -> moderngl texture
        self._owned: set[int] = set()

    # -- textures ---------------------------------------------------------------------------

    def create_texture(self, width: int, height: int, rgba: bytes) -> int:
        """An RGBA8 texture owned by the drawer (the UI's font atlas); returns its GL name."""
        tex = self.ctx.texture((width, height), 4, rgba)
        tex.filter = (moderngl.LINEAR, moderngl.LINEAR)
        tex.repeat_x = tex.repeat_y = False
        self._textures[tex.glo] = tex
        self._owned.add(tex.glo)
        return int(tex.glo)

    def update_texture(self, name: int, rgba: bytes) -> None:
        self._textures[name].write(rgba)

    def destroy_texture(self, name: int) -> None:
        tex = self._textures.pop(name, None)
        if tex is not None and name in self._owned:
            self._owned.discard(name)
            tex.release()

    def show(self, texture: GpuTexture | Any) -> int:
        """Make a texture (a renderer's GpuTexture or a moderngl one) drawable; returns its UI id."""
        handle = texture.handle if isinstance(texture, GpuTexture) else texture
        self._textures[int(handle.glo)] = handle
        return int(handle.glo)

    # -- drawing ----------------------------------------------------------------------------

    def draw(
        self,
        lists: Iterable[DrawList],
        display_pos: tuple[float, float],
        display_size: tuple[float, float],
        framebuffer_size: tuple[int, int],
        clear: tuple[float, float, float, float] | None = (0.11, 0.11, 0.12, 1.0),
        framebuffer: Any | None = None,
    ) -> None:
        """Draw into the window (or `framebuffer`); display coordinates have y down, as UIs do."""
        ctx = self.ctx
        fb_w, fb_h = framebuffer_size
        if fb_w <= 0 or fb_h <= 0:
            return
        (framebuffer or screen(ctx)).use()
        ctx.viewport = (0, 0, fb_w, fb_h)
        ctx.scissor = None
        if clear is not None:
            ctx.clear(*clear)
        ctx.enable_only(moderngl.BLEND)
        ctx.blend_equation = moderngl.FUNC_ADD  # type: ignore[assignment]  # moderngl takes one or two
        # colour as the UI wants it; alpha accumulated so screenshots of translucent windows stay opaque
        ctx.blend_func = (moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA,  # type: ignore[assignment]
                          moderngl.ONE, moderngl.ONE_MINUS_SRC_ALPHA)
        x0, y0 = display_pos
        w, h = display_size
        sx, sy = fb_w / max(w, 1.0), fb_h / max(h, 1.0)
        left, right, top, bottom = x0, x0 + w, y0, y0 + h
        proj = np.array(
            [[2 / (right - left), 0, 0, 0], [0, 2 / (top - bottom), 0, 0], [0, 0, -1, 0],
             [(right + left) / (left - right), (top + bottom) / (bottom - top), 0, 1]],
            dtype="f4",
        )
        self.program["u_proj"].write(proj.tobytes())
        self.program["u_tex"].value = 0
        for dl in lists:
            if not dl.commands:
                continue
            self._upload(self._vbo, dl.vertices)
            self._upload(self._ibo, dl.indices)
            for cmd in dl.commands:
                tex = self._textures.get(cmd.texture)
                cx0, cy0 = (cmd.clip[0] - x0) * sx, (cmd.clip[1] - y0) * sy
                cx1, cy1 = (cmd.clip[2] - x0) * sx, (cmd.clip[3] - y0) * sy
                if tex is None or cx1 <= cx0 or cy1 <= cy0 or cmd.count <= 0:
                    continue
                tex.use(0)
                ctx.scissor = (int(cx0), int(fb_h - cy1), int(cx1 - cx0), int(cy1 - cy0))
                self._vao.render(moderngl.TRIANGLES, vertices=cmd.count, first=cmd.offset)
        ctx.scissor = None
        ctx.disable(moderngl.BLEND)

    def _upload(self, buf: Any, data: bytes) -> None:
        if len(data) > buf.size:
            buf.orphan(max(len(data), buf.size * 2))
        buf.write(data)

    def release(self) -> None:
        for name in list(self._owned):
            self.destroy_texture(name)
        self._textures.clear()
        self._vao.release()
        self._vbo.release()
        self._ibo.release()
        self.program.release()


def read_screen(ctx: moderngl.Context, size: tuple[int, int]) -> np.ndarray:
    """The window's back buffer as uint8 [h][w][3] in GL order (row 0 at the bottom)."""
    w, h = size
    data = screen(ctx).read(viewport=(0, 0, w, h), components=3, alignment=1)
    return np.frombuffer(data, dtype=np.uint8).reshape(h, w, 3).copy()


# -- resource previews ------------------------------------------------------------------------

_PREVIEW_VERT = """#version 330
out vec2 v_uv;
void main() {
    vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);
    v_uv = p;
    gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
"""
_PREVIEW_FRAG = """#version 330
in vec2 v_uv;
out vec4 o_col;
uniform float u_lo;
uniform float u_hi;
uniform int u_gray;   // 1: show the first channel as grey (depth, r-only formats)
uniform int u_alpha;  // 1: show alpha as grey
uniform int u_channel;  // 0..3: show that channel alone as grey (an opacity slice packed in RGBA); -1: all
uniform int u_face;
uniform float u_slice;
uniform int u_cross;  // cube maps: 1 shows all six faces unfolded as a horizontal cross
uniform float u_exposure;  // stops: the value is scaled by 2^exposure before the black..white map
uniform int u_srgb;        // 1: encode the mapped value for display (linear data seen as a picture)
bool g_outside = false;  // a cell of the cross that holds no face
vec3 cube_dir(int face, vec2 uv) {
    vec2 st = uv * 2.0 - 1.0;
    if (face == 0) return vec3(1.0, -st.y, -st.x);
    if (face == 1) return vec3(-1.0, -st.y, st.x);
    if (face == 2) return vec3(st.x, 1.0, st.y);
    if (face == 3) return vec3(st.x, -1.0, -st.y);
    if (face == 4) return vec3(st.x, -st.y, 1.0);
    return vec3(-st.x, -st.y, -1.0);
}
// The cross, 4 x 3 cells:   . +Y  .  .
//                          -X +Z +X -Z
//                           . -Y  .  .
// Each face is shown the way GL stores it (s to the right, t down), so neighbouring faces meet.
int cross_face(out vec2 local) {
    vec2 cell = vec2(v_uv.x * 4.0, (1.0 - v_uv.y) * 3.0);
    ivec2 c = ivec2(min(floor(cell), vec2(3.0, 2.0)));
    local = fract(cell);
    if (c.y == 1) return c.x == 0 ? 1 : (c.x == 1 ? 4 : (c.x == 2 ? 0 : 5));
    if (c.x == 1) return c.y == 0 ? 2 : 3;
    return -1;
}
SAMPLER_DECL
void main() {
    vec4 texel = FETCH;
    if (g_outside) {
        o_col = vec4(0.13, 0.13, 0.14, 1.0);
        return;
    }
    vec3 c = u_alpha == 1 ? vec3(texel.a) : (u_gray == 1 ? vec3(texel.r) : texel.rgb);
    if (u_channel >= 0) c = vec3(texel[u_channel]);
    c = (c * exp2(u_exposure) - u_lo) / max(u_hi - u_lo, 1e-20);
    c = clamp(c, 0.0, 1.0);
    if (u_srgb == 1) c = mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(0.0031308, c));
    bool bad = any(isnan(texel)) || any(isinf(texel));
    o_col = bad ? vec4(1.0, 0.0, 1.0, 1.0) : vec4(c, 1.0);
}
"""
_CROSS_FETCH = """
vec4 cross_texel() {
    vec2 local;
    int face = cross_face(local);
    g_outside = face < 0;
    return g_outside ? vec4(0.0) : texture(u_src, cube_dir(face, local));
}
"""
_CUBE_FETCH = "(u_cross == 1 ? cross_texel() : texture(u_src, cube_dir(u_face, v_uv)))"
_SAMPLERS = {
    "2d": ("uniform sampler2D u_src;", "texture(u_src, v_uv)"),
    "depth": ("uniform sampler2D u_src;", "texture(u_src, v_uv)"),
    "cube": ("uniform samplerCube u_src;" + _CROSS_FETCH, _CUBE_FETCH),
    "depth_cube": ("uniform samplerCube u_src;" + _CROSS_FETCH, _CUBE_FETCH),
    "3d": ("uniform sampler3D u_src;", "texture(u_src, vec3(v_uv, u_slice))"),
    "2d_array": ("uniform sampler2DArray u_src;", "texture(u_src, vec3(v_uv, u_slice))"),
}


@dataclass
class PreviewSettings:
    face: int = 0  # cube face, +X..-Z
    slice: int = 0  # 3d slice or array layer
    lo: float = 0.0
    hi: float = 1.0
    alpha: bool = False
    channel: int = -1  # 0..3 shows one channel as grey (RGBA-packed slices); -1 the colour (or alpha)
    cross: bool = False  # cube maps: every face at once, unfolded as a cross (else `face` alone)
    exposure: float = 0.0  # stops, applied before lo..hi
    srgb: bool = False  # encode for display after the lo..hi map


class ResourcePreview:
    """Renders one face / slice of any texture into an RGBA8 image, mapping lo..hi to black..white."""

    MAX_SIDE = 512

    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        self._programs: dict[str, Any] = {}
        self._vaos: dict[str, Any] = {}
        self._target: Any = None
        self._fbo: Any = None

    def _program(self, kind: str) -> tuple[Any, Any]:
        if kind not in self._programs:
            decl, fetch = _SAMPLERS[kind]
            frag = _PREVIEW_FRAG.replace("SAMPLER_DECL", decl).replace("FETCH", fetch)
            prog = self.ctx.program(vertex_shader=_PREVIEW_VERT, fragment_shader=frag)
            self._programs[kind] = prog
            self._vaos[kind] = self.ctx.vertex_array(prog, [])
        return self._programs[kind], self._vaos[kind]

    def size_for(self, tex: GpuTexture, settings: PreviewSettings | None = None) -> tuple[int, int]:
        w, h = tex.width, tex.height
        if settings is not None and settings.cross and tex.faces == 6:
            w, h = 4 * w, 3 * h
        scale = min(1.0, self.MAX_SIDE / max(w, h))
        return max(1, round(w * scale)), max(1, round(h * scale))

    def render(self, tex: GpuTexture, settings: PreviewSettings) -> Any:
        """The preview texture (moderngl, RGBA8), valid until the next call."""
        size = self.size_for(tex, settings)
        if self._target is None or self._target.size != size:
            if self._target is not None:
                self._fbo.release()
                self._target.release()
            self._target = self.ctx.texture(size, 4)
            self._target.filter = (moderngl.NEAREST, moderngl.NEAREST)
            self._fbo = self.ctx.framebuffer(color_attachments=[self._target])
        prog, vao = self._program(tex.kind)
        handle = tex.handle
        compare = getattr(handle, "compare_func", "") if tex.fmt.depth else ""
        if compare:
            handle.compare_func = ""  # read depth values, not comparison results
        try:
            self._fbo.use()
            self.ctx.viewport = (0, 0, *size)
            self.ctx.scissor = None
            self.ctx.disable(moderngl.BLEND | moderngl.DEPTH_TEST | moderngl.CULL_FACE)
            handle.use(location=0)
            values = {
                "u_src": 0, "u_lo": float(settings.lo), "u_hi": float(settings.hi),
                "u_gray": int(tex.fmt.depth or tex.fmt.components == 1), "u_alpha": int(settings.alpha),
                "u_channel": _channel(tex, settings),
                "u_face": int(settings.face) % 6,
                "u_cross": int(settings.cross and tex.faces == 6),
                "u_exposure": float(settings.exposure), "u_srgb": int(settings.srgb),
                "u_slice": (settings.slice + 0.5) / max(tex.layers, 1),
            }
            if tex.kind == "2d_array":
                values["u_slice"] = float(settings.slice)
            for k, v in values.items():
                if k in prog:
                    prog[k].value = v
            vao.render(moderngl.TRIANGLES, vertices=3)
        finally:
            if compare:
                handle.compare_func = compare
            bind_screen(self.ctx)  # never leave a private framebuffer bound (see bind_screen)
        return self._target

    def release(self) -> None:
        bind_screen(self.ctx)
        for p in self._programs.values():
            p.release()
        if self._target is not None:
            self._fbo.release()
            self._target.release()


def _channel(tex: GpuTexture, settings: PreviewSettings) -> int:
    """The single channel shown, or -1; a channel the format lacks shows the colour."""
    return settings.channel if 0 <= settings.channel < tex.fmt.components else -1


def value_range(tex: GpuTexture, settings: PreviewSettings) -> tuple[float, float]:
    """Finite min and max of what the preview shows (for 'auto' float ranges)."""
    data = tex.read(settings.face if tex.faces == 6 and not settings.cross else None)
    if data.ndim == 4 and not (tex.faces == 6 and settings.cross):
        data = data[min(settings.slice, data.shape[0] - 1)]
    channel = _channel(tex, settings)
    if channel >= 0:
        data = data[..., channel : channel + 1]
    elif settings.alpha and data.shape[-1] == 4:
        data = data[..., 3:]
    elif data.shape[-1] >= 3:
        data = data[..., :3]
    else:
        data = data[..., :1]
    arr = data.astype(np.float32) / (255.0 if data.dtype == np.uint8 else 1.0)
    lo, hi = display_range(arr, depth=bool(tex.fmt.depth) and not settings.alpha)
    gain = 2.0 ** settings.exposure  # the range is of the exposed values the shader maps
    return lo * gain, hi * gain


DEPTH_CLEAR = 1.0


def display_range(arr: np.ndarray, depth: bool = False) -> tuple[float, float]:
    """Finite min and max of an image, the range an 'auto' preview maps to black..white.

    For depth the clear value (1.0, where nothing was drawn) is left out: with it the
    range would end at the far plane and everything drawn would crush to black.
    """
    finite = arr[np.isfinite(arr)]
    if depth:
        drawn = finite[finite < DEPTH_CLEAR]
        finite = drawn if drawn.size else finite
    if finite.size == 0:
        return 0.0, 1.0
    lo, hi = float(finite.min()), float(finite.max())
    return (lo, hi) if hi > lo else (lo, lo + 1.0)
