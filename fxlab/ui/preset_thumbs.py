"""Preset thumbnails in the presets list: one small texture per content hash (fxlab.app.thumbnails)."""

from __future__ import annotations

from typing import Any

from imgui_bundle import imgui

from fxlab.app.session import Session
from fxlab.gl.present import upload_image

THUMB_SIZE = (48.0, 27.0)


class PresetThumbs:
    def __init__(self, session: Session, drawer: Any) -> None:
        self.session = session
        self.drawer = drawer
        self._textures: dict[str, Any] = {}  # content hash -> texture
        self.shown: dict[str, str] = {}  # preset -> content hash of the thumbnail drawn (hooks)
        self.rects: dict[str, tuple[float, float, float, float]] = {}

    def draw(self, name: str) -> None:
        """The preset's thumbnail (a grey box until it is rendered), then the cursor on the same line."""
        got = self.session.preset_thumbnail(name)
        w, h = THUMB_SIZE
        if got is None:
            pos = imgui.get_cursor_screen_pos()
            imgui.get_window_draw_list().add_rect_filled(pos, (pos.x + w, pos.y + h),
                                                         imgui.get_color_u32((0.3, 0.3, 0.32, 1.0)))
            imgui.dummy((w, h))
            self.shown.pop(name, None)
        else:
            key, image = got
            tex = self._textures.get(key)
            if tex is None:
                tex = self._textures[key] = upload_image(self.session.ctx, image)
            ih, iw = image.shape[:2]
            scale = min(w / max(iw, 1), h / max(ih, 1))  # fitted into the row, aspect kept
            pos = imgui.get_cursor_screen_pos()
            imgui.dummy((w, h))
            x0, y0 = pos.x + (w - iw * scale) / 2, pos.y + (h - ih * scale) / 2
            imgui.get_window_draw_list().add_image(imgui.ImTextureRef(self.drawer.show(tex)), (x0, y0),
                                                   (x0 + iw * scale, y0 + ih * scale), (0, 1), (1, 0))
            self.shown[name] = key
        lo, hi = imgui.get_item_rect_min(), imgui.get_item_rect_max()
        self.rects[name] = (lo.x, lo.y, hi.x, hi.y)
        imgui.same_line()

    def release(self) -> None:
        for tex in self._textures.values():
            tex.release()
        self._textures.clear()
