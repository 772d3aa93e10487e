"""The @direction gizmo in the real window: a mouse drag on it turns the vector by the drag's angles."""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from pathlib import Path

import pytest

from fxlab.params.direction import from_angles
from tests.ui.test_compare import opened
from tests.ui.test_wipe import EFFECT

pytestmark = pytest.mark.ui

FRAG = """out vec4 fragColor;
uniform vec3 sunDir = vec3(0.0, 0.0, 1.0);  // @direction
void main() { fragColor = vec4(sunDir * 0.5 + 0.5, 1.0); }
"""


def test_dragging_the_gizmo_turns_the_direction(xvfb: str, tmp_path: Path, xdo: Callable[..., None]) -> None:
    effect = tmp_path / "sun"
    effect.mkdir()
    (effect / "effect.yaml").write_text(EFFECT)
    (effect / "fill.frag").write_text(FRAG)
    run = tmp_path / "run"
    run.mkdir()
    with opened(xvfb, run, str(effect), "--size", "64x64") as client:
        st = client.wait_for(lambda s: s["rendered_frames"] >= 1 and "sunDir" in s["gizmo_rects"], timeout=60)
        x0, y0, x1, y1 = st["gizmo_rects"]["sunDir"]
        wx, wy = st["window_pos"]
        cx, cy = int(wx + (x0 + x1) / 2), int(wy + (y0 + y1) / 2)
        xdo("mousemove", str(cx), str(cy))
        time.sleep(0.1)
        xdo("mousedown", "1")
        time.sleep(0.1)
        for step in range(1, 5):  # 40 px right, then 20 px up
            xdo("mousemove", str(cx + 10 * step), str(cy))
            time.sleep(0.05)
        for step in range(1, 3):
            xdo("mousemove", str(cx + 40), str(cy - 10 * step))
            time.sleep(0.05)
        time.sleep(0.1)
        xdo("mouseup", "1")
        want = from_angles(40 * 0.01, 20 * 0.01)
        st = client.wait_for(lambda s: s["values"]["sunDir"] == pytest.approx(list(want), abs=1e-5))
        assert math.isclose(math.hypot(*st["values"]["sunDir"]), 1.0, abs_tol=1e-6)
        assert st["can_undo"]
        client.window("direction-gizmo")
