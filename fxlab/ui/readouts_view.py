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


def channel_combo(components: int, channel: str) -> str:
    """A combo of the channels a format has (for more than one): fxlab.gl.present.CHANNELS names."""
    if components < 2:
        return "rgb"
    names = ["rgb", "red", "green", "blue"][: components + 1] + (["alpha"] if components == 4 else [])
    names += ["luminance"] if components >= 3 else []
    current = names.index(channel) if channel in names else 0
    _, picked = imgui.combo("channel", current, names)
    return names[int(picked)]
