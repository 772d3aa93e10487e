"""The presets, passes and log panels."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from imgui_bundle import imgui

from fxlab.app.session import Session
from fxlab.gl.present import PreviewSettings
from fxlab.ui.clipboard import paste_from_clipboard
from fxlab.ui.readouts_view import draw_readouts

COLOURS = {
    "error": (1.0, 0.42, 0.38, 1.0),
    "warning": (1.0, 0.8, 0.35, 1.0),
    "reload": (0.5, 0.9, 0.55, 1.0),
    "info": (0.78, 0.78, 0.8, 1.0),
}


def _fmt(v: object) -> str:
    if isinstance(v, tuple):
        return "(" + ", ".join(_fmt(x) for x in v) + ")"
    return f"{v:g}" if isinstance(v, float) else str(v)


class PresetsPanel:
    def __init__(self, session: Session, thumbs: Any = None) -> None:
        self.session = session
        self.thumbs = thumbs  # fxlab.ui.preset_thumbs.PresetThumbs, or None for a plain list
        self.new_name = ""
        self.rects: dict[str, tuple[float, float, float, float]] = {}  # "preset:NAME", "slot:A", "camera" (hooks)

    def _rect(self, key: str) -> None:
        lo, hi = imgui.get_item_rect_min(), imgui.get_item_rect_max()
        self.rects[key] = (lo.x, lo.y, hi.x, hi.y)

    def draw(self) -> None:
        s = self.session
        m = s.model
        self.rects.clear()
        name = m.preset_name or "(no preset: defaults)"
        imgui.text(f"Preset: {name}{'  * unsaved changes' if m.dirty else ''}")
        if imgui.button("Save"):
            s.save_preset()
        if imgui.is_item_hovered():
            imgui.set_tooltip("Ctrl+S: write the current values to the current preset")
        imgui.same_line()
        if imgui.button("Revert"):
            s.revert()
        imgui.same_line()
        imgui.set_next_item_width(max(imgui.get_content_region_avail().x - 70, 60))
        _, self.new_name = imgui.input_text_with_hint("##saveas", "new preset name", self.new_name)
        imgui.same_line()
        if imgui.button("Save as") and self.new_name.strip() and s.save_preset(self.new_name.strip()):
            self.new_name = ""
        _, s.save_camera = imgui.checkbox("save the camera with the preset", s.save_camera)
        self._rect("camera")
        if imgui.is_item_hovered():
            imgui.set_tooltip("Save writes the current view (orbit, distance, target) into the preset;\n"
                              "loading the preset, fxlab render and the golden tests then use it")
        if imgui.button("Paste values"):
            paste_from_clipboard(s)
        self._rect("paste")
        if imgui.is_item_hovered():
            imgui.set_tooltip("Ctrl+V: apply the values on the clipboard (a sweep page's cell, a preset's YAML\n"
                              "or JSON) as unsaved edits; Undo drops them, Save as keeps them")
        imgui.separator()
        presets = s.presets()
        imgui.begin_child("##presetlist", (0, min(32 * max(len(presets), 1) + 8, 170)))
        for pname in presets:
            current = pname == m.preset_name
            if self.thumbs is not None:
                self.thumbs.draw(pname)
            clicked, _ = imgui.selectable(f"{pname}##preset", current, 0, (0, 27))
            if imgui.is_item_visible():
                self._rect(f"preset:{pname}")
            if clicked:
                s.switch_preset(pname)
            if imgui.begin_popup_context_item():
                for slot in ("A", "B"):
                    if imgui.menu_item_simple(f"Put into slot {slot}"):
                        values = s.preset_values(pname)
                        if values is not None:
                            m.store_slot(slot, values, label=pname, path=presets[pname])
                imgui.end_popup()
        imgui.end_child()
        imgui.separator()
        self._ab()
        if imgui.collapsing_header("Difference from defaults"):
            diff = m.diff_from_defaults()
            if not diff:
                imgui.text_disabled("every parameter is at its default")
            for n, default, value in diff:
                imgui.text(f"{n}: {_fmt(default)} -> {_fmt(value)}")

    def _ab(self) -> None:
        m = self.session.model
        for slot in ("A", "B"):
            active = m.active_slot == slot
            if active:
                imgui.push_style_color(imgui.Col_.button, (0.25, 0.45, 0.75, 1.0))
            if imgui.button(f" {slot} ") and not active:
                m.switch_slot()
            self._rect(f"slot:{slot}")
            if active:
                imgui.pop_style_color()
            imgui.same_line()
        imgui.text_wrapped("   ".join(f"{slot} = {m.slot_label(slot)}{' (on)' if slot == m.active_slot else ''}"
                                       for slot in ("A", "B")))
        if imgui.is_item_hovered():
            imgui.set_tooltip("Click the other letter to compare two looks. Each slot keeps its own edits;\n"
                              "an empty slot starts as a copy. Right-click a preset to put it into a slot.")


@dataclass
class ViewerState:
    """Which resource the viewport shows, and how (face, slice, value range)."""

    resource: str | None = None  # None: the effect's output
    settings: PreviewSettings = field(default_factory=lambda: PreviewSettings(cross=True))
    auto_range: bool = True
    _range_frame: int = -1
    # a float (HDR) output is shown as a picture: linear values 0..1 after the exposure, sRGB-encoded
    output_settings: PreviewSettings = field(default_factory=lambda: PreviewSettings(srgb=True))


def pooled_with(textures: Mapping[str, object], name: str) -> list[str]:
    """Other resources the render graph's pool gave the same texture as `name`."""
    tex = textures.get(name)
    return [] if tex is None else [n for n, t in textures.items() if n != name and t is tex]


class PassesPanel:
    def __init__(self, session: Session, viewer: ViewerState) -> None:
        self.session = session
        self.viewer = viewer
        self.readouts_drawn: dict[str, str] = {}

    def draw(self) -> None:
        s = self.session
        r = s.renderer
        if r is None:
            imgui.text_disabled("no passes: the effect has not built yet")
            return
        timings = {t.name: t for t in s.timings}
        total = sum(t.gpu_ms for t in s.timings)
        method = s.timings[0].method if s.timings else ""
        imgui.text(f"{len(r.plan.passes)} passes, {total:.1f} ms {f'({method})' if method else ''}")
        self.readouts_drawn = draw_readouts(s.readouts)
        for planned in r.plan.passes:
            name = planned.spec.name
            on = name not in s.disabled
            changed, on = imgui.checkbox(f"##on:{name}", on)
            if changed:
                (s.disabled.discard if on else s.disabled.add)(name)
            imgui.same_line()
            t = timings.get(name)
            if t is not None:
                imgui.text(f"{name}  {t.gpu_ms:.2f} ms")
            elif name in s.skipped:
                why = "switched off" if name in s.disabled else f"enabled_by {planned.spec.enabled_by}"
                imgui.text_disabled(f"{name}  off ({why})")
            else:
                imgui.text(f"{name}  -")
            if imgui.is_item_hovered():
                writes = ", ".join(planned.spec.writes) or "-"
                reads = ", ".join(f"{res} (as {u})" for u, res in planned.spec.reads) or "-"
                imgui.set_tooltip(f"reads {reads}\nwrites {writes}")
        imgui.separator()
        imgui.text("Resources (click to view)")
        out = r.plan.effect.output
        if imgui.selectable(f"{out} (output)##res", self.viewer.resource is None)[0]:
            self.viewer.resource = None
        out_tex = r.textures.get(out)
        if out_tex is not None and out_tex.fmt.is_float and self.viewer.resource is None:
            imgui.text_disabled("HDR output: exposure and tone map in the viewport's view row")
        for name, res in r.plan.resources.items():
            if name == out:
                continue
            tex = r.textures.get(name)
            size = "x".join(str(x) for x in tex.size) if tex is not None else "?"
            bound = sorted({u for p in r.plan.passes for u, read in p.spec.reads if read == name})
            shown = f"{name}  {res.kind} {res.format} {size}" + (f"  -> {', '.join(bound)}" if bound else "")
            if imgui.selectable(f"{shown}##res", self.viewer.resource == name)[0]:
                self.viewer.resource = name
                self.viewer.auto_range = True
                self.viewer._range_frame = -1
            shared = pooled_with(r.textures, name)
            if shared and imgui.is_item_hovered():
                imgui.set_tooltip(f"pooled: shares its texture with {', '.join(shared)}, so the viewer shows\n"
                                  "what the last of them to be written holds at the end of the frame")
        self._viewer_settings()

    def _viewer_settings(self) -> None:
        s, v = self.session, self.viewer
        if v.resource is None or s.renderer is None or v.resource not in s.renderer.textures:
            return
        tex = s.renderer.textures[v.resource]
        st = v.settings
        imgui.separator()
        imgui.text(f"Viewing {v.resource}")
        shown = (st.face, st.slice, st.alpha, st.cross)
        if tex.faces == 6:
            _, st.cross = imgui.checkbox("unfolded (cross)", st.cross)
            if not st.cross:
                _, st.face = imgui.combo("face", st.face, ["+X", "-X", "+Y", "-Y", "+Z", "-Z"])
        if tex.layers > 1:
            _, st.slice = imgui.slider_int("slice", st.slice, 0, tex.layers - 1)
        _, st.alpha = imgui.checkbox("alpha", st.alpha)
        if (st.face, st.slice, st.alpha, st.cross) != shown:
            v._range_frame = -1  # another face or slice: its own auto range, even while paused
        if tex.fmt.is_float:
            _, st.exposure = imgui.slider_float("exposure (stops)", st.exposure, -10.0, 10.0, "%.1f")
            _, st.srgb = imgui.checkbox("sRGB (show linear data as a picture)", st.srgb)
        _, v.auto_range = imgui.checkbox("auto range", v.auto_range)
        if not v.auto_range:
            _, st.lo = imgui.drag_float("black", st.lo, 0.01)
            _, st.hi = imgui.drag_float("white", st.hi, 0.01)
        else:
            imgui.text(f"range {st.lo:.4g} .. {st.hi:.4g}")


class LogPanel:
    def __init__(self, session: Session) -> None:
        self.session = session
        self.show = {level: True for level in COLOURS}
        self._seen = 0
        self.rects: dict[str, tuple[float, float, float, float]] = {}  # "edit:N": the button of entry N (hooks)

    def draw(self) -> None:
        for level in COLOURS:
            _, self.show[level] = imgui.checkbox(level, self.show[level])
            imgui.same_line()
        if imgui.button("Clear"):
            self.session.log.clear()
            self._seen = 0
        imgui.begin_child("##log", (0, 0))
        entries = self.session.log.entries
        self.rects.clear()
        for i, e in enumerate(entries):
            if not self.show.get(e.level, True):
                continue
            if e.location and e.level in ("error", "warning"):  # jump to editor at the file:line
                if imgui.small_button(f"edit##log{i}"):
                    self.session.open_editor(e)
                lo, hi = imgui.get_item_rect_min(), imgui.get_item_rect_max()
                self.rects[f"edit:{i}"] = (lo.x, lo.y, hi.x, hi.y)
                if imgui.is_item_hovered():
                    imgui.set_tooltip(f"open {e.location} in the editor ($VISUAL, $EDITOR or fxlab.toml 'editor')")
                imgui.same_line()
            imgui.push_style_color(imgui.Col_.text, COLOURS.get(e.level, COLOURS["info"]))
            imgui.text_unformatted(str(e))
            imgui.pop_style_color()
        if len(entries) != self._seen:  # follow new entries
            imgui.set_scroll_here_y(1.0)
            self._seen = len(entries)
        imgui.end_child()
