"""Framebuffers over fxlab textures, including single cube faces, array layers and layered targets."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import moderngl

from fxlab.gl import rawgl
from fxlab.gl.context import GLError
from fxlab.gl.textures import GpuTexture

# (texture, face or layer; None = the whole texture: a 2d texture, or layered for cube/array)
Attachment = tuple[GpuTexture, int | None]


@dataclass(eq=False)
class RenderTarget:
    """A framebuffer plus the size its viewport defaults to."""

    fbo: Any  # moderngl.Framebuffer
    size: tuple[int, int]
    raw_id: int | None = None  # set when fxlab built the FBO itself
    colors: int = 1  # number of colour attachments (write masks are per attachment)
    has_depth: bool = False
    # The write masks and viewport as last set, kept here because only fxlab sets them on its
    # framebuffers: asking moderngl costs a Python call each, and a small pass asks several times.
    color_mask: Any = None
    depth_mask: bool = True
    viewport: tuple[int, int, int, int] = (0, 0, 0, 0)

    def __post_init__(self) -> None:
        self.color_mask = tuple(self.fbo.color_mask)
        self.depth_mask = bool(self.fbo.depth_mask)
        self.viewport = tuple(self.fbo.viewport)

    def set_masks(self, color: Any, depth: bool) -> None:
        """Write masks for the next use() (moderngl sends them to GL when the framebuffer is bound)."""
        if self.colors > 0:
            self.fbo.color_mask = color
            self.color_mask = color
        self.fbo.depth_mask = depth
        self.depth_mask = depth

    def use(self, viewport: tuple[int, int, int, int] | None = None) -> None:
        """Bind the framebuffer with `viewport` (default: all of it); use() applies the stored viewport."""
        wanted = viewport or (0, 0, self.size[0], self.size[1])
        if self.viewport != wanted:
            self.fbo.viewport = self.viewport = wanted
        self.fbo.use()

    def release(self) -> None:
        # moderngl re-binds "the bound framebuffer" after creating the next one; were that the
        # name deleted here, core GL would raise GL_INVALID_OPERATION. Park on a framebuffer
        # that lives as long as the context first.
        park(self.fbo.ctx)
        if self.raw_id is not None:
            rawgl.delete_framebuffer(self.raw_id)
        else:
            self.fbo.release()


_PARKING: dict[int, Any] = {}  # id(context) -> a 1x1 framebuffer bound while targets are released


def park(ctx: moderngl.Context) -> None:
    """Bind a framebuffer fxlab never deletes (headless contexts have no default one to fall back to)."""
    fbo = _PARKING.get(id(ctx))
    if fbo is None:
        fbo = _PARKING[id(ctx)] = ctx.framebuffer(color_attachments=[ctx.renderbuffer((1, 1))])
    fbo.use()


def create_target(ctx: moderngl.Context, colors: list[Attachment], depth: Attachment | None) -> RenderTarget:
    """A framebuffer writing the given attachments (all must share one size); GLError if GL refuses it."""
    all_att = colors + ([depth] if depth else [])
    if not all_att:
        raise GLError("a render target needs at least one attachment")
    size = (all_att[0][0].width, all_att[0][0].height)
    if any((t.width, t.height) != size for t, _ in all_att):
        listing = ", ".join(f"{t.label or t.kind} {t.width}x{t.height}" for t, _ in all_att)
        raise GLError(f"attachments of different sizes: {listing}")
    simple = all(t.attach_kind == "2d" for t, _ in all_att)
    if simple:
        try:
            fbo = ctx.framebuffer(color_attachments=[t.handle for t, _ in colors],
                                  depth_attachment=depth[0].handle if depth else None)  # fmt: skip
        except moderngl.Error as exc:
            raise GLError(f"framebuffer refused: {exc}") from None
        return RenderTarget(fbo, size, None, len(colors), depth is not None)
    try:
        raw = rawgl.make_framebuffer(
            [(t.glo, t.attach_kind, index) for t, index in colors],
            (depth[0].glo, depth[0].attach_kind, depth[1]) if depth else None,
        )
    except RuntimeError as exc:
        raise GLError(str(exc)) from None
    fbo = ctx.detect_framebuffer(raw)
    _ = ctx.error  # detect_framebuffer leaves a harmless GL_INVALID_OPERATION from its queries
    return RenderTarget(fbo, size, raw, len(colors), depth is not None)


def _widen_masks(target: RenderTarget, depth: bool) -> tuple[Any, bool] | None:
    """Bind `target` with full colour (and, with `depth`, depth) write masks; the masks to restore, if changed.

    Masks are touched only when a pass left them narrowed: every mask change makes Mesa
    revalidate its state on the next clear, which cost more than the clear itself.
    """
    target.fbo.use()
    full = _FULL if target.colors == 1 else tuple(_FULL for _ in range(target.colors))
    masks = (target.color_mask, target.depth_mask)
    if not ((target.colors > 0 and masks[0] != full) or (depth and not masks[1])):
        return None
    target.set_masks(full, True)
    return masks


def _restore_masks(target: RenderTarget, masks: tuple[Any, bool] | None) -> None:
    if masks is not None:
        target.set_masks(masks[0], masks[1])


class Clear:
    """A clear of chosen attachments, prepared once and made by calling it (see `clear_attachments`).

    Which GL call clears what is decided here: a pass clears the same way every frame, and a
    replayed frame (fxlab.runtime.replay) only calls it.
    """

    def __init__(self, target: RenderTarget, colors: dict[int, tuple[float, float, float, float]],
                 depth: float | None, viewport: tuple[int, int, int, int] | None = None) -> None:  # fmt: skip
        self.target = target
        self.colors = dict(colors)
        self.depth = depth
        self.viewport = viewport
        values = set(colors.values())
        self.whole = len(colors) == target.colors and len(values) <= 1 and (depth is None or target.has_depth)
        self.rgba = next(iter(values)) if values else None

    def __call__(self) -> None:
        target, depth, viewport = self.target, self.depth, self.viewport
        masks = _widen_masks(target, depth is not None)
        if viewport is not None:
            target.fbo.scissor = viewport
        try:
            if self.whole:
                rawgl.clear_all(self.rgba, depth)  # one glClear does it all
            else:
                for index, rgba in self.colors.items():
                    rawgl.clear_color_attachment(index, rgba)
                if depth is not None:
                    rawgl.clear_depth_attachment(depth)
        finally:
            if viewport is not None:
                target.fbo.scissor = None
            if masks is not None:
                _restore_masks(target, masks)


def clear_attachments(
    target: RenderTarget,
    colors: dict[int, tuple[float, float, float, float]],
    depth: float | None,
    viewport: tuple[int, int, int, int] | None = None,
) -> None:
    """Clear chosen attachments only, inside the viewport, whatever the pass's write masks are."""
    Clear(target, colors, depth, viewport)()


def copy_target(src: RenderTarget, dst: RenderTarget) -> None:
    """Copy the single attachment of `src` (colour, or depth when it has no colour) into `dst`'s."""
    depth = src.colors == 0
    masks = _widen_masks(dst, depth)
    try:
        rawgl.blit(_fbo_id(src), _fbo_id(dst), src.size[0], src.size[1], depth)
    finally:
        _restore_masks(dst, masks)
        dst.fbo.use()  # binds it the way moderngl believes it is bound


def _fbo_id(target: RenderTarget) -> int:
    return target.raw_id if target.raw_id is not None else int(target.fbo.glo)


_FULL = (True, True, True, True)
