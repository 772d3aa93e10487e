"""The sphere gizmo of `@direction` parameters: drag on it to turn the direction (fxlab.params.direction).

A disc seen down -Z with +Y up, the rim of the XZ and YZ planes drawn faintly, and an arrow from
the centre to the direction's (x, y): solid when the direction faces the viewer, hollow when it
points away. A left drag turns azimuth with x and elevation with y, one step per pixel.
"""

from __future__ import annotations

from imgui_bundle import imgui

from fxlab.params.direction import drag, gizmo_tip, normalise

GIZMO_PX = 64.0


class DirectionGizmos:
    def __init__(self) -> None:
        self.rects: dict[str, tuple[float, float, float, float]] = {}  # parameter -> gizmo rect (hooks)

    def draw(self, key: str, value: tuple[float, ...]) -> tuple[float, float, float] | None:
        """Draw the gizmo for a direction; the turned direction while it is dragged, else None."""
        pos = imgui.get_cursor_screen_pos()
        size = GIZMO_PX
        imgui.invisible_button(f"##gizmo:{key}", (size, size))
        self.rects[key] = (pos.x, pos.y, pos.x + size, pos.y + size)
        turned = None
        io = imgui.get_io()
        if imgui.is_item_active() and (io.mouse_delta.x or io.mouse_delta.y):
            turned = drag(value, io.mouse_delta.x, io.mouse_delta.y)
        shown = turned or normalise(value)
        dl = imgui.get_window_draw_list()
        r = size / 2 - 3
        cx, cy = pos.x + size / 2, pos.y + size / 2
        rim = imgui.get_color_u32((0.55, 0.55, 0.6, 0.8))
        dl.add_circle_filled((cx, cy), r, imgui.get_color_u32((0.16, 0.16, 0.18, 1.0)))
        dl.add_circle((cx, cy), r, rim, 0, 1.0)
        dl.add_line((cx - r, cy), (cx + r, cy), imgui.get_color_u32((0.9, 0.35, 0.3, 0.5)), 1.0)  # x
        dl.add_line((cx, cy - r), (cx, cy + r), imgui.get_color_u32((0.35, 0.9, 0.4, 0.5)), 1.0)  # y
        tx, ty, front = gizmo_tip(shown, r)
        colour = imgui.get_color_u32((1.0, 0.85, 0.3, 1.0))
        dl.add_line((cx, cy), (cx + tx, cy + ty), colour, 2.0)
        if front:
            dl.add_circle_filled((cx + tx, cy + ty), 4.0, colour)
        else:
            dl.add_circle((cx + tx, cy + ty), 4.0, colour, 0, 1.5)
        if imgui.is_item_hovered():
            x, y, z = shown
            imgui.set_tooltip(f"({x:.3f}, {y:.3f}, {z:.3f}) {'towards' if front else 'away from'} the viewer\n"
                              "drag: left/right turns it about +Y, up/down raises or lowers it")
        return turned
