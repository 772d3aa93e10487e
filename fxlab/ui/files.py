"""A small in-window file picker for texture slots (and, with other suffixes, mesh slots).

Native dialogs need a desktop portal or zenity, which a bare X server (or Xvfb) lacks, so
the picker is drawn with imgui itself: it lists folders and image files, starting in the
folder of the current texture, and hands back a path relative to the effect folder when the
file lies inside it (presets stay portable).
"""

from __future__ import annotations

import os
from pathlib import Path

from imgui_bundle import imgui

IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".tga", ".bmp", ".tif", ".tiff", ".exr", ".hdr")
_POPUP = "Choose a texture##picker"


class FilePicker:
    def __init__(self, suffixes: tuple[str, ...] = IMAGE_SUFFIXES, title: str = _POPUP) -> None:
        self.suffixes = suffixes
        self.title = title
        self.param: str | None = None
        self.root = Path(".")
        self.folder = Path(".")
        self._open_now = False
        self._placed = False
        self._picked: tuple[str, str] | None = None
        self.rects: dict[str, tuple[float, float, float, float]] = {}  # entry -> rect (test hook)

    def open(self, param: str, root: Path, current: str) -> None:
        self.param = param
        self.root = root.resolve()
        start = (self.root / current).parent if current else self.root
        self.folder = start if start.is_dir() else self.root
        self._open_now = True

    def take(self) -> tuple[str, str] | None:
        """(parameter, chosen path) once, after the user picked a file."""
        picked, self._picked = self._picked, None
        return picked

    def _relative(self, path: Path) -> str:
        try:
            return path.resolve().relative_to(self.root).as_posix()
        except ValueError:
            return str(path.resolve())

    def _note(self, name: str) -> None:
        if not self._placed:
            return
        lo, hi = imgui.get_item_rect_min(), imgui.get_item_rect_max()
        self.rects[name] = (lo.x, lo.y, hi.x, hi.y)

    def draw(self) -> None:
        if self._open_now:
            imgui.open_popup(self.title)
            self._open_now = False
        imgui.set_next_window_size((420, 360), imgui.Cond_.appearing)
        opened, _ = imgui.begin_popup_modal(self.title, True)
        self.rects.clear()
        if not opened:
            return
        # a modal is measured on a hidden first frame and only then centred: rects of that
        # frame are not where the entries show, so the hook reports them from the next one
        self._placed = not imgui.is_window_appearing()
        imgui.text_wrapped(str(self.folder))
        if imgui.button("Up") and self.folder.parent != self.folder:
            self.folder = self.folder.parent
        imgui.same_line()
        if imgui.button("Effect folder"):
            self.folder = self.root
        imgui.same_line()
        if imgui.button("Cancel"):
            imgui.close_current_popup()
        imgui.begin_child("##entries", (0, 0))
        try:
            entries = sorted(os.scandir(self.folder), key=lambda e: (not e.is_dir(), e.name.lower()))
        except OSError as exc:
            imgui.text(f"cannot list: {exc.strerror or exc}")
            entries = []
        for entry in entries:
            if entry.name.startswith("."):
                continue
            if entry.is_dir():
                if imgui.selectable(f"[{entry.name}]", False)[0]:
                    self.folder = Path(entry.path)
                self._note(f"[{entry.name}]")
            elif entry.name.lower().endswith(self.suffixes):
                if imgui.selectable(entry.name, False)[0]:
                    if self.param is not None:
                        self._picked = (self.param, self._relative(Path(entry.path)))
                    imgui.close_current_popup()
                self._note(entry.name)
        imgui.end_child()
        imgui.end_popup()
