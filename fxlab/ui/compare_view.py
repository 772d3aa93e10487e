"""A/B in one picture: a wipe with a draggable split, or the two looks side by side, each named.

Slot A is always on the left and slot B on the right, whichever slot is being edited, so the
picture reads the same after a switch. The looks come from the session (fxlab.app.compare); this
module only places them and moves the wipe.
"""

from __future__ import annotations

from typing import Any

from imgui_bundle import imgui

from fxlab.app.compare import MODES
from fxlab.app.session import Session

GRAB_PX = 8.0  # how near the split line a drag moves the wipe instead of the camera


class CompareView:
    def __init__(self, session: Session, drawer: Any) -> None:
        self.session = session
        self.drawer = drawer
        self.rects: dict[str, tuple[float, float, float, float]] = {}  # "mode:wipe", "A", "B", "split" (hooks)
        self.dragging = False

    def controls(self) -> None:
        """The row: off / wipe / side by side, and what each slot holds."""
        c, m = self.session.compare, self.session.model
        imgui.text("A/B")
        for mode in MODES:
            imgui.same_line()
            if imgui.radio_button(f"{mode}##cmp", c.mode == mode):
                c.mode = mode
            lo, hi = imgui.get_item_rect_min(), imgui.get_item_rect_max()
            self.rects[f"mode:{mode}"] = (lo.x, lo.y, hi.x, hi.y)
        if c.mode != "off" and m.slots.get(c.other_slot(m)) is None:
            imgui.same_line()
            imgui.text_disabled(f"(slot {c.other_slot(m)} is empty: fill it with the A/B buttons)")

    def active(self) -> bool:
        return self.session.compare.showing(self.session.model)

    def layout(self, avail: tuple[float, float], size: tuple[int, int]) -> tuple[float, float]:
        """The drawn size of the whole picture: one image for a wipe, two beside each other otherwise."""
        tw, th = size
        if self.session.compare.mode == "side by side":
            tw *= 2
        scale = min(avail[0] / tw, avail[1] / th)
        return tw * scale, th * scale

    def draw(self, mine: Any, other: Any, x0: float, y0: float, w: float, h: float) -> None:
        """Both looks into the rect; `mine` is the slot being edited, `other` the other slot's picture."""
        s = self.session
        a, b = (mine, other) if s.model.active_slot == "A" else (other, mine)
        ta, tb = imgui.ImTextureRef(self.drawer.show(a)), imgui.ImTextureRef(self.drawer.show(b))
        dl = imgui.get_window_draw_list()
        c = s.compare
        if c.mode == "side by side":
            half = w / 2
            dl.add_image(ta, (x0, y0), (x0 + half, y0 + h), (0, 1), (1, 0))
            dl.add_image(tb, (x0 + half, y0), (x0 + w, y0 + h), (0, 1), (1, 0))
            self.rects["A"], self.rects["B"] = (x0, y0, x0 + half, y0 + h), (x0 + half, y0, x0 + w, y0 + h)
            split = x0 + half
        else:
            split = x0 + w * c.wipe
            dl.add_image(ta, (x0, y0), (split, y0 + h), (0, 1), (c.wipe, 0))
            dl.add_image(tb, (split, y0), (x0 + w, y0 + h), (c.wipe, 1), (1, 0))
            self.rects["A"], self.rects["B"] = (x0, y0, split, y0 + h), (split, y0, x0 + w, y0 + h)
            dl.add_line((split, y0), (split, y0 + h), imgui.get_color_u32((1, 1, 1, 0.9)), 2.0)
        self.rects["split"] = (split - GRAB_PX, y0, split + GRAB_PX, y0 + h)
        for slot, left in (("A", x0 + 6), ("B", split + 6)):
            text = f"{slot} = {s.model.slot_label(slot)}"
            if slot == "B":  # inside the image, but never over A's side of the split
                left = max(min(left, x0 + w - 7.2 * len(text) - 6), split + 6) if split < x0 + w - 12 else left
            ty = y0 + h - 44
            dl.add_rect_filled((left - 3, ty - 2), (left + 7.2 * len(text) + 3, ty + 16),
                               imgui.get_color_u32((0, 0, 0, 0.6)))
            dl.add_text((left, ty), imgui.get_color_u32((1, 1, 1, 0.95)), text)

    def drag(self, x0: float, w: float) -> bool:
        """Move the wipe while the left button drags from near the split; True while it does."""
        c = self.session.compare
        if c.mode != "wipe":
            self.dragging = False
            return False
        mouse = imgui.get_mouse_pos()
        split = x0 + w * c.wipe
        if imgui.is_item_activated() and abs(mouse.x - split) <= GRAB_PX:
            self.dragging = True
        if not imgui.is_mouse_down(imgui.MouseButton_.left):
            self.dragging = False
        if self.dragging and w > 0:
            c.wipe = min(max((mouse.x - x0) / w, 0.0), 1.0)
        return self.dragging
