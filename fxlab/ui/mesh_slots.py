"""The Meshes section: put the designer's own mesh file into any mesh slot of the effect.

Each named mesh of effect.yaml gets a button that opens the in-window file picker (OBJ, glTF,
GLB, PLY) and a reset button once a file replaces it. A file dropped onto the window goes to
the slot marked as the drop target (the first slot until another is chosen). What a slot
holds is saved with the preset (`meshes:`), so `fxlab render --preset` draws the same mesh.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from imgui_bundle import imgui

from fxlab.app.session import Session
from fxlab.scene.loaders import SUPPORTED_SUFFIXES
from fxlab.ui.files import FilePicker


class MeshSlots:
    def __init__(self, session: Session) -> None:
        self.session = session
        self.picker = FilePicker(SUPPORTED_SUFFIXES, "Choose a mesh##meshpicker")
        self.target: str | None = None  # the slot a dropped file goes to (None: the first)
        self.rects: dict[str, tuple[float, float, float, float]] = {}  # slot -> its button (test hook)
        self._dropped: list[str] = []
        self._reset: str | None = None

    def drop_target(self) -> str | None:
        slots = self.session.mesh_slots()
        if self.target in slots:
            return self.target
        return slots[0] if slots else None

    def on_drop(self, _window: Any, paths: list[str]) -> None:
        """glfw's drop callback: queue the files; apply() loads them at the start of the next frame."""
        self._dropped.extend(str(p) for p in paths)

    def apply(self) -> None:
        """Load what was picked or dropped; called before the frame renders and builds the UI, since a
        rebuild releases the textures the last frame's widgets drew."""
        self._take_drops()
        picked = self.picker.take()
        if picked is not None:
            self.session.set_mesh(*picked)
        if self._reset is not None:
            slot, self._reset = self._reset, None
            self.session.set_mesh(slot, None)

    def _take_drops(self) -> None:
        dropped, self._dropped = self._dropped, []
        if not dropped:
            return
        meshes = [p for p in dropped if Path(p).suffix.lower() in SUPPORTED_SUFFIXES]
        slot = self.drop_target()
        if not meshes or slot is None:
            why = "this effect has no mesh slots" if slot is None else (
                f"not a mesh file ({', '.join(SUPPORTED_SUFFIXES)})")
            self.session.log.add("warning", f"dropped {', '.join(dropped)}: {why}")
            return
        self.session.set_mesh(slot, str(Path(meshes[0]).resolve()))

    def draw(self) -> None:
        slots = self.session.mesh_slots()
        self.rects.clear()
        if not slots:
            return
        imgui.separator()
        imgui.text("Meshes (drop a file on the window)")
        target = self.drop_target()
        overrides = self.session.mesh_overrides
        for slot in slots:
            if imgui.radio_button(f"##target-{slot}", slot == target):
                self.target = slot
            if imgui.is_item_hovered():
                imgui.set_tooltip(f"a file dropped on the window goes to {slot}")
            imgui.same_line()
            spec = self.session.effect.spec.meshes[slot]
            current = overrides.get(slot)
            shown = Path(current).name if current else (spec.generator or Path(spec.file or "").name)
            if imgui.button(f"{slot}: {shown}##mesh-{slot}"):
                self.picker.open(slot, self.session.effect.root, current or "")
            lo, hi = imgui.get_item_rect_min(), imgui.get_item_rect_max()
            self.rects[slot] = (lo.x, lo.y, hi.x, hi.y)
            if imgui.is_item_hovered():
                imgui.set_tooltip(f"{current or 'the effect`s own mesh'}\nclick to load an OBJ, glTF, GLB or PLY file")
            if current:
                imgui.same_line()
                if imgui.small_button(f"reset##mesh-reset-{slot}"):
                    self._reset = slot
        self.picker.draw()
