"""Colour widgets: a picker labelled with the colour's space, and the HDR picker of `@hdr` colours.

Every colour is shown with what it is: the linear values the shader gets and the 8-bit sRGB
code a paint program would show for them, so nobody types an sRGB code into a linear slot by
mistake. An `@hdr` colour is edited as a picker for the colour (0..1) and an intensity slider;
the stored value is their product (fxlab.params.colour). The intensity the designer set is
kept per parameter while the value is theirs, so the split does not jump during a drag.
"""

from __future__ import annotations

from imgui_bundle import imgui

from fxlab.params.colour import hdr_join, hdr_split, srgb_hex
from fxlab.params.spec import ParamSpec, Value


class ColourWidgets:
    def __init__(self) -> None:
        self._intensity: dict[str, tuple[tuple[float, ...], float]] = {}  # key -> (value it made, intensity)
        self.rects: dict[str, tuple[float, float, float, float]] = {}  # "NAME:intensity" (hooks)
        self.widget_rect: tuple[float, float, float, float] | None = None  # the picker of the last call

    def draw(self, p: ParamSpec, label: str, value: tuple[Value, ...], key: str) -> tuple[Value | None, bool]:
        """Draw one colour; returns (new value or None, whether it is a continuous gesture)."""
        floats = tuple(float(x) for x in value if isinstance(x, int | float))
        width = imgui.calc_item_width()
        fn = imgui.color_edit3 if len(floats) == 3 else imgui.color_edit4
        if p.hdr is None:
            changed, col = fn(label, list(floats), imgui.ColorEditFlags_.float)
            self._remember_rect()
            self._space_line(floats, None)
            return (tuple(float(c) for c in col) if changed else None), True
        colour, intensity = self._split(key, floats)
        changed, col = fn(label, list(colour), imgui.ColorEditFlags_.float | imgui.ColorEditFlags_.hdr)
        self._remember_rect()
        new: tuple[float, ...] | None = None
        if changed:
            colour = tuple(float(c) for c in col)
            new = hdr_join(colour, intensity)
        imgui.set_next_item_width(width)
        moved, level = imgui.slider_float(f"intensity##{key}", intensity, 0.0, float(p.hdr), "%.3f",
                                          imgui.SliderFlags_.logarithmic)
        lo, hi = imgui.get_item_rect_min(), imgui.get_item_rect_max()
        self.rects[f"{key}:intensity"] = (lo.x, lo.y, hi.x, hi.y)
        if imgui.is_item_hovered():
            imgui.set_tooltip(f"HDR intensity 0..{p.hdr:g}: the value is the linear colour times this")
        if moved:
            intensity = max(float(level), 0.0)
            new = hdr_join(colour, intensity)
        if new is not None:
            self._intensity[key] = (new, intensity)
        self._space_line(colour, intensity)
        return new, True

    def _split(self, key: str, value: tuple[float, ...]) -> tuple[tuple[float, ...], float]:
        kept = self._intensity.get(key)
        if kept is not None and kept[0] == value and kept[1] > 0:  # the value this widget made
            intensity = kept[1]
            return tuple(v / intensity for v in value[:3]) + value[3:], intensity
        return hdr_split(value)

    def _remember_rect(self) -> None:
        lo, hi = imgui.get_item_rect_min(), imgui.get_item_rect_max()
        self.widget_rect = (lo.x, lo.y, lo.x + imgui.calc_item_width(), hi.y)

    def _space_line(self, colour: tuple[float, ...], intensity: float | None) -> None:
        linear = " ".join(f"{c:.3g}" for c in colour[:3])
        text = f"linear {linear}  sRGB {srgb_hex(colour)}" + ("" if intensity is None else f"  x {intensity:.3g}")
        imgui.text_disabled(text)  # the parameter's tooltip (hovering this line) says where it is declared
