"""The HDR view in the real window: tone map buttons, false colour, channels, the waveform, the
screenshot through the same transform, and the @hdr colour's intensity slider. Clicks and keys are
real X input (xdotool) on the widgets the window reports."""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from PIL import Image

from fxlab import imageio
from tests.ui.test_compare import click, opened

pytestmark = pytest.mark.ui

EFFECT = """name: hdr_view
resources:
  output: {format: rgba16f}
passes:
  - name: fill
    fragment: fill.frag
    writes: [output]
"""
FRAG = """out vec4 fragColor;
uniform vec3 level = vec3(3.0, 0.75, 0.0625);  // @color @hdr(8)
void main() { fragColor = vec4(level, 1.0); }
"""
LEVEL = (3.0, 0.75, 0.0625)


def _srgb(v: float) -> float:
    v = min(max(v, 0.0), 1.0)
    return 12.92 * v if v <= 0.0031308 else 1.055 * v ** (1 / 2.4) - 0.055


def _aces(x: float) -> float:
    return min(x * (2.51 * x + 0.03) / (x * (2.43 * x + 0.59) + 0.14), 1.0)


def _centre(client: Any, st: dict[str, Any], name: str) -> list[int]:
    x0, y0, x1, y1 = st["image_rect"]
    return [int(v) for v in client.window(name)[int((y0 + y1) / 2), int((x0 + x1) / 2)]]


def test_the_hdr_view_tone_maps_false_colours_and_scopes_in_the_window(
        xvfb: str, tmp_path: Path, xdo: Callable[..., None]) -> None:
    effect = tmp_path / "hdr_view"
    effect.mkdir()
    (effect / "effect.yaml").write_text(EFFECT)
    (effect / "fill.frag").write_text(FRAG)
    run = tmp_path / "run"
    run.mkdir()
    with opened(xvfb, run, str(effect), "--size", "64x64") as client:
        st = client.wait_for(lambda s: s["rendered_frames"] >= 1 and "tonemap:aces" in s["view_rects"], timeout=60)
        click(xdo, st, st["view_rects"]["tonemap:aces"])
        st = client.wait_for(lambda s: s["view"]["tonemap"] == "aces")
        aces = [round(255 * _srgb(_aces(v))) for v in LEVEL]
        time.sleep(0.2)
        st = client.state()
        assert max(abs(a - b) for a, b in zip(_centre(client, st, "hdr-aces"), aces, strict=True)) <= 2
        click(xdo, st, st["image_rect"])  # keys to the shortcuts
        xdo("key", "F12")  # the screenshot goes through the same view transform
        shots = client.wait_for(lambda s: any("screenshot out" in e["text"] for e in s["log"]))
        path = next(e["text"] for e in reversed(shots["log"]) if "screenshot out" in e["text"]).split()[1]
        pixel = np.asarray(Image.open(run / path).convert("RGB"))[32, 32].tolist()
        assert pixel == aces, (pixel, aces)

        click(xdo, st, st["view_rects"]["save_exr"])  # the linear values, not the picture
        shots = client.wait_for(lambda s: any(".exr" in e["text"] for e in s["log"]))
        path = next(e["text"] for e in reversed(shots["log"]) if ".exr" in e["text"]).split()[1]
        linear = imageio.load_exr(run / path)
        assert linear.shape == (64, 64, 4) and linear[32, 32, :3].tolist() == list(LEVEL)

        click(xdo, st, st["view_rects"]["tonemap:clamp"])
        click(xdo, st, st["view_rects"]["false_colour"])
        st = client.wait_for(lambda s: s["view"]["false_colour"] and s["view"]["tonemap"] == "clamp")
        time.sleep(0.2)
        assert _centre(client, st, "hdr-false") == [255, 0, 0]  # 3.0 clips: red
        click(xdo, st, st["view_rects"]["false_colour"])
        click(xdo, st, st["view_rects"]["channel:G"])
        click(xdo, st, st["view_rects"]["scope:waveform"])
        st = client.wait_for(lambda s: s["channel"] == "green" and not s["view"]["false_colour"]
                             and s["waveform"] is not None)
        grey = round(255 * _srgb(0.75))
        assert all(abs(c - grey) <= 2 for c in _centre(client, st, "hdr-green"))
        counts = np.array(st["waveform"])
        level = int(grey / 255 * 64)
        assert counts.shape == (64, 64) and counts[level].tolist() == [64] * 64 and counts.sum() == 64 * 64
        click(xdo, st, st["view_rects"]["channel:RGB"])
        click(xdo, st, st["view_rects"]["scope:parade"])
        click(xdo, st, st["view_rects"]["scope:rgb histogram"])
        st = client.wait_for(lambda s: s["channel"] == "rgb" and s["parade"] is not None
                             and s["rgb_histogram"] is not None)
        codes = [round(255 * _srgb(min(v, 1.0))) for v in LEVEL]  # the picture: clamp, sRGB
        for wf, code in zip(st["parade"], codes, strict=True):
            wf = np.array(wf)  # one column per image column: the 64 px image is narrower than the scope
            assert wf.shape == (64, 64) and wf[min(int(code / 255 * 64), 63)].tolist() == [64] * 64
        for channel, code in zip(("red", "green", "blue"), codes, strict=True):
            hist = st["rgb_histogram"][channel]
            assert hist[min(int(code / 255 * 64), 63)] == 64 * 64 and sum(hist) == 64 * 64

        # the @hdr colour: Ctrl+click the intensity slider, type 2: the value is colour x 2
        rect = st["colour_rects"]["level:intensity"]
        wx, wy = st["window_pos"]
        xdo("mousemove", str(int(wx + (rect[0] + rect[2]) / 2)), str(int(wy + (rect[1] + rect[3]) / 2)))
        time.sleep(0.1)
        xdo("keydown", "ctrl")
        xdo("click", "1")
        xdo("keyup", "ctrl")
        time.sleep(0.2)
        xdo("type", "2")
        xdo("key", "Return")
        st = client.wait_for(lambda s: s["values"]["level"][0] == pytest.approx(2.0, abs=1e-4))
        assert st["values"]["level"] == pytest.approx([v * 2 / 3 for v in LEVEL], abs=1e-4)
