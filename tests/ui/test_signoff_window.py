"""Sign-off tools in the real window, on one workbench process (one launch keeps the suite fast):
preset thumbnails, the A/B wipe and side by side, camera views and the turntable, the @direction
gizmo, switching effects (a broken shader, a broken effect.yaml, the recent list), jump to editor,
and the HDR view (tone maps, false colour, channels, scopes, EXR, the @hdr colour).

Input is real X input from xdotool on the widgets the window reports; results are read from the
window's pixels, the files it writes, and its state. The tests share the process and run in order.
"""

from __future__ import annotations

import json
import math
import os
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from PIL import Image

from fxlab import imageio
from fxlab.params.direction import from_angles
from tests.ui.kit import HookClient
from tests.ui.test_compare import click, opened

pytestmark = pytest.mark.ui

Bench = tuple[HookClient, Path]
EFFECT = """name: NAME
passes:
  - name: fill
    fragment: fill.frag
    writes: [output]
"""
LOOKS = """out vec4 fragColor;
uniform vec3 level = vec3(0.5, 0.5, 0.5);  // @color
uniform vec3 sunDir = vec3(0.0, 0.0, 1.0);  // @direction
void main() { fragColor = vec4(level + 0.0 * sunDir, 1.0); }
"""
BROKEN = """out vec4 fragColor;
uniform vec3 level = vec3(1.0, 0.0, 0.0);  // @color
void main() { fragColor = vec4(no_such_value, 1.0); }
"""
HDR_EFFECT = """name: hdr_view
resources:
  output: {format: rgba16f}
passes:
  - name: fill
    fragment: fill.frag
    writes: [output]
"""
HDR_FRAG = """out vec4 fragColor;
uniform vec3 level = vec3(3.0, 0.75, 0.0625);  // @color @hdr(8)
void main() { fragColor = vec4(level, 1.0); }
"""
HDR_LEVEL = (3.0, 0.75, 0.0625)
RED, GREEN, BLUE = [255, 0, 0], [0, 255, 0], [0, 0, 255]


def _write(path: Path, text: str) -> None:
    """Write as editors do (a whole new file moved into place), so no half-written file is ever read."""
    tmp = path.with_name(f".{path.name}.part")
    tmp.write_text(text)
    os.replace(tmp, path)


def _effect(root: Path, name: str, yaml: str, frag: str) -> Path:
    (root / name).mkdir(parents=True)
    (root / name / "effect.yaml").write_text(yaml.replace("NAME", name))
    (root / name / "fill.frag").write_text(frag)
    return root / name


def _preset(folder: Path, name: str, rgb: list[float]) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    _write(folder / f"{name}.yaml", f"effect: looks\nversion: 1\nvalues:\n  level: {rgb}\n")


@pytest.fixture(scope="module")
def bench(xvfb: str, tmp_path_factory: pytest.TempPathFactory) -> Iterator[Bench]:
    """`fxlab open looks` in a project folder (its effects/ holds looks, cracked, badyaml, hdr_view),
    with $EDITOR a script that records its arguments."""
    root = tmp_path_factory.mktemp("signoff")
    effects = root / "effects"
    looks = _effect(effects, "looks", EFFECT, LOOKS)
    _preset(looks / "presets", "red", [1.0, 0.0, 0.0])
    _preset(looks / "presets", "blue", [0.0, 0.0, 1.0])
    _effect(effects, "cracked", EFFECT, BROKEN)
    _effect(effects, "badyaml", "name: badyaml\npasses: [oops\n", LOOKS)
    _effect(effects, "hdr_view", HDR_EFFECT, HDR_FRAG)
    editor = root / "fake-editor"
    script = f'import json, sys; json.dump(sys.argv[1:], open("{root / "editor-args.json"}", "w"))'
    editor.write_text(f"#!/bin/sh\nexec python3 -c '{script}' \"$@\"\n")
    editor.chmod(0o755)
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("EDITOR", str(editor))
        mp.delenv("VISUAL", raising=False)
        with opened(xvfb, root, "looks", "--size", "64x64") as client:
            mp.undo()
            client.wait_for(lambda s: s["rendered_frames"] >= 1 and "button" in s["effect_rects"], timeout=60)
            yield client, root


def _pixels(client: HookClient | np.ndarray, name: str, rect: list[float], *fractions: float) -> list[list[int]]:
    """Window pixels across the middle of `rect` (a fresh window read, or a window already read)."""
    x0, y0, x1, y1 = rect
    window = client if isinstance(client, np.ndarray) else client.window(name)
    return [[int(v) for v in window[int((y0 + y1) / 2), int(x0 + f * (x1 - x0))]] for f in fractions]


def _settled(client: HookClient) -> dict[str, Any]:
    time.sleep(0.25)  # a frame or two for the window to draw what the state says
    return client.state()


def test_each_preset_gets_a_thumbnail_rendered_once_per_content(bench: Bench) -> None:
    client, root = bench
    st = client.wait_for(lambda s: set(s["thumbnails"]) == {"red", "blue"}, timeout=30)
    assert st["thumbnail_renders"] == 2
    st = _settled(client)
    window = client.window("thumbs")
    assert _pixels(window, "", st["thumbnail_rects"]["red"], 0.5) == [RED]
    assert _pixels(window, "", st["thumbnail_rects"]["blue"], 0.5) == [BLUE]
    assert np.abs(np.array(_pixels(window, "", st["image_rect"], 0.5)[0]) - 128).max() <= 1  # the defaults
    first = st["thumbnails"]["blue"]
    time.sleep(0.3)
    assert client.state()["thumbnail_renders"] == 2  # nothing is rendered twice
    _preset(root / "effects" / "looks" / "presets", "blue", [0.0, 1.0, 0.0])  # the file changes
    client.wait_for(lambda s: s["thumbnails"].get("blue") not in (None, first), timeout=20)
    st = _settled(client)
    assert st["thumbnail_renders"] == 3
    assert _pixels(client, "thumbs-changed", st["thumbnail_rects"]["blue"], 0.5) == [GREEN]


def test_the_wipe_shows_a_left_and_b_right_of_its_split(bench: Bench, xdo: Callable[..., None]) -> None:
    client, _ = bench
    assert client.call("set", name="level", value=[1.0, 0.0, 0.0])["ok"]  # A red
    st = client.state()
    click(xdo, st, st["preset_rects"]["slot:B"])
    client.wait_for(lambda s: s["active_slot"] == "B")
    assert client.call("set", name="level", value=[0.0, 0.0, 1.0])["ok"]  # B blue
    click(xdo, st, st["compare"]["rects"]["mode:wipe"])
    client.wait_for(lambda s: s["compare"]["showing"] and s["compare"]["mode"] == "wipe")
    st = _settled(client)
    assert _pixels(client, "wipe-half", st["image_rect"], 0.25, 0.75) == [RED, BLUE]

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
    st = _settled(client)
    assert _pixels(client, "wipe-moved", st["image_rect"], 0.7, 0.9) == [RED, BLUE]

    click(xdo, st, st["compare"]["rects"]["mode:side by side"])
    client.wait_for(lambda s: s["compare"]["mode"] == "side by side")
    st = _settled(client)
    x0, y0, x1, y1 = st["image_rect"]
    assert abs((x1 - x0) - 2 * (y1 - y0)) <= 2  # two square images
    assert _pixels(client, "side-by-side", st["image_rect"], 0.25, 0.75) == [RED, BLUE]
    click(xdo, st, st["preset_rects"]["slot:A"])  # editing A now: A still left, B still right
    client.wait_for(lambda s: s["active_slot"] == "A" and s["values"]["level"] == [1.0, 0.0, 0.0])
    st = _settled(client)
    assert _pixels(client, "side-by-side-a", st["image_rect"], 0.25, 0.75) == [RED, BLUE]
    click(xdo, st, st["compare"]["rects"]["mode:off"])
    client.wait_for(lambda s: s["compare"]["mode"] == "off")


def test_a_stored_view_comes_back_and_the_turntable_orbits(bench: Bench, xdo: Callable[..., None]) -> None:
    client, root = bench
    st = client.state()
    assert client.call("camera", yaw=-45.0, pitch=20.0, distance=4.0)["ok"]
    click(xdo, st, st["camera_rects"]["views"])
    st = client.wait_for(lambda s: "name" in s["camera_rects"])
    click(xdo, st, st["camera_rects"]["name"])
    client.wait_for(lambda s: s["want_text_input"])
    xdo("type", "front")
    click(xdo, st, st["camera_rects"]["store"])
    st = client.wait_for(lambda s: "front" in s["views"])
    assert st["views"]["front"]["yaw"] == -45.0 and st["views"]["front"]["distance"] == 4.0
    saved = json.loads((root / "presets" / "looks" / "views.json").read_text())  # the project's presets folder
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


def test_dragging_the_direction_gizmo_turns_the_direction(bench: Bench, xdo: Callable[..., None]) -> None:
    client, _ = bench
    st = client.wait_for(lambda s: "sunDir" in s["gizmo_rects"])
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


def _choose(client: HookClient, xdo: Callable[..., None], key: str) -> None:
    st = client.state()
    click(xdo, st, st["effect_rects"]["button"])
    st = client.wait_for(lambda s: key in s["effect_rects"])
    click(xdo, st, st["effect_rects"][key])


def test_the_effect_menu_survives_broken_effects_and_errors_jump_to_the_editor(
        bench: Bench, xdo: Callable[..., None]) -> None:
    client, root = bench
    _choose(client, xdo, "effect:cracked")
    st = client.wait_for(lambda s: s["effect"] == "cracked" and s["log_rects"], timeout=30)
    assert st["broken"] and any("no_such_value" in e for e in st["errors"])  # open, with its errors
    click(xdo, st, next(iter(st["log_rects"].values())))  # the error's edit button
    record = root / "editor-args.json"
    deadline = time.monotonic() + 10
    while not record.exists() and time.monotonic() < deadline:
        time.sleep(0.05)
    assert json.loads(record.read_text()) == ["+3", str(root / "effects" / "cracked" / "fill.frag")]

    _choose(client, xdo, "effect:badyaml")
    st = client.wait_for(lambda s: any("cannot switch to badyaml" in e["text"] for e in s["log"]), timeout=30)
    assert st["effect"] == "cracked"  # the window stays on the effect it had
    _choose(client, xdo, "recent:looks")
    st = client.wait_for(lambda s: s["effect"] == "looks" and s["rendered_frames"] >= 1, timeout=30)
    assert not st["broken"]


def _srgb(v: float) -> float:
    v = min(max(v, 0.0), 1.0)
    return 12.92 * v if v <= 0.0031308 else 1.055 * v ** (1 / 2.4) - 0.055


def _aces(x: float) -> float:
    return min(x * (2.51 * x + 0.03) / (x * (2.43 * x + 0.59) + 0.14), 1.0)


def test_the_hdr_view_tone_maps_false_colours_scopes_and_exports(bench: Bench, xdo: Callable[..., None]) -> None:
    client, root = bench
    _choose(client, xdo, "effect:hdr_view")
    st = client.wait_for(lambda s: s["effect"] == "hdr_view" and "tonemap:aces" in s["view_rects"], timeout=30)
    click(xdo, st, st["view_rects"]["tonemap:aces"])
    client.wait_for(lambda s: s["view"]["tonemap"] == "aces")
    aces = [round(255 * _srgb(_aces(v))) for v in HDR_LEVEL]
    st = _settled(client)
    shown = _pixels(client, "hdr-aces", st["image_rect"], 0.5)[0]
    assert max(abs(a - b) for a, b in zip(shown, aces, strict=True)) <= 2
    click(xdo, st, st["image_rect"])  # keys to the shortcuts
    xdo("key", "F12")  # the screenshot goes through the same view transform
    shots = client.wait_for(lambda s: any("screenshot out" in e["text"] for e in s["log"]))
    path = next(e["text"] for e in reversed(shots["log"]) if "screenshot out" in e["text"]).split()[1]
    assert np.asarray(Image.open(root / path).convert("RGB"))[32, 32].tolist() == aces

    click(xdo, st, st["view_rects"]["save_exr"])  # the linear values, not the picture
    shots = client.wait_for(lambda s: any(".exr" in e["text"] for e in s["log"]))
    path = next(e["text"] for e in reversed(shots["log"]) if ".exr" in e["text"]).split()[1]
    linear = imageio.load_exr(root / path)
    assert linear.shape == (64, 64, 4) and linear[32, 32, :3].tolist() == list(HDR_LEVEL)

    click(xdo, st, st["view_rects"]["tonemap:clamp"])
    click(xdo, st, st["view_rects"]["false_colour"])
    client.wait_for(lambda s: s["view"]["false_colour"] and s["view"]["tonemap"] == "clamp")
    st = _settled(client)
    assert _pixels(client, "hdr-false", st["image_rect"], 0.5) == [RED]  # 3.0 clips
    click(xdo, st, st["view_rects"]["false_colour"])
    click(xdo, st, st["view_rects"]["channel:G"])
    click(xdo, st, st["view_rects"]["scope:waveform"])
    client.wait_for(lambda s: s["channel"] == "green" and not s["view"]["false_colour"] and s["waveform"])
    st = _settled(client)
    grey = round(255 * _srgb(0.75))
    assert all(abs(c - grey) <= 2 for c in _pixels(client, "hdr-green", st["image_rect"], 0.5)[0])
    counts = np.array(st["waveform"])
    assert counts.shape == (64, 64) and counts[int(grey / 255 * 64)].tolist() == [64] * 64
    assert counts.sum() == 64 * 64
    click(xdo, st, st["view_rects"]["channel:RGB"])
    click(xdo, st, st["view_rects"]["scope:parade"])
    click(xdo, st, st["view_rects"]["scope:rgb histogram"])
    st = client.wait_for(lambda s: s["channel"] == "rgb" and s["parade"] is not None
                         and s["rgb_histogram"] is not None)
    codes = [round(255 * _srgb(min(v, 1.0))) for v in HDR_LEVEL]  # the picture: clamp, sRGB
    for wf, code in zip(st["parade"], codes, strict=True):
        assert np.array(wf)[min(int(code / 255 * 64), 63)].tolist() == [64] * 64  # every column at its code
    for channel, code in zip(("red", "green", "blue"), codes, strict=True):
        hist = st["rgb_histogram"][channel]
        assert hist[min(int(code / 255 * 64), 63)] == 64 * 64 == sum(hist)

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
    assert st["values"]["level"] == pytest.approx([v * 2 / 3 for v in HDR_LEVEL], abs=1e-4)
