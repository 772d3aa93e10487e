"""The effect's readouts (`readouts:` in effect.yaml) under the passes' timing line.

One channel of a resource alone (an opacity shadow slice packed in RGBA) is the view row's channel
buttons (fxlab/ui/view_controls.py)."""

from __future__ import annotations

from imgui_bundle import imgui

from fxlab.app.readouts import Readout


def draw_readouts(readouts: list[Readout]) -> dict[str, str]:
    """Draw `label  value` per readout; returns what was drawn (label -> text) for the window's hooks."""
    drawn: dict[str, str] = {}
    for ro in readouts:
        imgui.text(f"{ro.label}  {ro.text}")
        if imgui.is_item_hovered():
            imgui.set_tooltip(f"readout declared at effect.yaml:{ro.line}; counted on the last frame")
        drawn[ro.label] = ro.text
    if readouts:
        imgui.separator()
    return drawn
