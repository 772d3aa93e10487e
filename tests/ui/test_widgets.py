"""Every kind of parameter gets its widget, takes edits and draws: scalars, enums, vectors, colours,
matrices, arrays, and optimised-out parameters greyed (a real window under Xvfb)."""

from __future__ import annotations

import os
import subprocess
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

from tests.ui.kit import FXLAB, HookClient

pytestmark = pytest.mark.ui

SHADER = """#version 330
in vec2 v_uv;
out vec4 fragColor;
uniform float gain = 1.0;                 // @range(0, 4) @step(0.25) @group("Scalars")
uniform float softGain = 2.0;             // @range(0, 4) @soft @group("Scalars")
uniform float freq = 100.0;               // @range(1, 1000) @log @group("Scalars")
uniform int count = 3;                    // @range(0, 10) @group("Scalars")
uniform uint seed = 7u;                   // @group("Scalars")
uniform int mode = 1;                     // @enum(Flat, "Very smooth", Wavy) @group("Scalars")
uniform bool flip = false;                // @group("Scalars")
uniform vec2 offset = vec2(0.0, 0.0);     // @group("Vectors")
uniform vec3 dir = vec3(0.0, 1.0, 0.0);   // @range(-1, 1) @group("Vectors")
uniform ivec2 cells = ivec2(4, 4);        // @group("Vectors")
uniform bvec3 mask = bvec3(true, false, true);  // @group("Vectors")
uniform vec4 tint = vec4(1.0, 0.5, 0.2, 1.0);   // @color @group("Vectors")
uniform mat3 warp = mat3(1.0);            // @group("Matrices")
uniform mat2x3 shear = mat2x3(1.0);       // @group("Matrices")
uniform float weights[3] = float[3](0.2, 0.5, 0.3);  // @range(0, 1) @group("Arrays")
uniform vec3 palette[2] = vec3[2](vec3(1.0, 0.0, 0.0), vec3(0.0, 0.0, 1.0));  // @color @group("Arrays")
uniform float unused = 0.5;               // @range(0, 1) @group("Arrays")
void main() {
    vec3 c = mix(palette[0], palette[1], v_uv.x) * tint.rgb * gain * (weights[0] + weights[1] + weights[2]);
    if (flip && mask.x) c = c.bgr;
    c *= float(count + cells.x + mode + int(seed % 3u)) / 10.0 + dir.y * 0.1;
    fragColor = vec4(c, 1.0);
}
"""
EDITS = {
    "gain": 2.5, "softGain": 3.0, "freq": 10.0, "count": 5, "seed": 9, "mode": 2, "flip": True,
    "offset": [0.5, 0.25], "dir": [0.0, -1.0, 0.0], "cells": [2, 8], "mask": [True, True, False],
    "tint": [0.2, 0.9, 0.4, 1.0], "warp": [2, 0, 0, 0, 2, 0, 0, 0, 1], "shear": [1, 0, 0, 0, 1, 0.5],
    "weights": [0.9, 0.1, 0.0], "palette": [[0, 1, 0], [1, 1, 0]], "unused": 0.75,
}


@pytest.fixture(scope="module")
def widgets(xvfb: str, tmp_path_factory: pytest.TempPathFactory) -> Iterator[HookClient]:
    base = tmp_path_factory.mktemp("widgets")
    fx = base / "widgets"
    fx.mkdir()
    (fx / "effect.yaml").write_text("name: widgets\npasses:\n  - name: main\n    fragment: main.frag\n")
    (fx / "main.frag").write_text(SHADER)
    hook = base / "hook"
    hook.mkdir()
    proc = subprocess.Popen([str(FXLAB), "open", str(fx), "--size", "128x72", "--paused", "--hook", str(hook)],
                            env=dict(os.environ, DISPLAY=xvfb), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    client = HookClient(hook, proc)
    try:
        client.wait_for(lambda s: s["rendered_frames"] >= 1 and s["widgets"], timeout=60)
        yield client
    finally:
        if proc.poll() is None:
            client.call("quit", timeout=5)
            proc.wait(timeout=10)


def test_every_parameter_kind_has_a_widget_in_its_group(widgets: HookClient) -> None:
    st = widgets.state()
    assert st["widgets"] == {
        **dict.fromkeys(("gain", "softGain", "freq", "count", "seed", "mode", "flip"), "Scalars"),
        **dict.fromkeys(("offset", "dir", "cells", "mask", "tint"), "Vectors"),
        "warp": "Matrices", "shear": "Matrices",
        **dict.fromkeys(("weights", "palette", "unused"), "Arrays"),
    }
    assert set(st["inactive"]) == {"softGain", "freq", "offset", "warp", "shear", "unused"}


def test_every_widget_takes_an_edit_and_draws_it(widgets: HookClient, tmp_path: Path) -> None:
    before = widgets.viewport("10-widgets-before")
    for name, value in EDITS.items():
        reply = widgets.call("set", name=name, value=value)
        assert reply["ok"] and reply["changed"], (name, reply)
    st = widgets.state()
    for name, value in EDITS.items():
        assert st["values"][name] == pytest.approx(value) if not isinstance(value, list) or not isinstance(
            value[0], list) else st["values"][name] == value, name
    window = widgets.window("10-widgets-edited")
    assert window.std() > 20
    after = widgets.viewport("10-widgets-after")
    assert np.abs(after - before).max() > 50
    assert widgets.call("undo")["label"] == "change unused"
    assert widgets.state()["values"]["unused"] == 0.5
