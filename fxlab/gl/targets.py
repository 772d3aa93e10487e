"""Framebuffers over fxlab textures, including single cube faces and array layers."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import moderngl

from fxlab.gl import rawgl
from fxlab.gl.textures import GpuTexture

# (texture, face or layer; None = whole texture / layered)
Attachment = tuple[GpuTexture, int | None]


@dataclass(eq=False)
class RenderTarget:
    """A framebuffer plus the size its viewport defaults to."""

    fbo: Any  # moderngl.Framebuffer
    size: tuple[int, int]
    raw_id: int | None = None  # set when fxlab built the FBO itself

    def use(self, viewport: tuple[int, int, int, int] | None = None) -> None:
        self.fbo.use()
        self.fbo.viewport = viewport or (0, 0, self.size[0], self.size[1])

    def release(self) -> None:
        if self.raw_id is not None:
            rawgl.delete_framebuffer(self.raw_id)
        else:
            self.fbo.release()


def create_target(ctx: moderngl.Context, colors: list[Attachment], depth: Attachment | None) -> RenderTarget:
    """A framebuffer writing the given attachments (all must share one size)."""
    all_att = colors + ([depth] if depth else [])
    if not all_att:
        raise ValueError("a render target needs at least one attachment")
    size = (all_att[0][0].width, all_att[0][0].height)
    simple = all(t.attach_kind == "2d" for t, _ in all_att)
    if simple:
        fbo = ctx.framebuffer(
            color_attachments=[t.handle for t, _ in colors],
            depth_attachment=depth[0].handle if depth else None,
        )
        return RenderTarget(fbo, size)
    raw = rawgl.make_framebuffer(
        [(t.glo, t.attach_kind, index) for t, index in colors],
        (depth[0].glo, depth[0].attach_kind, depth[1]) if depth else None,
    )
    fbo = ctx.detect_framebuffer(raw)
    _ = ctx.error  # detect_framebuffer leaves a harmless GL_INVALID_OPERATION from its queries
    return RenderTarget(fbo, size, raw)


def clear_attachments(
    target: RenderTarget,
    colors: dict[int, tuple[float, float, float, float]],
    depth: float | None,
    viewport: tuple[int, int, int, int] | None = None,
) -> None:
    """Clear chosen attachments only, inside the viewport, whatever the pass's write masks are."""
    fbo = target.fbo
    fbo.use()
    masks = (fbo.color_mask, fbo.depth_mask)
    fbo.color_mask = (True, True, True, True)
    fbo.depth_mask = True
    fbo.scissor = viewport
    try:
        for index, rgba in colors.items():
            rawgl.clear_color_attachment(index, rgba)
        if depth is not None:
            rawgl.clear_depth_attachment(depth)
    finally:
        fbo.scissor = None
        fbo.color_mask, fbo.depth_mask = masks
