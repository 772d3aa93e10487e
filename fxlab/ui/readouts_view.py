"""The effect's readouts (`readouts:` in effect.yaml) under the passes' timing line, and the viewer's
channel picker (one channel of an RGBA target alone: opacity shadow slices are packed four per texel)."""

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


CHANNEL_NAMES = ("all", "r", "g", "b", "a")


def channel_combo(components: int, channel: int) -> int:
    """A combo of the channels a format has (for more than one); returns -1 (all) or the channel index."""
    if components < 2:
        return -1
    names = list(CHANNEL_NAMES[: components + 1])
    _, picked = imgui.combo("channel", min(channel + 1, components), names)
    return int(picked) - 1
