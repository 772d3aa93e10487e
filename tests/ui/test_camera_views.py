"""Camera views in the real window: store a named view, recall it after orbiting away, the turntable.
Clicks and typing are real X input (xdotool) on the widgets the window reports."""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from pathlib import Path

import pytest

from tests.ui.test_compare import click, opened
from tests.ui.test_wipe import EFFECT, FRAG

pytestmark = pytest.mark.ui


def test_a_stored_view_comes_back_and_the_turntable_orbits(xvfb: str, tmp_path: Path,
                                                           xdo: Callable[..., None]) -> None:
    effect = tmp_path / "two_looks"
    effect.mkdir()
    (effect / "effect.yaml").write_text(EFFECT)
    (effect / "fill.frag").write_text(FRAG)
    run = tmp_path / "run"
    run.mkdir()
    with opened(xvfb, run, str(effect), "--size", "64x64") as client:
        st = client.wait_for(lambda s: s["rendered_frames"] >= 1 and "views" in s["camera_rects"], timeout=60)
        assert client.call("camera", yaw=-45.0, pitch=20.0, distance=4.0)["ok"]
        click(xdo, st, st["camera_rects"]["views"])
        st = client.wait_for(lambda s: "name" in s["camera_rects"])
        click(xdo, st, st["camera_rects"]["name"])
        client.wait_for(lambda s: s["want_text_input"])
        xdo("type", "front")
        click(xdo, st, st["camera_rects"]["store"])
        st = client.wait_for(lambda s: "front" in s["views"])
        assert st["views"]["front"]["yaw"] == -45.0 and st["views"]["front"]["distance"] == 4.0
        saved = json.loads((effect / "presets" / "views.json").read_text())
        assert saved["views"]["front"]["pitch"] == 20.0

        assert client.call("camera", yaw=100.0, pitch=0.0, distance=2.0)["ok"]  # orbit away
        st = client.wait_for(lambda s: "view:front" in s["camera_rects"])
        click(xdo, st, st["camera_rects"]["view:front"])
        st = client.wait_for(lambda s: s["camera"]["yaw"] == -45.0)
        assert st["camera"] == {"yaw": -45.0, "pitch": 20.0, "distance": 4.0}
        click(xdo, st, st["image_rect"])  # a click outside closes the list

        st = client.wait_for(lambda s: "view:front" not in s["camera_rects"])
        click(xdo, st, st["camera_rects"]["turntable"])
        st = client.wait_for(lambda s: s["turntable"] and abs(s["camera"]["yaw"] + 45.0) > 3.0)  # paused, still turns
        click(xdo, st, st["camera_rects"]["turntable"])
        st = client.wait_for(lambda s: not s["turntable"])
        time.sleep(0.3)
        assert client.state()["camera"]["yaw"] == st["camera"]["yaw"]  # stopped
