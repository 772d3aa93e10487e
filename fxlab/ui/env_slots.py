"""The Environments section: put the designer's own HDRI (.hdr, .exr) into any environment cube.

Each input cube resource of effect.yaml gets a button that opens the in-window file picker on
equirect HDR images; once a file replaces the cube, a rotation and an intensity slider (applied
when the drag ends, since each change converts and prefilters the image again) and a reset
button follow it. What a cube holds is saved with the preset (`environments:`), so
`fxlab render --preset` draws the same environment.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

from imgui_bundle import imgui

from fxlab.app.env_override import EnvOverride
from fxlab.app.session import Session
from fxlab.scene.hdri import SUFFIXES
from fxlab.ui.files import FilePicker


class EnvSlots:
    def __init__(self, session: Session) -> None:
        self.session = session
        self.picker = FilePicker(SUFFIXES, "Choose an HDRI##envpicker")
        self.rects: dict[str, tuple[float, float, float, float]] = {}  # cube -> its button (test hook)
        self._pending: list[tuple[str, EnvOverride | None]] = []
        self._edit: dict[str, tuple[float, float]] = {}  # cube -> (rotation, intensity) being dragged

    def apply(self) -> None:
        """Apply picks, slider releases and resets before the frame renders and builds the UI
        (a rebuild releases textures the last frame's widgets drew)."""
        picked = self.picker.take()
        if picked is not None:
            cube, path = picked
            old = self.session.env_overrides.get(cube)
            self._pending.append((cube, dataclasses.replace(old, file=path) if old else EnvOverride(path)))
        pending, self._pending = self._pending, []
        for cube, override in pending:
            self.session.set_environment(cube, override)

    def draw(self) -> None:
        cubes = self.session.environment_slots()
        self.rects.clear()
        if not cubes:
            return
        imgui.separator()
        imgui.text("Environments (equirect .hdr or .exr)")
        for cube in cubes:
            current = self.session.env_overrides.get(cube)
            res = self.session.effect.spec.resources[cube]
            shown = Path(current.file).name if current else (res.generator or "file")
            if imgui.button(f"{cube}: {shown}##env-{cube}"):
                self.picker.open(cube, self.session.effect.root, current.file if current else "")
            lo, hi = imgui.get_item_rect_min(), imgui.get_item_rect_max()
            self.rects[cube] = (lo.x, lo.y, hi.x, hi.y)
            if imgui.is_item_hovered():
                imgui.set_tooltip(f"{current.file if current else 'the effect`s own environment'}\n"
                                  "click to load an equirect HDR image (.hdr, .exr)")
            if current is None:
                continue
            imgui.same_line()
            if imgui.small_button(f"reset##env-reset-{cube}"):
                self._pending.append((cube, None))
            rotation, intensity = self._edit.get(cube, (current.rotation, current.intensity))
            _, rotation = imgui.slider_float(f"rotation##env-rot-{cube}", rotation, -180.0, 180.0, "%.0f deg")
            done = imgui.is_item_deactivated_after_edit()
            _, intensity = imgui.drag_float(f"intensity##env-int-{cube}", intensity, 0.01, 0.0, 100.0, "%.2f")
            done = done or imgui.is_item_deactivated_after_edit()
            self._edit[cube] = (rotation, intensity)
            if done:
                self._edit.pop(cube, None)
                self._pending.append((cube, dataclasses.replace(current, rotation=rotation, intensity=intensity)))
            elif not imgui.is_any_item_active():
                self._edit.pop(cube, None)  # nothing dragged: show what the session holds
        self.picker.draw()
