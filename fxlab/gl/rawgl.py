"""The few raw GL calls moderngl 5.13 lacks, through ctypes.

moderngl refuses a cube (or 3D) texture as a framebuffer attachment, has no 32-bit
float depth textures and cannot write a cube's mip level. Both need only a handful of entry points, taken from the glvnd
dispatch library so they reach whichever context is current (EGL or the window's GLX).
"""

from __future__ import annotations

import ctypes
import ctypes.util
from functools import cache

import numpy as np

GL_TEXTURE_2D = 0x0DE1
GL_TEXTURE_3D = 0x806F
GL_TEXTURE_CUBE_MAP = 0x8513
GL_TEXTURE_CUBE_MAP_POSITIVE_X = 0x8515
GL_TEXTURE_2D_ARRAY = 0x8C1A
GL_FRAMEBUFFER = 0x8D40
GL_COLOR_ATTACHMENT0 = 0x8CE0
GL_DEPTH_ATTACHMENT = 0x8D00
GL_FRAMEBUFFER_COMPLETE = 0x8CD5
GL_DEPTH_COMPONENT = 0x1902
GL_DEPTH_COMPONENT32F = 0x8CAC
GL_FLOAT = 0x1406
GL_TEXTURE_CUBE_MAP_SEAMLESS = 0x884F
GL_SAMPLE_ALPHA_TO_COVERAGE = 0x809E
GL_SAMPLER_CUBE_SHADOW = 0x8DC5  # moderngl 5.13 writes garbage into uniforms of this type


class _GL:
    def __init__(self) -> None:
        name = ctypes.util.find_library("OpenGL") or ctypes.util.find_library("GL") or "libGL.so.1"
        lib = ctypes.CDLL(name)
        u, i, vp = ctypes.c_uint, ctypes.c_int, ctypes.c_void_p
        self.gen_framebuffers = lib.glGenFramebuffers
        self.gen_framebuffers.argtypes = [i, ctypes.POINTER(u)]
        self.delete_framebuffers = lib.glDeleteFramebuffers
        self.delete_framebuffers.argtypes = [i, ctypes.POINTER(u)]
        self.bind_framebuffer = lib.glBindFramebuffer
        self.bind_framebuffer.argtypes = [u, u]
        self.framebuffer_texture_2d = lib.glFramebufferTexture2D
        self.framebuffer_texture_2d.argtypes = [u, u, u, u, i]
        self.framebuffer_texture_layer = lib.glFramebufferTextureLayer
        self.framebuffer_texture_layer.argtypes = [u, u, u, i, i]
        self.framebuffer_texture = lib.glFramebufferTexture
        self.framebuffer_texture.argtypes = [u, u, u, i]
        self.draw_buffers = lib.glDrawBuffers
        self.draw_buffers.argtypes = [i, ctypes.POINTER(u)]
        self.check_status = lib.glCheckFramebufferStatus
        self.check_status.argtypes = [u]
        self.check_status.restype = u
        self.bind_texture = lib.glBindTexture
        self.bind_texture.argtypes = [u, u]
        self.tex_image_2d = lib.glTexImage2D
        self.tex_image_2d.argtypes = [u, i, i, i, i, i, u, u, vp]
        self.tex_sub_image_2d = lib.glTexSubImage2D
        self.tex_sub_image_2d.argtypes = [u, i, i, i, i, i, u, u, vp]
        self.tex_parameter_i = lib.glTexParameteri
        self.tex_parameter_i.argtypes = [u, u, i]
        f = ctypes.c_float
        self.blend_color = lib.glBlendColor
        self.blend_color.argtypes = [f, f, f, f]
        self.clear_buffer_fv = lib.glClearBufferfv
        self.clear_buffer_fv.argtypes = [u, i, ctypes.POINTER(f)]
        self.clear_color = lib.glClearColor
        self.clear_color.argtypes = [f, f, f, f]
        self.clear_depth = lib.glClearDepthf
        self.clear_depth.argtypes = [f]
        self.clear = lib.glClear
        self.clear.argtypes = [u]
        self.blit_framebuffer = lib.glBlitFramebuffer
        self.blit_framebuffer.argtypes = [i, i, i, i, i, i, i, i, u, u]
        self.get_uniform_location = lib.glGetUniformLocation
        self.get_uniform_location.argtypes = [u, ctypes.c_char_p]
        self.get_uniform_location.restype = i
        self.program_uniform_1i = lib.glProgramUniform1i
        self.program_uniform_1i.argtypes = [u, i, i]
        self.create_shader = lib.glCreateShader
        self.create_shader.argtypes = [u]
        self.create_shader.restype = u
        self.shader_source = lib.glShaderSource
        self.shader_source.argtypes = [u, i, ctypes.POINTER(ctypes.c_char_p), vp]
        self.compile_shader = lib.glCompileShader
        self.compile_shader.argtypes = [u]
        self.get_shader_iv = lib.glGetShaderiv
        self.get_shader_iv.argtypes = [u, u, ctypes.POINTER(i)]
        self.get_shader_info_log = lib.glGetShaderInfoLog
        self.get_shader_info_log.argtypes = [u, i, ctypes.POINTER(i), ctypes.c_char_p]
        self.delete_shader = lib.glDeleteShader
        self.delete_shader.argtypes = [u]
        self.enable = lib.glEnable
        self.enable.argtypes = [u]
        self.disable = lib.glDisable
        self.disable.argtypes = [u]


@cache
def gl() -> _GL:
    return _GL()


Attachment = tuple[int, int, int | None]  # (texture glo, GL target kind, face-or-layer)


def make_framebuffer(
    colors: list[tuple[int, str, int | None]], depth: tuple[int, str, int | None] | None
) -> int:
    """Build an FBO from (glo, kind, face/layer) attachments; returns its GL id.

    kind is '2d', 'cube' (index = face), 'array' or '3d' (index = layer, None = layered).
    """
    g = gl()
    fid = ctypes.c_uint(0)
    g.gen_framebuffers(1, ctypes.byref(fid))
    g.bind_framebuffer(GL_FRAMEBUFFER, fid.value)

    def attach(point: int, glo: int, kind: str, index: int | None) -> None:
        if kind == "2d":
            g.framebuffer_texture_2d(GL_FRAMEBUFFER, point, GL_TEXTURE_2D, glo, 0)
        elif kind == "cube" and index is not None:
            g.framebuffer_texture_2d(GL_FRAMEBUFFER, point, GL_TEXTURE_CUBE_MAP_POSITIVE_X + index, glo, 0)
        elif index is None:
            g.framebuffer_texture(GL_FRAMEBUFFER, point, glo, 0)  # layered: pick with gl_Layer
        else:
            g.framebuffer_texture_layer(GL_FRAMEBUFFER, point, glo, 0, index)

    for n, (glo, kind, index) in enumerate(colors):
        attach(GL_COLOR_ATTACHMENT0 + n, glo, kind, index)
    if depth is not None:
        attach(GL_DEPTH_ATTACHMENT, *depth)
    bufs = (ctypes.c_uint * max(1, len(colors)))(*[GL_COLOR_ATTACHMENT0 + n for n in range(len(colors))])
    g.draw_buffers(len(colors), bufs)
    status = g.check_status(GL_FRAMEBUFFER)
    if status != GL_FRAMEBUFFER_COMPLETE:
        g.delete_framebuffers(1, ctypes.byref(fid))
        raise RuntimeError(f"framebuffer incomplete (status 0x{status:x})")
    return int(fid.value)


def delete_framebuffer(fbo_id: int) -> None:
    fid = ctypes.c_uint(fbo_id)
    gl().delete_framebuffers(1, ctypes.byref(fid))


def make_depth32f_storage(glo: int, width: int, height: int, cube: bool = False) -> None:
    """Re-specify a moderngl depth texture's storage (2d, or all six cube faces) as 32-bit float depth."""
    g = gl()
    target = GL_TEXTURE_CUBE_MAP if cube else GL_TEXTURE_2D
    g.bind_texture(target, glo)
    images = [GL_TEXTURE_CUBE_MAP_POSITIVE_X + f for f in range(6)] if cube else [GL_TEXTURE_2D]
    for image in images:
        g.tex_image_2d(image, 0, GL_DEPTH_COMPONENT32F, width, height, 0, GL_DEPTH_COMPONENT, GL_FLOAT, None)
    g.bind_texture(target, 0)


GL_TEXTURE_WRAP_S = 0x2802
GL_TEXTURE_WRAP_T = 0x2803
GL_TEXTURE_WRAP_R = 0x8072
GL_MIRRORED_REPEAT = 0x8370


GL_RGBA = 0x1908


def write_cube_level(glo: int, face: int, level: int, rgba: np.ndarray) -> None:
    """Replace one face of one mip level of an allocated cube with float32 rgba [n][n][4] (moderngl has no level)."""
    data = np.ascontiguousarray(rgba, dtype=np.float32)
    g = gl()
    g.bind_texture(GL_TEXTURE_CUBE_MAP, glo)
    g.tex_sub_image_2d(GL_TEXTURE_CUBE_MAP_POSITIVE_X + face, level, 0, 0, data.shape[1], data.shape[0],
                       GL_RGBA, GL_FLOAT, data.ctypes.data)
    g.bind_texture(GL_TEXTURE_CUBE_MAP, 0)


def set_mirrored_wrap(target: int, glo: int) -> None:
    """moderngl only offers repeat or clamp; designers also ask for mirror."""
    g = gl()
    g.bind_texture(target, glo)
    for pname in (GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R):
        g.tex_parameter_i(target, pname, GL_MIRRORED_REPEAT)
    g.bind_texture(target, 0)


GL_COLOR = 0x1800
GL_DEPTH = 0x1801
_FLOAT4 = ctypes.c_float * 4  # array types are costly to create: make them once
_FLOAT1 = ctypes.c_float * 1


def clear_color_attachment(index: int, rgba: tuple[float, float, float, float]) -> None:
    """Clear one colour attachment of the bound framebuffer (glClear would clear all of them)."""
    gl().clear_buffer_fv(GL_COLOR, index, _FLOAT4(*rgba))


def clear_depth_attachment(depth: float) -> None:
    gl().clear_buffer_fv(GL_DEPTH, 0, _FLOAT1(depth))


GL_COLOR_BUFFER_BIT = 0x4000
GL_DEPTH_BUFFER_BIT = 0x0100


def clear_all(rgba: tuple[float, float, float, float] | None, depth: float | None) -> None:
    """glClear of every colour attachment (to one value) and/or the depth of the bound framebuffer.

    llvmpipe defers glClear into its tiles but runs glClearBuffer at once, single-threaded: for
    whole targets this is many times cheaper.
    """
    g = gl()
    bits = 0
    if rgba is not None:
        r, gr, b, a = rgba
        g.clear_color(float(r), float(gr), float(b), float(a))
        bits |= GL_COLOR_BUFFER_BIT
    if depth is not None:
        g.clear_depth(float(depth))
        bits |= GL_DEPTH_BUFFER_BIT
    if bits:
        g.clear(bits)


def blend_color(rgba: tuple[float, float, float, float]) -> None:
    """The constant colour of constant_* blend factors (moderngl has no setter for it)."""
    gl().blend_color(*(float(x) for x in rgba))


GL_READ_FRAMEBUFFER = 0x8CA8
GL_DRAW_FRAMEBUFFER = 0x8CA9
GL_NEAREST = 0x2600


def blit(src_fbo: int, dst_fbo: int, width: int, height: int, depth: bool) -> None:
    """Copy every texel of one framebuffer's first colour attachment (or its depth) into another's.

    Leaves `dst_fbo` bound for both reading and drawing.
    """
    g = gl()
    g.bind_framebuffer(GL_READ_FRAMEBUFFER, src_fbo)
    g.bind_framebuffer(GL_DRAW_FRAMEBUFFER, dst_fbo)
    bits = GL_DEPTH_BUFFER_BIT if depth else GL_COLOR_BUFFER_BIT
    g.blit_framebuffer(0, 0, width, height, 0, 0, width, height, bits, GL_NEAREST)
    g.bind_framebuffer(GL_FRAMEBUFFER, dst_fbo)


def set_sampler_unit(program_glo: int, name: str, unit: int) -> None:
    """Point a sampler uniform at a texture unit, for the sampler types moderngl cannot write."""
    g = gl()
    location = g.get_uniform_location(program_glo, name.encode())
    if location >= 0:
        g.program_uniform_1i(program_glo, location, unit)
SHADER_TYPES = {"vertex": 0x8B31, "fragment": 0x8B30, "geometry": 0x8DD9}
_COMPILE_STATUS, _INFO_LOG_LENGTH = 0x8B81, 0x8B84


def compile_error(stage: str, text: str) -> str | None:
    """Compile one stage on its own and delete it again: its info log if it fails, else None.

    moderngl (5.13) does not delete the shader and program objects of a program whose stage
    fails to compile: about 7 KB per failed build stays behind, which a live-reload session
    full of half-typed shaders piles up. Compiling each stage here first, and deleting it,
    keeps failed builds out of moderngl.
    """
    g = gl()
    shader = g.create_shader(SHADER_TYPES[stage])
    if not shader:
        return None  # let moderngl report what is wrong with the context
    try:
        src = ctypes.c_char_p(text.encode("utf-8"))
        g.shader_source(shader, 1, ctypes.byref(src), None)
        g.compile_shader(shader)
        ok = ctypes.c_int()
        g.get_shader_iv(shader, _COMPILE_STATUS, ctypes.byref(ok))
        if ok.value:
            return None
        size = ctypes.c_int()
        g.get_shader_iv(shader, _INFO_LOG_LENGTH, ctypes.byref(size))
        buf = ctypes.create_string_buffer(max(size.value, 1))
        g.get_shader_info_log(shader, len(buf), None, buf)
        return buf.value.decode("utf-8", errors="replace")
    finally:
        g.delete_shader(shader)


def set_capability(cap: int, on: bool) -> None:
    """glEnable / glDisable of a capability moderngl has no flag for."""
    (gl().enable if on else gl().disable)(cap)
