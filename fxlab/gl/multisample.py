"""MSAA render targets: multisample renderbuffers, and their resolve into ordinary textures.

A resource with `samples` is drawn into a renderbuffer holding several samples per pixel;
shaders never sample it. After each pass that draws it, its colour is resolved (a blit averages
the samples) into the resource's texture, and its depth is copied into a single-sample depth
texture, so later passes read depth from a non-MSAA copy, as the talk asks.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import moderngl

from fxlab.gl import rawgl
from fxlab.gl.context import GLError
from fxlab.gl.formats import Format, get_format
from fxlab.gl.targets import RenderTarget, copy_target


@dataclass(eq=False)
class MultisampleBuffer:
    """One multisample renderbuffer (colour or depth) of a resource."""

    handle: Any  # moderngl.Renderbuffer
    fmt: Format
    samples: int
    size: tuple[int, int]
    label: str = ""

    def release(self) -> None:
        self.handle.release()


def max_samples(ctx: moderngl.Context) -> int:
    """GL_MAX_SAMPLES: the most samples a renderbuffer of this context may have."""
    return int(ctx.max_samples)


def create_multisample(ctx: moderngl.Context, format_name: str, size: tuple[int, int], samples: int,
                       label: str = "") -> MultisampleBuffer:  # fmt: skip
    """A renderbuffer of `samples` per pixel; GLError when GL cannot make it."""
    fmt = get_format(format_name)
    limit = max_samples(ctx)
    if samples > limit:
        raise GLError(f"samples: {samples} is more than this GL allows (GL_MAX_SAMPLES = {limit})")
    if fmt.depth and fmt.gl_internal:
        raise GLError(f"a multisample depth target must be depth24, not {fmt.name}")
    try:
        if fmt.depth:
            handle = ctx.depth_renderbuffer(size, samples=samples)
        else:
            handle = ctx.renderbuffer(size, fmt.components, samples=samples, dtype=fmt.dtype)
    except moderngl.Error as exc:
        raise GLError(f"multisample renderbuffer refused: {exc}") from None
    return MultisampleBuffer(handle, fmt, samples, (int(size[0]), int(size[1])), label)


def multisample_target(ctx: moderngl.Context, colors: list[MultisampleBuffer],
                       depth: MultisampleBuffer | None) -> RenderTarget:  # fmt: skip
    """A framebuffer over multisample renderbuffers (one size and one sample count)."""
    every = colors + ([depth] if depth is not None else [])
    if not every:
        raise GLError("a render target needs at least one attachment")
    if len({b.size for b in every}) > 1 or len({b.samples for b in every}) > 1:
        listing = ", ".join(f"{b.label} {b.size[0]}x{b.size[1]} x{b.samples}" for b in every)
        raise GLError(f"multisample attachments differ in size or samples: {listing}")
    try:
        fbo = ctx.framebuffer(color_attachments=[b.handle for b in colors],
                              depth_attachment=depth.handle if depth is not None else None)  # fmt: skip
    except moderngl.Error as exc:
        raise GLError(f"multisample framebuffer refused: {exc}") from None
    return RenderTarget(fbo, every[0].size, None, len(colors), depth is not None)


def resolve(src: RenderTarget, dst: RenderTarget) -> None:
    """Average the samples of `src`'s one attachment (colour, or depth) into `dst`'s single-sample one."""
    copy_target(src, dst)


def set_alpha_to_coverage(ctx: moderngl.Context, on: bool) -> None:
    """GL_SAMPLE_ALPHA_TO_COVERAGE (moderngl has no flag for it); set only when it changes."""
    key = id(ctx)
    if ALPHA_TO_COVERAGE.get(key, False) != on:
        rawgl.set_capability(rawgl.GL_SAMPLE_ALPHA_TO_COVERAGE, on)
        ALPHA_TO_COVERAGE[key] = on


ALPHA_TO_COVERAGE: dict[int, bool] = {}  # id(context) -> whether it is on (read by TargetState, too)
