"""Creating GL contexts: headless EGL for the CLI and tests, the window's for the workbench.

Software rendering through Mesa llvmpipe is the reference (goldens are blessed on it), so
the renderer string and Mesa version are exposed to callers that record them.
"""

from __future__ import annotations

import os
import re
from collections.abc import Callable
from dataclasses import dataclass
from functools import partial
from typing import Any

import moderngl

REQUIRED_GL = 330

INSTALL_HINT = (
    "fxlab needs OpenGL 3.3 through EGL. On Debian/Ubuntu install the Mesa EGL driver: "
    "'apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri' (tools/setup.sh does this when run as root)."
)


class GLUnavailable(RuntimeError):
    """No usable GL context could be created; the message says what to install."""


class GLError(RuntimeError):
    """A GL call failed (driver refusal, incomplete framebuffer, GL error flag); the text is GL's."""


# What a GL call made through fxlab.gl may raise: callers outside fxlab.gl catch these without
# importing moderngl.
GL_EXCEPTIONS: tuple[type[Exception], ...] = (moderngl.Error, GLError)


NO_ERROR = "GL_NO_ERROR"  # what `error_flag`'s reader returns while the flag is clear


def error_flag(ctx: moderngl.Context) -> Callable[[], str]:
    """A reader of the GL error flag (glGetError; reading clears it) that is one C call, no Python
    frame: a replayed frame of small passes is mostly Python, and reads it once."""
    return partial(getattr, ctx.mglo, "error")


def pending_error(ctx: moderngl.Context) -> str | None:
    """The GL error flag (glGetError), or None when it is clear. Reading it clears it.

    Read once per frame: moderngl's own object answers with one Python call less than `ctx.error`.
    """
    err = ctx.mglo.error
    return None if err == "GL_NO_ERROR" else str(err)


@dataclass(frozen=True)
class RendererInfo:
    renderer: str
    version: str
    vendor: str
    glsl: str

    @property
    def mesa_version(self) -> str | None:
        m = re.search(r"Mesa (\d+\.\d+(?:\.\d+)?)", self.version)
        return m.group(1) if m else None

    @property
    def is_llvmpipe(self) -> bool:
        return "llvmpipe" in self.renderer.lower()

    @property
    def is_software(self) -> bool:
        low = self.renderer.lower()
        return any(s in low for s in ("llvmpipe", "softpipe", "swrast", "lavapipe"))

    def as_dict(self) -> dict[str, str | None]:
        return {
            "renderer": self.renderer,
            "version": self.version,
            "vendor": self.vendor,
            "glsl": self.glsl,
            "mesa": self.mesa_version,
        }


def renderer_info(ctx: moderngl.Context) -> RendererInfo:
    info = ctx.info
    return RendererInfo(
        renderer=str(info.get("GL_RENDERER", "")),
        version=str(info.get("GL_VERSION", "")),
        vendor=str(info.get("GL_VENDOR", "")),
        glsl=str(ctx.version_code),
    )


def prefer_fast_shader_compiles() -> None:
    """Ask llvmpipe to skip LLVM's optimisation passes when it JIT-compiles shaders: the workbench's choice.

    On llvmpipe the first draw of a new shader is dominated by LLVM: skipping its passes cut
    lookdev's first 720p frame from 352 to 209 ms and suit's from 417 to 229 ms (Mesa 22.3.6),
    and a workbench reloads shaders constantly. The price is slower steady frames (1.1-1.6x,
    docs/performance.md), so headless renders, benchmarks and snapshots keep LLVM's optimiser:
    only the window calls this. Mesa reads the variable once, when the driver loads, for the
    whole process, so there is no per-program switch. GPU drivers ignore it; a value the user
    set wins.
    """
    os.environ.setdefault("GALLIVM_PERF", "nopt")


def create_headless_context(require: int = REQUIRED_GL) -> moderngl.Context:
    """An offscreen context with no display: EGL first, then whatever moderngl finds.

    Shaders are JIT-compiled with LLVM's optimiser (see prefer_fast_shader_compiles): `render`,
    `bench` and `snapshot` draw each program many times or at large sizes.
    """
    os.environ.setdefault("EGL_PLATFORM", "surfaceless")
    errors: list[str] = []
    attempts: list[dict[str, Any]] = [{"backend": "egl"}, {}]
    for kwargs in attempts:
        try:
            return moderngl.create_standalone_context(require=require, **kwargs)
        except Exception as exc:  # moderngl/glcontext raise plain Exceptions with driver text
            errors.append(f"{kwargs.get('backend', 'default')}: {exc}")
    raise GLUnavailable(
        f"could not create an OpenGL {require // 100}.{require % 100 // 10} context "
        f"({'; '.join(errors)}). {INSTALL_HINT}"
    )


def wrap_current_context(require: int = REQUIRED_GL) -> moderngl.Context:
    """Adopt the context a window made current (the workbench's glfw window)."""
    return moderngl.create_context(require=require)


def set_seamless_cube(ctx: moderngl.Context, on: bool) -> None:
    """GL_TEXTURE_CUBE_MAP_SEAMLESS is context-global: blurred cubes want it, atlas indirection does not."""
    if on:
        ctx.enable_direct(0x884F)
    else:
        ctx.disable_direct(0x884F)


def finish(ctx: moderngl.Context) -> None:
    """Block until the GL has executed everything submitted (glFinish): the end of a timed frame."""
    ctx.finish()
