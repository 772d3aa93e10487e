"""Comparing looks in the real window: a preset load over unsaved edits, A/B labels, the camera
saved with a preset. Clicks are real X input (xdotool) on the widgets the window reports.

The tests share one workbench process (on a copy of lookdev with the preset `warm`) and run in order.
"""

from __future__ import annotations

import contextlib
import os
import subprocess
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from tests.ui.kit import FXLAB, HookClient, quit_workbench

pytestmark = pytest.mark.ui

Workbench = tuple[HookClient, Path]


def click(xdo: Callable[..., None], st: dict[str, Any], rect: list[float]) -> None:
    wx, wy = st["window_pos"]
    x0, y0, x1, y1 = rect
    xdo("mousemove", str(int(wx + x0 + 0.3 * (x1 - x0))), str(int(wy + (y0 + y1) / 2)))
    time.sleep(0.1)
    xdo("click", "1")


def test_a_preset_click_over_unsaved_edits_warns_and_undo_brings_them_back(
        workbench: Workbench, xdo: Callable[..., None]) -> None:
    client, _ = workbench
    assert client.call("set", name="rimPower", value=2.5)["ok"]
    st = client.wait_for(lambda s: "preset:warm" in s["preset_rects"] and s["dirty"])
    click(xdo, st, st["preset_rects"]["preset:warm"])
    st = client.wait_for(lambda s: s["preset"] == "warm")
    assert st["values"]["rimPower"] == 5.0 and not st["dirty"]
    warning = [e["text"] for e in st["log"] if e["level"] == "warning" and "unsaved edit" in e["text"]]
    assert warning and "rimPower" in warning[-1] and "Undo" in warning[-1], st["log"][-5:]
    click(xdo, st, st["image_rect"])  # keys go to the shortcuts, not a text field
    xdo("key", "ctrl+z")
    st = client.wait_for(lambda s: s["preset"] is None)
    assert st["values"]["rimPower"] == 2.5 and st["dirty"]  # the edits, on the look they were made on


def test_a_b_labels_name_the_look_each_slot_holds(workbench: Workbench, xdo: Callable[..., None]) -> None:
    client, _ = workbench
    st = client.state()
    assert st["slots"] == {"A": "defaults (edited)", "B": "empty"} and st["active_slot"] == "A"
    click(xdo, st, st["preset_rects"]["slot:B"])
    st = client.wait_for(lambda s: s["active_slot"] == "B")
    click(xdo, st, st["preset_rects"]["preset:warm"])  # B now holds warm, not a copy of A
    st = client.wait_for(lambda s: s["preset"] == "warm")
    assert st["slots"]["B"] == "warm"
    warm = client.viewport("compare-b-warm")
    click(xdo, st, st["preset_rects"]["slot:A"])
    st = client.wait_for(lambda s: s["active_slot"] == "A")
    assert st["slots"] == {"A": "defaults (edited)", "B": "warm"}
    assert st["preset"] is None and st["values"]["rimPower"] == 2.5
    mine = client.viewport("compare-a-mine")
    client.window("compare-window")
    assert abs(warm - mine).max(axis=2).mean() > 5  # two looks on screen, not one


def test_the_camera_saved_with_a_preset_comes_back_with_it(workbench: Workbench, xdo: Callable[..., None]) -> None:
    client, effect = workbench
    assert client.call("camera", yaw=77.0, pitch=20.0, distance=2.5)["ok"]
    st = client.wait_for(lambda s: s["camera"]["yaw"] == 77.0 and not s["save_camera"])
    click(xdo, st, st["preset_rects"]["camera"])  # the checkbox
    client.wait_for(lambda s: s["save_camera"])
    saved = client.call("save_preset", name="closeup")
    assert saved["ok"]
    text = (effect / "presets" / "closeup.yaml").read_text()
    assert "camera:" in text and "yaw: 77.0" in text and "distance: 2.5" in text
    shot = client.viewport("camera-closeup")
    assert client.call("camera", yaw=0.0, pitch=0.0, distance=5.0)["ok"]
    client.wait_for(lambda s: s["camera"]["yaw"] == 0.0)
    assert abs(client.viewport("camera-moved") - shot).max(axis=2).mean() > 2
    assert client.call("load_preset", name="warm")["ok"]  # a preset without a view keeps the camera
    st = client.wait_for(lambda s: s["preset"] == "warm")
    assert st["camera"]["yaw"] == 0.0 and not st["save_camera"]
    assert client.call("load_preset", name="closeup")["ok"]
    st = client.wait_for(lambda s: s["preset"] == "closeup")
    assert (st["camera"]["yaw"], st["camera"]["pitch"], st["camera"]["distance"]) == (77.0, 20.0, 2.5)
    assert st["save_camera"]
    assert abs(client.viewport("camera-back") - shot).max() == 0


def test_the_probe_reads_the_texel_under_the_mouse(workbench: Workbench, xdo: Callable[..., None]) -> None:
    client, _ = workbench
    st = client.state()
    x0, y0, x1, y1 = st["image_rect"]
    wx, wy = st["window_pos"]
    for fx, fy in ((0.5, 0.5), (0.2, 0.8)):
        xdo("mousemove", str(int(wx + x0 + fx * (x1 - x0))), str(int(wy + y0 + fy * (y1 - y0))))
        st = client.wait_for(lambda s, fx=fx: s["probe"] is not None
                             and abs(s["probe"]["x"] - fx * s["render_size"][0]) <= 2)
        probe = st["probe"]
        w, h = st["render_size"]
        assert abs(probe["y"] - (1 - fy) * h) <= 2  # GL rows count from the bottom
        shot = client.viewport(f"probe-{fx}")
        client.window(f"probe-window-{fx}")
        assert list(probe["value"][:3]) == shot[h - 1 - probe["y"], probe["x"]].tolist()
    xdo("mousemove", str(int(wx + x0 - 40)), str(int(wy + y0 + 10)))  # off the image: no probe
    client.wait_for(lambda s: s["probe"] is None)


def test_the_histogram_counts_what_the_viewport_shows(workbench: Workbench) -> None:
    from fxlab.app.scopes import histogram

    client, _ = workbench
    assert client.call("histogram", value=True)["ok"]
    st = client.wait_for(lambda s: s["histogram"] is not None)
    shot = client.viewport("histogram-output").astype(np.uint8)
    assert tuple(st["histogram"]["counts"]) == histogram(shot, bins=64).counts
    assert sum(st["histogram"]["counts"]) == st["render_size"][0] * st["render_size"][1]
    client.window("histogram-window")
    assert client.call("histogram", value=False)["ok"]
    client.wait_for(lambda s: s["histogram"] is None)


@contextlib.contextmanager
def opened(xvfb: str, tmp_path: Path, *args: str) -> Iterator[HookClient]:
    """`fxlab open ARGS --paused --hook` in its own window; quit on the way out."""
    env = dict(os.environ, DISPLAY=xvfb)
    env.pop("WAYLAND_DISPLAY", None)
    hook = tmp_path / "hook"
    hook.mkdir()
    with open(tmp_path / "stderr.txt", "wb") as log:
        proc = subprocess.Popen([str(FXLAB), "open", *args, "--paused", "--hook", str(hook)],
                                env=env, stdout=log, stderr=subprocess.STDOUT, cwd=tmp_path)
        client = HookClient(hook, proc)
        try:
            yield client
        finally:
            quit_workbench(client, proc)


def test_the_suit_opens_on_layer_1_with_the_graph_wiring_in_the_passes_panel(xvfb: str, tmp_path: Path) -> None:
    with opened(xvfb, tmp_path, "suit", "--size", "128x128") as client:
        st = client.wait_for(lambda s: s["rendered_frames"] >= 1 and s["widgets"], timeout=60)
        groups = list(dict.fromkeys(st["widgets"].values()))  # in the order the panel drew them
        assert groups[:4] == ["Layer 1", "Layer 2", "Layer 3", "Lights"], groups
        drawn = set(st["widgets"])
        assert not drawn & {"envMap", "colorMap", "reflectMaskMap", "u_hdr"}  # bound by the graph: no widget
        assert {"envExposure", "baseColor", "reflectColor"} <= drawn


@pytest.mark.gl
def test_the_workbench_supersamples_with_ss(xvfb: str, tmp_path: Path, gl_ctx: Any) -> None:
    from fxlab.runtime.render import render_effect
    from fxlab.runtime.supersample import downsample

    with opened(xvfb, tmp_path, "lookdev", "--size", "64x64", "--ss", "4") as client:
        st = client.wait_for(lambda s: s["rendered_frames"] >= 1, timeout=60)
        assert st["render_size"] == [64, 64]
        shot = client.viewport("ss4-lookdev")
    assert shot.shape == (64, 64, 3)
    expected = np.flipud(downsample(render_effect("lookdev", size=(256, 256), ctx=gl_ctx).image, 4))[..., :3]
    plain = np.flipud(render_effect("lookdev", size=(64, 64), ctx=gl_ctx).image)[..., :3].astype(np.int16)
    assert np.abs(shot - expected.astype(np.int16)).max() <= 2  # the window's render, averaged down
    assert np.abs(shot - plain).max() > 20  # and not the plain one: the silhouette is smoothed


HDR_EFFECT = """name: hdr_out
description: "test: a float output with known values"
resources:
  output: {format: rgba16f}
passes:
  - name: fill
    fragment: fill.frag
    writes: [output]
"""
HDR_FRAG = """out vec4 fragColor;
uniform vec3 level = vec3(2.0, 0.5, 0.125);  // @range(0, 8)
void main() { fragColor = vec4(level, 1.0); }
"""


def test_an_hdr_output_is_shown_through_exposure_and_srgb_and_probed_linear(
        xvfb: str, tmp_path: Path, xdo: Callable[..., None]) -> None:
    effect = tmp_path / "hdr_out"
    effect.mkdir()
    (effect / "effect.yaml").write_text(HDR_EFFECT)
    (effect / "fill.frag").write_text(HDR_FRAG)
    run = tmp_path / "run"
    run.mkdir()
    with opened(xvfb, run, str(effect), "--size", "64x64") as client:
        st = client.wait_for(lambda s: s["rendered_frames"] >= 1 and s["image_rect"][2] > 0, timeout=60)
        x0, y0, x1, y1 = st["image_rect"]
        window = client.window("hdr-output")
        shown = window[int((y0 + y1) / 2), int((x0 + x1) / 2)].tolist()
        srgb = [round(255 * (1.055 * v ** (1 / 2.4) - 0.055)) for v in (0.5, 0.125)]
        assert max(abs(a - b) for a, b in zip(shown, [255, *srgb], strict=True)) <= 2, shown  # 2.0 clips to white
        wx, wy = st["window_pos"]
        xdo("mousemove", str(int(wx + (x0 + x1) / 2)), str(int(wy + (y0 + y1) / 2)))
        st = client.wait_for(lambda s: s["probe"] is not None)
        assert st["probe"]["value"][:3] == [2.0, 0.5, 0.125]  # the linear value, not the picture
