"""Camera controls beside the compare row: the turntable switch and the named views (bookmarks)."""

from __future__ import annotations

from imgui_bundle import imgui

from fxlab.app.session import Session


class CameraRow:
    def __init__(self, session: Session) -> None:
        self.session = session
        self.name = ""
        self.rects: dict[str, tuple[float, float, float, float]] = {}  # "turntable", "views", "view:NAME" (hooks)

    def _rect(self, key: str) -> None:
        lo, hi = imgui.get_item_rect_min(), imgui.get_item_rect_max()
        self.rects[key] = (lo.x, lo.y, hi.x, hi.y)

    def draw(self) -> None:
        s = self.session
        self.rects.clear()
        imgui.same_line()
        imgui.text("|")
        imgui.same_line()
        _, s.turntable = imgui.checkbox("turntable", s.turntable)
        self._rect("turntable")
        if imgui.is_item_hovered():
            imgui.set_tooltip("the camera orbits the target on its own (30 degrees a second)")
        imgui.same_line()
        if imgui.button(f"Views ({len(s.views)})"):
            imgui.open_popup("##views")
        self._rect("views")
        if imgui.is_item_hovered():
            imgui.set_tooltip(f"named camera views of this effect, kept in {s.views_path().name} beside its presets")
        if imgui.begin_popup("##views"):
            for name in list(s.views):
                if imgui.selectable(f"{name}##view", False, imgui.SelectableFlags_.no_auto_close_popups,
                                    (160, 0))[0]:
                    s.recall_view(name)
                self._rect(f"view:{name}")
                imgui.same_line()
                if imgui.small_button(f"x##rm:{name}"):
                    s.remove_view(name)
            if not s.views:
                imgui.text_disabled("no views yet")
            imgui.separator()
            imgui.set_next_item_width(160)
            _, self.name = imgui.input_text_with_hint("##viewname", "view name", self.name)
            self._rect("name")
            imgui.same_line()
            if imgui.button("Store") and self.name.strip() and s.store_view(self.name):
                self.name = ""
            self._rect("store")
            imgui.end_popup()
