"""Preset thumbnails in the real window: each preset rendered small once, a new one when its file
changes, and the viewport still showing the look being edited."""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from tests.ui.test_compare import opened
from tests.ui.test_wipe import EFFECT, FRAG

pytestmark = pytest.mark.ui


def _preset(folder: Path, name: str, rgb: list[float]) -> None:
    (folder / f"{name}.yaml").write_text(f"effect: two_looks\nversion: 1\nvalues:\n  level: {rgb}\n")


def test_each_preset_gets_a_thumbnail_rendered_once_per_content(xvfb: str, tmp_path: Path,
                                                               xdo: Callable[..., None]) -> None:
    effect = tmp_path / "two_looks"
    (effect / "presets").mkdir(parents=True)
    (effect / "effect.yaml").write_text(EFFECT)
    (effect / "fill.frag").write_text(FRAG.replace("vec3(1.0, 0.0, 0.0)", "vec3(0.5, 0.5, 0.5)"))
    _preset(effect / "presets", "red", [1.0, 0.0, 0.0])
    _preset(effect / "presets", "blue", [0.0, 0.0, 1.0])
    run = tmp_path / "run"
    run.mkdir()
    with opened(xvfb, run, str(effect), "--size", "64x64") as client:
        st = client.wait_for(lambda s: set(s["thumbnails"]) == {"red", "blue"}, timeout=60)
        assert st["thumbnail_renders"] == 2
        time.sleep(0.3)
        st = client.state()
        window = client.window("thumbnails")

        def centre(rect: list[float]) -> list[int]:
            x0, y0, x1, y1 = rect
            return [int(v) for v in window[int((y0 + y1) / 2), int((x0 + x1) / 2)]]

        assert centre(st["thumbnail_rects"]["red"]) == [255, 0, 0]
        assert centre(st["thumbnail_rects"]["blue"]) == [0, 0, 255]
        assert np.abs(np.array(centre(st["image_rect"])) - 128).max() <= 1  # the viewport: the defaults, grey
        first = st["thumbnails"]["blue"]
        time.sleep(0.5)
        assert client.state()["thumbnail_renders"] == 2  # nothing is rendered twice
        _preset(effect / "presets", "blue", [0.0, 1.0, 0.0])  # the file changes: a new thumbnail
        st = client.wait_for(lambda s: s["thumbnails"].get("blue") not in (None, first), timeout=20)
        assert st["thumbnail_renders"] == 3
        time.sleep(0.3)
        window = client.window("thumbnails-changed")
        assert centre(client.state()["thumbnail_rects"]["blue"]) == [0, 255, 0]
