"""A/B in one picture in the real window: the wipe shows slot A left and slot B right of its split,
the split follows a real mouse drag, and side by side puts A left, B right. xdotool input throughout."""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from tests.ui.test_compare import click, opened

pytestmark = pytest.mark.ui

EFFECT = """name: two_looks
passes:
  - name: fill
    fragment: fill.frag
    writes: [output]
"""
FRAG = """out vec4 fragColor;
uniform vec3 level = vec3(1.0, 0.0, 0.0);  // @color
void main() { fragColor = vec4(level, 1.0); }
"""
RED, BLUE = [255, 0, 0], [0, 0, 255]


def _at(client: Any, st: dict[str, Any], name: str, *fractions: float) -> list[list[int]]:
    x0, y0, x1, y1 = st["image_rect"]
    window = client.window(name)
    return [[int(v) for v in window[int((y0 + y1) / 2), int(x0 + f * (x1 - x0))]] for f in fractions]


def test_the_wipe_shows_a_left_and_b_right_of_its_split(xvfb: str, tmp_path: Path,
                                                        xdo: Callable[..., None]) -> None:
    effect = tmp_path / "two_looks"
    effect.mkdir()
    (effect / "effect.yaml").write_text(EFFECT)
    (effect / "fill.frag").write_text(FRAG)
    run = tmp_path / "run"
    run.mkdir()
    with opened(xvfb, run, str(effect), "--size", "64x64") as client:
        st = client.wait_for(lambda s: s["rendered_frames"] >= 1 and "slot:B" in s["preset_rects"]
                             and "mode:wipe" in s["compare"]["rects"], timeout=60)
        click(xdo, st, st["preset_rects"]["slot:B"])  # B starts as a copy of A (red) ...
        st = client.wait_for(lambda s: s["active_slot"] == "B")
        assert client.call("set", name="level", value=[0.0, 0.0, 1.0])["ok"]  # ... and is made blue
        click(xdo, st, st["compare"]["rects"]["mode:wipe"])
        st = client.wait_for(lambda s: s["compare"]["showing"] and s["compare"]["mode"] == "wipe")
        time.sleep(0.2)
        st = client.state()
        assert _at(client, st, "wipe-half", 0.25, 0.75) == [RED, BLUE]  # A left of 0.5, B right

        x0, y0, x1, y1 = st["image_rect"]
        wx, wy = st["window_pos"]
        mid_y = str(int(wy + (y0 + y1) / 2))
        xdo("mousemove", str(int(wx + x0 + 0.5 * (x1 - x0))), mid_y)
        time.sleep(0.1)
        xdo("mousedown", "1")
        for f in (0.6, 0.7, 0.8):
            time.sleep(0.05)
            xdo("mousemove", str(int(wx + x0 + f * (x1 - x0))), mid_y)
        time.sleep(0.1)
        xdo("mouseup", "1")
        st = client.wait_for(lambda s: abs(s["compare"]["wipe"] - 0.8) < 0.02)
        assert st["camera"]["yaw"] == 30.0  # the drag moved the wipe, not the camera
        time.sleep(0.2)
        assert _at(client, st, "wipe-moved", 0.7, 0.9) == [RED, BLUE]

        click(xdo, st, st["compare"]["rects"]["mode:side by side"])
        st = client.wait_for(lambda s: s["compare"]["mode"] == "side by side")
        time.sleep(0.2)
        st = client.state()
        x0, y0, x1, y1 = st["image_rect"]
        assert abs((x1 - x0) - 2 * (y1 - y0)) <= 2  # two square images
        assert _at(client, st, "side-by-side", 0.25, 0.75) == [RED, BLUE]
        click(xdo, st, st["preset_rects"]["slot:A"])  # editing A now: A still left, B still right
        st = client.wait_for(lambda s: s["active_slot"] == "A" and s["values"]["level"] == [1.0, 0.0, 0.0])
        time.sleep(0.2)
        assert _at(client, st, "side-by-side-a", 0.25, 0.75) == [RED, BLUE]
