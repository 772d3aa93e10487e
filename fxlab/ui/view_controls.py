"""The viewport's view row: channel buttons, the HDR view transform, linear depth, scope switches.

What is drawn here only chooses *how* the image is looked at; none of it changes a parameter,
so none of it is an undo step. The HDR settings live on the session (`Session.view`), because
screenshots go through the same transform as the window.
"""

from __future__ import annotations

from imgui_bundle import imgui

from fxlab.app.session import Session
from fxlab.gl.present import CHANNELS
from fxlab.viewtransform import TONEMAPS

CHANNEL_BUTTONS = (("RGB", "rgb"), ("R", "red"), ("G", "green"), ("B", "blue"), ("A", "alpha"), ("L", "luminance"))
SCOPES = ("waveform", "parade", "rgb histogram")


class ViewControls:
    def __init__(self, session: Session) -> None:
        self.session = session
        self.channel = "rgb"
        self.linear_depth = True  # depth resources shown as eye distance between the camera planes
        self.scopes: dict[str, bool] = dict.fromkeys(SCOPES, False)
        self.rects: dict[str, tuple[float, float, float, float]] = {}  # "channel:R", "tonemap:aces", ... (hooks)

    def _rect(self, key: str) -> None:
        lo, hi = imgui.get_item_rect_min(), imgui.get_item_rect_max()
        self.rects[key] = (lo.x, lo.y, hi.x, hi.y)

    def draw(self, float_output: bool, depth: bool) -> None:
        """Channels and scopes; below them the HDR transform (float output on screen) or linear depth."""
        self.rects.clear()
        for text, channel in CHANNEL_BUTTONS:
            if imgui.radio_button(f"{text}##ch", self.channel == channel):
                self.channel = channel
            self._rect(f"channel:{text}")
            if imgui.is_item_hovered():
                imgui.set_tooltip(f"show {channel} {'(colour)' if channel == 'rgb' else 'as grey'}")
            imgui.same_line()
        assert self.channel in CHANNELS
        imgui.text("|")
        for name in SCOPES:
            imgui.same_line()
            _, self.scopes[name] = imgui.checkbox(name, self.scopes[name])
            self._rect(f"scope:{name}")
        view = self.session.view
        if float_output:  # a second row: the view transform of the HDR output
            for name in TONEMAPS:
                if imgui.radio_button(f"{name}##tm", view.tonemap == name):
                    view.tonemap = name
                self._rect(f"tonemap:{name}")
                imgui.same_line()
            imgui.set_next_item_width(90)
            _, view.exposure = imgui.slider_float("EV##view", view.exposure, -10.0, 10.0, "%.1f")
            self._rect("exposure")
            if imgui.is_item_hovered():
                imgui.set_tooltip("exposure in stops: linear values x 2^EV before the tone map, then sRGB\n"
                                  "(screenshots of the output go through the same view transform)")
            imgui.same_line()
            _, view.false_colour = imgui.checkbox("false colour", view.false_colour)
            self._rect("false_colour")
            if imgui.is_item_hovered():
                imgui.set_tooltip("red: a channel clips after the tone map; blue: crushed to black; grey elsewhere")
            imgui.same_line()
            if imgui.button("Save EXR"):
                self.session.screenshot(self.session.screenshot_path(".exr"))
            self._rect("save_exr")
            if imgui.is_item_hovered():
                imgui.set_tooltip("the linear output, unmapped, as a 32-bit float OpenEXR in out/screenshots/")
        elif depth:
            _, self.linear_depth = imgui.checkbox("linear depth", self.linear_depth)
            self._rect("linear_depth")
            if imgui.is_item_hovered():
                imgui.set_tooltip("depth as eye distance between the camera's near and far planes;\n"
                                  "the clear value (nothing drawn) is left out of the auto range")

    def depth_planes(self) -> tuple[float, float, bool] | None:
        """(near, far, perspective) of the effect camera when depth is to be linearised, else None."""
        if not self.linear_depth:
            return None
        cam = self.session.camera
        return (cam.near, cam.far, cam.type == "perspective")
