"""The parameters panel: one widget per parameter, built from its ParamSpec.

Widgets follow the spec's `widget` (slider, drag, colour, checkbox, combo, texture, vector,
matrix), its range, step and log scale; groups are collapsible headers with a reset; an
inactive (optimised-out) parameter is drawn greyed with the reason in its tooltip. Every
edit goes through `edit()` into the ParamModel: a drag is one undo step because the model
merges edits until the widget is released.
"""

from __future__ import annotations

import math
from typing import Any

from imgui_bundle import imgui

from fxlab.app.session import Session
from fxlab.gl.present import upload_image
from fxlab.params.direction import normalise
from fxlab.params.spec import ParamSpec, Value, Widget
from fxlab.ui.colour_widget import ColourWidgets
from fxlab.ui.direction_widget import DirectionGizmos
from fxlab.ui.files import FilePicker

_EDGE = 1e-6


class ParamsPanel:
    def __init__(self, session: Session, drawer: Any) -> None:
        self.session = session
        self.drawer = drawer
        self.filter = ""
        self.rects: dict[str, tuple[float, float, float, float]] = {}  # name -> visible widget rect (hooks)
        self.drawn: dict[str, str] = {}  # name -> group of every widget built in the last frame
        self.picker = FilePicker()
        self._thumbs: dict[str, Any] = {}
        self._widget_rect: tuple[float, float, float, float] | None = None
        self.colours = ColourWidgets()
        self.gizmos = DirectionGizmos()

    # -- entry points -----------------------------------------------------------------------

    def edit(self, name: str, value: Value, gesture: bool = False) -> bool:
        """The one way values change from the UI (widgets and the test hook alike)."""
        return self.session.model.set(name, value, gesture=gesture)

    def draw(self) -> None:
        model = self.session.model
        imgui.set_next_item_width(-1)
        _, self.filter = imgui.input_text_with_hint("##filter", "filter parameters", self.filter)
        lo, hi = imgui.get_item_rect_min(), imgui.get_item_rect_max()
        filter_rect = (lo.x, lo.y, hi.x, hi.y)
        if imgui.button("Undo") and model.can_undo:
            model.undo()
        imgui.same_line()
        if imgui.button("Redo") and model.can_redo:
            model.redo()
        imgui.same_line()
        if imgui.button("Reset all"):
            model.reset_all()
        needle = self.filter.strip().lower()
        imgui.begin_child("##params", (0, 0))
        self.rects.clear()
        self.drawn.clear()
        self.rects["__filter__"] = filter_rect
        for group, params in model.groups(leave_out=self.session.graph_bound()).items():
            shown = [p for p in params if not needle or needle in p.name.lower()
                     or needle in p.display_label.lower() or needle in group.lower()]
            if not shown:
                continue
            if not imgui.collapsing_header(f"{group}##group", imgui.TreeNodeFlags_.default_open):
                continue
            imgui.push_id(f"group:{group}")
            for p in shown:
                self._param(p)
                self.drawn[p.name] = group
            if imgui.small_button(f"Reset {group}"):
                model.reset_group(group)
            imgui.pop_id()
            imgui.spacing()
        imgui.end_child()
        self.picker.draw()
        picked = self.picker.take()
        if picked is not None:
            self.edit(picked[0], picked[1])

    # -- one parameter ----------------------------------------------------------------------

    def _param(self, p: ParamSpec) -> None:
        model = self.session.model
        value = model.get(p.name)
        imgui.push_id(p.name)
        if not p.active:
            imgui.push_style_var(imgui.StyleVar_.alpha, 0.45)
        item_w = max(imgui.get_content_region_avail().x * 0.58, 80)
        imgui.set_next_item_width(item_w)
        label = p.display_label
        if p.array_size:
            new, gesture = self._array(p, label, value)
        else:
            new, gesture = self._element(p, label, value, p.name)
        if new is not None:
            self.edit(p.name, new, gesture)
        if imgui.is_item_deactivated():
            model.end_gesture()
        if imgui.is_item_visible():  # scrolled-out widgets cannot be aimed at
            lo, hi = imgui.get_item_rect_min(), imgui.get_item_rect_max()
            self.rects[p.name] = self._widget_rect or (lo.x, lo.y, min(hi.x, lo.x + item_w), hi.y)  # no label
        self._widget_rect = None
        if imgui.is_item_hovered(imgui.HoveredFlags_.allow_when_disabled):
            imgui.set_tooltip(_tooltip(p, value))
        if value != p.default:
            imgui.same_line()
            if imgui.small_button("reset"):
                model.reset(p.name)
            if imgui.is_item_hovered():
                imgui.set_tooltip(f"back to the default {_fmt(p.default)}")
        if not p.active:
            imgui.pop_style_var()
        imgui.pop_id()

    def _array(self, p: ParamSpec, label: str, value: Value) -> tuple[Value | None, bool]:
        items = list(value) if isinstance(value, tuple) else []
        changed, gesture = False, False
        imgui.text(label)
        for i, item in enumerate(items):
            imgui.set_next_item_width(max(imgui.get_content_region_avail().x * 0.58, 80))
            new, g = self._element(p, f"[{i}]", item, f"{p.name}[{i}]")
            if new is not None:
                items[i], changed, gesture = new, True, g
        return (tuple(items) if changed else None), gesture

    def _element(self, p: ParamSpec, label: str, value: Value, key: str) -> tuple[Value | None, bool]:
        """Draw one widget; returns (new value or None, whether it is a continuous gesture)."""
        t = p.glsl
        w = p.widget
        if w == Widget.BUTTON:  # momentary: true for the next frame (fxlab.app.params_model.trigger)
            if imgui.button(label):
                self.session.model.trigger(p.name)
            return None, False
        if w == Widget.CHECKBOX or (t.base == "bool" and t.components == 1):
            changed, on = imgui.checkbox(label, bool(value))
            return (on if changed else None), False
        if w == Widget.COMBO and p.choices:
            idx = int(value) if isinstance(value, int | float) else 0
            changed, chosen = imgui.combo(label, idx, list(p.choices))
            return (int(chosen) if changed else None), False
        if w == Widget.COLOR and isinstance(value, tuple):
            out = self.colours.draw(p, label, value, key)
            self._widget_rect = self.colours.widget_rect
            return out
        if w == Widget.TEXTURE or t.is_sampler:
            return self._texture(p, label, value, key), False
        if t.is_matrix and isinstance(value, tuple):
            return self._matrix(p, label, value), True
        if p.direction and isinstance(value, tuple):  # the sliders (kept unit length) and the gizmo
            edited = self._vector(p, label, value)
            lo, hi = imgui.get_item_rect_min(), imgui.get_item_rect_max()
            self._widget_rect = (lo.x, lo.y, hi.x, hi.y)
            if edited is not None and isinstance(edited, tuple):
                edited = normalise([float(c) for c in edited if isinstance(c, int | float)])
            turned = self.gizmos.draw(key, tuple(float(c) for c in value if isinstance(c, int | float)))
            return (turned if turned is not None else edited), True
        if t.components > 1 and isinstance(value, tuple):
            return self._vector(p, label, value), True
        return self._scalar(p, label, value), True

    def _scalar(self, p: ParamSpec, label: str, value: Value) -> Value | None:
        is_int = p.glsl.base in ("int", "uint")
        has_range = _slider(p)
        flags = imgui.SliderFlags_.logarithmic if p.log else 0
        if is_int:
            iv = int(value) if isinstance(value, int | float) else 0
            if has_range:
                changed, ni = imgui.slider_int(label, iv, int(p.minimum or 0), int(p.maximum or 0), "%d", flags)
            else:
                changed, ni = imgui.drag_int(label, iv, max(float(p.step or 0.2), 0.05))
            if p.glsl.base == "uint":
                ni = max(0, ni)
            return int(ni) if changed else None
        fv = float(value) if isinstance(value, int | float) else 0.0
        fmt = _format(p)
        if has_range:
            changed, nf = imgui.slider_float(label, fv, float(p.minimum or 0), float(p.maximum or 0), fmt, flags)
        else:
            changed, nf = imgui.drag_float(label, fv, _speed(p, fv), 0.0, 0.0, fmt, flags)
        return _snap(p, nf) if changed else None

    def _vector(self, p: ParamSpec, label: str, value: tuple[Value, ...]) -> Value | None:
        n = len(value)
        base = p.glsl.base
        if base == "bool":
            out = list(value)
            changed = False
            for i in range(n):
                if i:
                    imgui.same_line()
                c, out[i] = imgui.checkbox(f"##{i}", bool(out[i]))
                changed |= c
            imgui.same_line()
            imgui.text(label)
            return tuple(bool(x) for x in out) if changed else None
        lo, hi = p.minimum, p.maximum
        ranged = _slider(p)
        if base in ("int", "uint"):
            ints = [int(x) for x in value]  # type: ignore[arg-type]
            fn_i = {2: imgui.drag_int2, 3: imgui.drag_int3, 4: imgui.drag_int4}[n]
            changed, new_ints = fn_i(label, ints, 0.2, int(lo or 0) if ranged else 0, int(hi or 0) if ranged else 0)
            return tuple(int(x) for x in new_ints) if changed else None
        floats = [float(x) for x in value]  # type: ignore[arg-type]
        new_floats: list[float]
        if ranged:
            fn_s = {2: imgui.slider_float2, 3: imgui.slider_float3, 4: imgui.slider_float4}[n]
            changed, new_floats = fn_s(label, floats, float(lo or 0), float(hi or 0), _format(p),
                                       imgui.SliderFlags_.logarithmic if p.log else 0)
        else:
            fn_d = {2: imgui.drag_float2, 3: imgui.drag_float3, 4: imgui.drag_float4}[n]
            changed, new_floats = fn_d(label, floats, _speed(p, max(abs(x) for x in floats)), 0.0, 0.0, _format(p))
        return tuple(_snap(p, float(x)) for x in new_floats) if changed else None

    def _matrix(self, p: ParamSpec, label: str, value: tuple[Value, ...]) -> Value | None:
        cols = p.glsl.columns
        rows = len(value) // cols
        flat = [float(x) for x in value]  # type: ignore[arg-type]
        fn = {2: imgui.drag_float2, 3: imgui.drag_float3, 4: imgui.drag_float4}[rows]
        changed = False
        imgui.text(f"{label} (columns)")
        for c in range(cols):
            imgui.set_next_item_width(max(imgui.get_content_region_avail().x * 0.58, 80))
            ch, col = fn(f"col {c}", flat[c * rows:(c + 1) * rows], 0.01, 0.0, 0.0, "%.3f")
            if ch:
                flat[c * rows:(c + 1) * rows] = [float(x) for x in col]
                changed = True
        return tuple(flat) if changed else None

    def _texture(self, p: ParamSpec, label: str, value: Value, key: str) -> Value | None:
        path = str(value or p.texture or "")
        thumb = self._thumbnail(path)
        if thumb is not None:
            imgui.image(imgui.ImTextureRef(self.drawer.show(thumb)), (40, 40), (0, 1), (1, 0))
            imgui.same_line()
        if imgui.button(f"{path or '(none)'}##file"):
            self.picker.open(p.name, self.session.effect.root, path)
        lo, hi = imgui.get_item_rect_min(), imgui.get_item_rect_max()
        self._widget_rect = (lo.x, lo.y, hi.x, hi.y)  # the button, not the label after it
        imgui.same_line()
        imgui.text(label)
        return None

    def _thumbnail(self, path: str) -> Any | None:
        if not path:
            return None
        if path not in self._thumbs:
            from fxlab import imageio
            from fxlab.sandbox import outside_message

            full = self.session.effect.root / path
            try:
                if outside_message(full, self.session.effect.spec.readable_folders(), "texture"):
                    raise ValueError("outside the effect's folders")
                image = imageio.load_image(full)
                step = max(1, max(image.shape[:2]) // 64)
                self._thumbs[path] = upload_image(self.session.ctx, image[::step, ::step])
            except (OSError, ValueError):
                self._thumbs[path] = None
        return self._thumbs[path]

    def forget_thumbnails(self) -> None:
        """Texture files changed on disk: reload thumbnails on the next frame."""
        for t in self._thumbs.values():
            if t is not None:
                t.release()
        self._thumbs.clear()


def _slider(p: ParamSpec) -> bool:
    """Sliders for scalars the spec says so, and for vectors and array items with a declared range."""
    if p.minimum is None or p.maximum is None:
        return False
    if p.widget == Widget.SLIDER:
        return True
    return p.widget == Widget.VECTOR and not p.range_inferred


def _format(p: ParamSpec) -> str:
    step = p.step
    if step and step > 0:
        decimals = max(0, min(6, -math.floor(math.log10(step) + _EDGE)))
        return f"%.{decimals}f"
    return "%.3f"


def _speed(p: ParamSpec, v: float) -> float:
    if p.step:
        return float(p.step)
    return max(abs(v), 1.0) * 0.005


def _snap(p: ParamSpec, v: float) -> float:
    if p.step and p.step > 0:
        base = p.minimum or 0.0
        v = base + round((v - base) / p.step) * p.step
        v = round(v, 10)
    return float(v)


def _fmt(v: Value) -> str:
    if isinstance(v, tuple):
        return "(" + ", ".join(_fmt(x) for x in v) + ")"
    if isinstance(v, float):
        return f"{v:g}"
    return str(v)


def _tooltip(p: ParamSpec, value: Value) -> str:
    lines = [f"{p.name}: {p.type}{f'[{p.array_size}]' if p.array_size else ''}"]
    if p.tip:
        lines.insert(0, p.tip)
    if p.minimum is not None and p.maximum is not None:
        rng = f"range {p.minimum:g} .. {p.maximum:g}" + (" (log)" if p.log else "")
        lines.append(rng + (" (inferred from the default)" if p.range_inferred else ""))
    if p.step:
        lines.append(f"step {p.step:g}")
    if p.widget == Widget.COLOR:
        lines.append("linear colour" + (f" x HDR intensity 0..{p.hdr:g} (@hdr)" if p.hdr is not None else ""))
    if p.choices:
        lines.append("choices: " + ", ".join(p.choices))
    lines.append(f"default {_fmt(p.default)}, now {_fmt(value)}")
    if p.location:
        lines.append(f"declared at {p.location}")
    if not p.active:
        lines.append(f"inactive: {p.inactive_reason or 'the compiled shaders do not use it'}")
    return "\n".join(lines)
