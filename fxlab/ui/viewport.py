"""The viewport: the effect's output (or any resource) fitted into the panel, camera mouse control,
frame time, and the error overlay that says the image is the last good one.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from imgui_bundle import imgui

from fxlab.app.scopes import Histogram, histogram
from fxlab.app.session import Session
from fxlab.gl.present import PreviewSettings, ResourcePreview, value_range
from fxlab.ui.camera_row import CameraRow
from fxlab.ui.compare_view import CompareView
from fxlab.ui.panels import ViewerState
from fxlab.ui.scopes_view import ScopesView
from fxlab.ui.view_controls import ViewControls

ORBIT_DEG_PER_PX = 0.35


@dataclass(frozen=True)
class Probe:
    """The texel under the mouse: resource, texel column and row (GL order: row 0 is the bottom),
    face or slice, and its value (floats for float and depth formats, 0..255 for 8-bit ones)."""

    resource: str
    x: int
    y: int
    layer: int | None
    value: tuple[float, ...]

    def text(self) -> str:
        where = f"{self.resource} [{self.x}, {self.y}]" + ("" if self.layer is None else f" layer {self.layer}")
        shown = ", ".join(f"{v:.4g}" for v in self.value)
        return f"{where} = ({shown})"


def texel_under(rect: tuple[float, float, float, float], mouse: tuple[float, float],
                size: tuple[int, int]) -> tuple[int, int] | None:
    """The texel (column, GL row) of a `size` texture drawn flipped into `rect` under `mouse`, or None."""
    x0, y0, x1, y1 = rect
    mx, my = mouse
    if not (x0 <= mx < x1 and y0 <= my < y1) or x1 <= x0 or y1 <= y0:
        return None
    w, h = size
    col = min(int((mx - x0) / (x1 - x0) * w), w - 1)
    row_from_top = min(int((my - y0) / (y1 - y0) * h), h - 1)
    return col, h - 1 - row_from_top
SIZES = ("320x180", "640x360", "960x540", "1280x720", "1920x1080", "512x512", "1024x1024")


class Viewport:
    def __init__(self, session: Session, drawer: Any, viewer: ViewerState) -> None:
        self.session = session
        self.drawer = drawer
        self.viewer = viewer
        self.preview = ResourcePreview(session.ctx)
        self.image_rect: tuple[float, float, float, float] = (0, 0, 0, 0)
        self.frame_ms = 0.0
        self.screenshot_requested = False
        self._size_text = "x".join(str(x) for x in session.size)
        self.probe: Probe | None = None  # the texel under the mouse, None when it is off the image
        self.show_histogram = False
        self.histogram: Histogram | None = None  # of the image on screen, while shown
        self._probe_data: tuple[tuple[Any, ...], np.ndarray] | None = None  # (what, texels) read once per frame
        self.controls = ViewControls(session)
        self.compare = CompareView(session, drawer)
        self.camera_row = CameraRow(session)
        self.preview_other = ResourcePreview(session.ctx)  # the other slot's picture in a compare view
        self.scopes = ScopesView(session.ctx, drawer)
        self._plain = PreviewSettings()  # an 8-bit output seen one channel at a time
        self.shown: Any = None  # the texture on screen (the output itself or a preview of it)
        self.tag = ""  # shown after the frame time: "optimised ..." while the settled process's frame is on screen

    def draw(self) -> None:
        s = self.session
        self._toolbar()
        avail = imgui.get_content_region_avail()
        origin = imgui.get_cursor_screen_pos()
        texture, (tw, th) = self._texture()
        self.shown = texture
        if texture is None or avail.x < 4 or avail.y < 4:
            imgui.text_disabled("nothing to show yet: the effect has not built (see the log)")
            self._overlay(origin.x, origin.y, max(avail.x, 1))
            return
        both = self.compare.active()
        if both:
            w, h = self.compare.layout((avail.x, avail.y), (tw, th))
        else:
            scale = min(avail.x / tw, avail.y / th)
            w, h = tw * scale, th * scale
        x0 = origin.x + (avail.x - w) / 2
        y0 = origin.y + (avail.y - h) / 2
        imgui.set_cursor_screen_pos((x0, y0))
        if both:
            self.compare.draw(texture, self._other_picture(), x0, y0, w, h)
        else:
            imgui.image(imgui.ImTextureRef(self.drawer.show(texture)), (w, h), (0, 1), (1, 0))
        self.image_rect = (x0, y0, x0 + w, y0 + h)
        imgui.set_cursor_screen_pos((x0, y0))
        imgui.invisible_button("##viewport", (w, h), imgui.ButtonFlags_.mouse_button_left
                               | imgui.ButtonFlags_.mouse_button_right | imgui.ButtonFlags_.mouse_button_middle)
        if not (both and self.compare.drag(x0, w)):
            self._camera()
        if both:
            self.probe = None  # the image holds two looks; the probe reads the one being edited when alone
        else:
            self._probe()
        self._histogram(x0 + w, y0)
        self._scopes(texture, x0, y0 + h)
        dl = imgui.get_window_draw_list()
        info = f"frame {self.frame_ms:.1f} ms   render {s.render_ms:.1f} ms   {s.size[0]}x{s.size[1]}"
        if s.ss > 1:
            info += f" (ss {s.ss}x)"
        if self.viewer.resource:
            info += f"   viewing {self.viewer.resource}"
        if self.tag:
            info += f"   {self.tag}"
        dl.add_rect_filled((x0, y0), (x0 + 9 + 7.2 * len(info), y0 + 20), imgui.get_color_u32((0, 0, 0, 0.55)))
        dl.add_text((x0 + 5, y0 + 3), imgui.get_color_u32((1, 1, 1, 0.95)), info)
        if self.probe is not None:
            text = self.probe.text()
            dl.add_rect_filled((x0, y0 + h - 20), (x0 + 9 + 7.2 * len(text), y0 + h),
                               imgui.get_color_u32((0, 0, 0, 0.55)))
            dl.add_text((x0 + 5, y0 + h - 17), imgui.get_color_u32((1, 1, 1, 0.95)), text)
        self._overlay(x0, y0 + 22, w)

    def _toolbar(self) -> None:
        s = self.session
        self._toolbar_buttons()
        r = s.renderer
        tex = None if r is None else r.textures.get(self.viewer.resource or r.plan.effect.output)
        float_output = tex is not None and self.viewer.resource is None and tex.fmt.is_float and tex.kind == "2d"
        self.controls.draw(float_output, tex is not None and bool(tex.fmt.depth))
        self.compare.controls()
        self.camera_row.draw()

    def _other_picture(self) -> Any:
        """The other slot's output as it is shown: through the same view as the output on screen."""
        tex = self.session.compare.texture
        assert tex is not None
        if tex.fmt.is_float:
            return self.preview_other.render(tex, self.viewer.output_settings)
        if self.controls.channel != "rgb":
            return self.preview_other.render(tex, self._plain)
        return tex

    def _scopes(self, texture: Any, x0: float, y1: float) -> None:
        """Waveform, parade and RGB histogram of the picture on screen, once per new picture."""
        shown = self.controls.scopes
        if not any(shown.values()):
            return
        key = (self.session.rendered_frames, self.session.generation, id(texture), repr(self.viewer.settings),
               repr(self.viewer.output_settings), repr(self._plain), self.viewer.resource)
        self.scopes.update(key, self.picture(texture), shown)
        self.scopes.draw(x0, y1)

    @staticmethod
    def picture(texture: Any) -> np.ndarray:
        """The pixels of the texture on screen, uint8 [h][w][c] in GL order."""
        if hasattr(texture, "fmt"):  # a renderer's 8-bit output, shown as it is
            return np.asarray(texture.read())
        w, h = texture.size
        return np.frombuffer(texture.read(), np.uint8).reshape(h, w, 4)

    def _toolbar_buttons(self) -> None:
        s = self.session
        if imgui.button("Pause" if s.playing else "Play"):
            s.playing = not s.playing
        imgui.same_line()
        imgui.text(f"t={s.time:6.2f}s")
        imgui.same_line()
        if imgui.button("Screenshot"):
            self.screenshot_requested = True
        if imgui.is_item_hovered():
            imgui.set_tooltip("F12: save the output at render resolution to out/screenshots/")
        imgui.same_line()
        _, self.show_histogram = imgui.checkbox("Histogram", self.show_histogram)
        if imgui.is_item_hovered():
            imgui.set_tooltip("luminance of the resource on screen, log counts; float data over its whole range")
        imgui.same_line()
        if imgui.button("Reset camera"):
            from fxlab.scene.camera import OrbitCamera

            s.camera = OrbitCamera.from_spec(s.effect.spec.camera)
        imgui.same_line()
        imgui.set_next_item_width(110)
        if imgui.begin_combo("##size", self._size_text):
            for text in SIZES:
                if imgui.selectable(text, text == self._size_text)[0]:
                    self.set_size_text(text)
            imgui.end_combo()
        if imgui.is_item_hovered():
            imgui.set_tooltip("render resolution (independent of the window)")

    def set_size_text(self, text: str) -> None:
        w, _, h = text.partition("x")
        if self.session.resize((int(w), int(h))):
            self._size_text = text

    def _texture(self) -> tuple[Any | None, tuple[int, int]]:
        r = self.session.renderer
        if r is None:
            return None, (1, 1)
        name = self.viewer.resource
        if name is None or name not in r.textures:
            self.viewer.resource = None
            out = r.textures[r.plan.effect.output]
            channel = self.controls.channel
            if out.kind == "2d" and not out.fmt.depth and not out.fmt.is_float:
                if channel == "rgb":
                    return out, (out.width, out.height)
                self._plain.channel = channel
                return self.preview.render(out, self._plain), self.preview.size_for(out, self._plain)
            name = r.plan.effect.output
            if out.fmt.is_float and out.kind == "2d":  # HDR output: a picture, through the session's view
                st = self.viewer.output_settings
                view = self.session.view
                st.exposure, st.tonemap, st.false_colour, st.channel = (view.exposure, view.tonemap,
                                                                        view.false_colour, channel)
                return self.preview.render(out, st), self.preview.size_for(out, st)
        tex = r.textures[name]
        st = self.viewer.settings
        planes = self.controls.depth_planes() if tex.fmt.depth else None
        if (st.channel, st.linear_depth) != (self.controls.channel, planes):
            st.channel, st.linear_depth = self.controls.channel, planes
            self.viewer._range_frame = -1  # another channel or depth mapping: its own auto range
        if self.viewer.auto_range and self.viewer._range_frame != self.session.rendered_frames:
            if tex.fmt.is_float or tex.fmt.depth:
                st.lo, st.hi = value_range(tex, st)
            else:
                st.lo, st.hi = 0.0, 1.0
            self.viewer._range_frame = self.session.rendered_frames
        return self.preview.render(tex, st), self.preview.size_for(tex, st)

    def _texels(self, name: str, tex: Any) -> np.ndarray:
        """The texels of the face or slice on screen, read back once per render (probe and histogram)."""
        st = self.viewer.settings
        layer = st.face if tex.faces == 6 else (st.slice if tex.layers > 1 else None)
        what = (name, layer, self.session.rendered_frames, self.session.generation)
        if self._probe_data is None or self._probe_data[0] != what:
            data = tex.read(st.face if tex.faces == 6 else None)
            if data.ndim == 4:
                data = data[min(st.slice, data.shape[0] - 1)]
            self._probe_data = (what, data)
        return self._probe_data[1]

    def _histogram(self, x1: float, y0: float) -> None:
        """Luminance histogram of what is on screen, drawn in the image's top right corner."""
        r = self.session.renderer
        self.histogram = None
        if not self.show_histogram or r is None:
            return
        name = self.viewer.resource or r.plan.effect.output
        tex = r.textures.get(name)
        if tex is None:
            return
        h = histogram(self._texels(name, tex), bins=64)
        self.histogram = h
        dl = imgui.get_window_draw_list()
        w, hh = 192.0, 72.0
        left, top = x1 - w - 6, y0 + 26
        dl.add_rect_filled((left, top), (left + w, top + hh + 16), imgui.get_color_u32((0, 0, 0, 0.6)))
        peak = max(max(h.counts), 1)
        bar = w / len(h.counts)
        for i, n in enumerate(h.counts):
            if n:
                height = hh * (0.15 + 0.85 * np.log1p(n) / np.log1p(peak))
                dl.add_rect_filled((left + i * bar, top + hh - height), (left + (i + 1) * bar, top + hh),
                                   imgui.get_color_u32((0.85, 0.85, 0.85, 0.9)))
        dl.add_text((left + 3, top + hh + 1), imgui.get_color_u32((1, 1, 1, 0.8)), f"{h.lo:.3g} .. {h.hi:.3g}")

    def _probe(self) -> None:
        """Read the value under the mouse from the resource on screen (texels read once per render)."""
        r = self.session.renderer
        self.probe = None
        if r is None or not imgui.is_item_hovered():
            return
        name = self.viewer.resource or r.plan.effect.output
        tex = r.textures.get(name)
        if tex is None:
            return
        mouse = imgui.get_mouse_pos()
        texel = texel_under(self.image_rect, (mouse.x, mouse.y), (tex.width, tex.height))
        if texel is None:
            return
        st = self.viewer.settings
        layer = st.face if tex.faces == 6 else (st.slice if tex.layers > 1 else None)
        data = self._texels(name, tex)
        x, y = texel
        value = tuple(float(v) for v in data[y, x])
        self.probe = Probe(name, x, y, layer, value)

    def _camera(self) -> None:
        io = imgui.get_io()
        cam = self.session.camera
        dx, dy = io.mouse_delta.x, io.mouse_delta.y
        if imgui.is_item_active() and (dx or dy):
            if imgui.is_mouse_down(imgui.MouseButton_.left):
                cam.orbit(-dx * ORBIT_DEG_PER_PX, dy * ORBIT_DEG_PER_PX)
            elif imgui.is_mouse_down(imgui.MouseButton_.right) or imgui.is_mouse_down(imgui.MouseButton_.middle):
                k = cam.distance * 0.0025
                cam.pan(-dx * k, dy * k)
        if imgui.is_item_hovered() and io.mouse_wheel:
            cam.zoom(0.9 ** io.mouse_wheel)

    def _overlay(self, x0: float, y0: float, w: float) -> None:
        errors = self.session.errors
        if not errors:
            return
        lines = [str(e) for e in errors[:8]]
        if len(errors) > 8:
            lines.append(f"... and {len(errors) - 8} more (see the log)")
        good = self.session.renderer is not None
        lines.append("showing the last good image" if good else "no image: the effect has never built")
        dl = imgui.get_window_draw_list()
        height = 8 + 17 * len(lines)
        dl.add_rect_filled((x0, y0), (x0 + w, y0 + height), imgui.get_color_u32((0.35, 0.02, 0.02, 0.82)))
        for i, line in enumerate(lines):
            colour = (1.0, 0.85, 0.8, 1.0) if i < len(lines) - 1 else (1.0, 1.0, 1.0, 0.7)
            dl.add_text((x0 + 6, y0 + 4 + 17 * i), imgui.get_color_u32(colour), line)

    def release(self) -> None:
        self.scopes.release()
        self.preview_other.release()
        self.preview.release()
