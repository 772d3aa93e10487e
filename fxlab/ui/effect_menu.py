"""Switching effects in the window: a button at the top of the parameters panel that lists the
project's effects (its own, then the library's) with the recently opened ones first.

A click only asks for the switch; the window does it between frames (Workbench.switch_effect),
because the panels being drawn belong to the session that is replaced. An effect that cannot be
opened leaves the current one on screen, with the reason in the log.
"""

from __future__ import annotations

from pathlib import Path

from imgui_bundle import imgui

from fxlab.project import Project

MAX_RECENT = 8


class EffectMenu:
    def __init__(self) -> None:
        self.recent: list[str] = []  # effect references, newest first
        self.pending: str | None = None  # the effect to switch to before the next frame
        self.rects: dict[str, tuple[float, float, float, float]] = {}  # "button", "effect:NAME" (hooks)

    def opened(self, ref: str) -> None:
        """Remember an effect that was opened (the recent list)."""
        self.recent = [ref, *(r for r in self.recent if r != ref)][:MAX_RECENT]

    def _rect(self, key: str) -> None:
        lo, hi = imgui.get_item_rect_min(), imgui.get_item_rect_max()
        self.rects[key] = (lo.x, lo.y, hi.x, hi.y)

    def draw(self, current: str, project: Project) -> None:
        self.rects.clear()
        if imgui.button(f"Effect: {current}  v"):
            imgui.open_popup("##effects")
        self._rect("button")
        if imgui.is_item_hovered():
            imgui.set_tooltip("switch to another effect of the project without closing the window")
        if not imgui.begin_popup("##effects"):
            return
        recent = [r for r in self.recent if r != current]
        if recent:
            imgui.text_disabled("recent")
            for ref in recent:
                self._item(ref, Path(ref).name if "/" in ref else ref, "recent:")
            imgui.separator()
        own, library = project.own_effects(), project.library_effects()
        for title, names in (("project", own), ("library", library)):
            if not names:
                continue
            imgui.text_disabled(title)
            for name in sorted(names):
                self._item(name, name, "effect:", name == current)
        imgui.end_popup()

    def _item(self, ref: str, label: str, key: str, selected: bool = False) -> None:
        if imgui.selectable(f"{label}##{key}{ref}", selected)[0] and not selected:
            self.pending = ref
        self._rect(f"{key}{label}")
