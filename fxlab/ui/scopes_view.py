"""Scopes drawn over the viewport: waveform, RGB parade and per-channel histogram of the view.

They are of the picture on screen (what the view transform, channel and range made of the
resource), as a grading monitor's scopes are; the maths is fxlab.app.scopes. A scope is turned
into a small RGBA image once per new picture and drawn as one textured quad, so a 256-column
waveform costs the UI one draw call.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from imgui_bundle import imgui

from fxlab.app.scopes import Histogram, Waveform, channel_histograms, parade, scope_picture, waveform
from fxlab.gl.present import upload_image

SCOPE_COLUMNS = 256
_HIST_COLOURS = {"red": (1.0, 0.35, 0.3, 0.9), "green": (0.35, 1.0, 0.4, 0.9), "blue": (0.4, 0.55, 1.0, 0.9)}


class ScopesView:
    def __init__(self, ctx: Any, drawer: Any) -> None:
        self.ctx = ctx
        self.drawer = drawer
        self.waveform: Waveform | None = None  # the last ones computed (hooks and tests read them)
        self.parade: list[Waveform] | None = None
        self.histograms: dict[str, Histogram] | None = None
        self._key: Any = None
        self._textures: dict[str, Any] = {}

    def update(self, key: Any, picture: np.ndarray, shown: dict[str, bool]) -> None:
        """Recompute the scopes switched on when the picture changed (`key` names it)."""
        if key == self._key and all(self._has(name) for name, on in shown.items() if on):
            return
        self._key = key
        self.waveform = waveform(picture, columns=SCOPE_COLUMNS) if shown.get("waveform") else None
        self.parade = parade(picture, columns=SCOPE_COLUMNS // 2) if shown.get("parade") else None
        self.histograms = channel_histograms(picture) if shown.get("rgb histogram") else None
        self._upload("waveform", None if self.waveform is None else scope_picture([self.waveform]))
        self._upload("parade", None if self.parade is None else scope_picture(self.parade))

    def _has(self, name: str) -> bool:
        return {"waveform": self.waveform, "parade": self.parade, "rgb histogram": self.histograms}[name] is not None

    def _upload(self, name: str, picture: np.ndarray | None) -> None:
        old = self._textures.pop(name, None)
        if old is not None:
            old.release()
        if picture is not None:
            self._textures[name] = upload_image(self.ctx, picture)

    def draw(self, x0: float, y1: float) -> None:
        """The scopes stacked up from the image's bottom-left corner (x0, y1)."""
        dl = imgui.get_window_draw_list()
        bottom = y1 - 24  # above the probe strip
        for name in ("waveform", "parade"):
            tex = self._textures.get(name)
            if tex is None:
                continue
            w, h = 256.0, 96.0
            top = bottom - h
            dl.add_rect_filled((x0 + 4, top - 16), (x0 + 8 + w, bottom + 2), imgui.get_color_u32((0, 0, 0, 0.7)))
            dl.add_image(imgui.ImTextureRef(self.drawer.show(tex)), (x0 + 6, top), (x0 + 6 + w, bottom), (0, 1), (1, 0))
            dl.add_text((x0 + 8, top - 15), imgui.get_color_u32((1, 1, 1, 0.8)), f"{name} 0..1")
            bottom = top - 20
        if self.histograms:
            w, h = 192.0, 64.0
            top = bottom - h
            dl.add_rect_filled((x0 + 4, top - 16), (x0 + 8 + w, bottom + 2), imgui.get_color_u32((0, 0, 0, 0.7)))
            for channel, hist in self.histograms.items():
                peak = max(max(hist.counts), 1)
                step = w / len(hist.counts)
                points: list[imgui.ImVec2Like] = [
                    (x0 + 6 + (i + 0.5) * step, float(bottom - h * np.log1p(n) / np.log1p(peak)))
                    for i, n in enumerate(hist.counts)]
                dl.add_polyline(points, imgui.get_color_u32(_HIST_COLOURS[channel]), 1.5, 0)
            first = next(iter(self.histograms.values()))
            dl.add_text((x0 + 8, top - 15), imgui.get_color_u32((1, 1, 1, 0.8)),
                        f"rgb histogram {first.lo:.3g}..{first.hi:.3g}")

    def release(self) -> None:
        for tex in self._textures.values():
            tex.release()
        self._textures.clear()
