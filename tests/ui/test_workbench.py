"""The workbench as a designer uses it: a real window under Xvfb, real mouse and keyboard input
(xdotool), real editor save patterns on disk, and screenshots of what the window shows.

The tests share one workbench process and run in order: each step starts from the state the
previous one left (a drag, a reload, a broken shader...), as a session at the desk would.
Screenshots are kept in /tmp/fxlab-ui-shots for a look by eye.
"""

from __future__ import annotations

import os
import subprocess
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from PIL import Image, ImageGrab

from tests.ui.kit import FXLAB, SHOTS, HookClient, copy_effect

pytestmark = pytest.mark.ui

Workbench = tuple[HookClient, Path]


def vim_save(path: Path, text: str) -> None:
    """Vim's default write: probe file 4913, rename to a backup, write anew, drop the backup."""
    probe = path.with_name("4913")
    probe.write_bytes(b"")
    probe.unlink()
    backup = path.with_name(path.name + "~")
    os.rename(path, backup)
    with open(path, "w") as f:
        f.write(text)
        f.flush()
        os.fsync(f.fileno())
    backup.unlink()


def jetbrains_save(path: Path, text: str) -> None:
    """JetBrains safe write: x___jb_tmp___ written, x -> x___jb_old___, tmp -> x, old deleted."""
    tmp = path.with_name(path.name + "___jb_tmp___")
    old = path.with_name(path.name + "___jb_old___")
    tmp.write_text(text)
    os.rename(path, old)
    os.rename(tmp, path)
    old.unlink()


def changed_fraction(a: np.ndarray, b: np.ndarray, threshold: int = 12) -> float:
    return float((np.abs(a - b).max(axis=2) > threshold).mean())


def image_region(window: np.ndarray, rect: list[float]) -> np.ndarray:
    x0, y0, x1, y1 = (int(round(v)) for v in rect)
    return window[y0 + 2:y1 - 2, x0 + 2:x1 - 2]


def test_opens_and_draws_the_effect(workbench: Workbench, xvfb: str) -> None:
    client, _ = workbench
    st = client.state()
    assert st["render_size"] == [320, 180] and st["passes"] == ["main"]
    assert {"baseColor", "specExponent", "rimScale", "albedoMap", "__filter__"} <= set(st["rects"])
    window = client.window("01-opened")
    view = image_region(window, st["image_rect"])
    assert view.std() > 20  # a lit ball over a gradient, not a flat fill
    out = client.viewport("01-output")
    assert out.shape == (180, 320, 3)
    centre = out[80:100, 150:170].mean(axis=(0, 1))
    assert centre[0] > centre[2] + 40  # the terracotta ball sits in the middle
    # The whole X screen, grabbed through Pillow's XCB support (no ImageMagick needed): the
    # window shows there at its position, as the workbench itself read it back.
    root = np.asarray(ImageGrab.grab(xdisplay=xvfb).convert("RGB")).astype(np.int16)
    Image.fromarray(root.astype(np.uint8)).save(SHOTS / "01-root.png")
    assert root.shape == (800, 1280, 3)
    wx, wy = (int(v) for v in st["window_pos"])
    h, w = window.shape[:2]
    assert changed_fraction(root[wy:wy + h, wx:wx + w], window.astype(np.int16)) < 0.2


def click(xdo: Callable[..., None], st: dict[str, Any], rect: list[float], fx: float = 0.5) -> None:
    wx, wy = st["window_pos"]
    x0, y0, x1, y1 = rect
    xdo("mousemove", str(int(wx + x0 + fx * (x1 - x0))), str(int(wy + (y0 + y1) / 2)))
    time.sleep(0.1)
    xdo("click", "1")


def test_dragging_a_slider_with_the_mouse_changes_the_image(workbench: Workbench, xdo: Callable[..., None]) -> None:
    client, _ = workbench
    st = client.state()
    assert "keyIntensity" not in st["rects"]  # below the fold of the parameters panel
    click(xdo, st, st["rects"]["__filter__"])  # the filter box brings it up
    xdo("type", "--delay", "30", "intensity")
    st = client.wait_for(lambda s: "keyIntensity" in s["rects"] and "rimScale" not in s["rects"])
    before = client.viewport("02-before-drag")
    x0, y0, x1, y1 = st["rects"]["keyIntensity"]
    wx, wy = st["window_pos"]
    y = int(wy + (y0 + y1) / 2)
    start_x, end_x = int(wx + x0 + 0.35 * (x1 - x0)), int(wx + x0 + 0.95 * (x1 - x0))
    xdo("mousemove", str(start_x), str(y))
    time.sleep(0.15)
    xdo("mousedown", "1")
    for k in range(1, 9):
        time.sleep(0.04)
        xdo("mousemove", str(start_x + (end_x - start_x) * k // 8), str(y))
    time.sleep(0.1)
    xdo("mouseup", "1")
    client.wait_for(lambda s: s["values"]["keyIntensity"] > 3.0 and s["can_undo"])
    after = client.viewport("02-after-drag")
    client.window("02-window-after-drag")
    assert changed_fraction(before, after) > 0.1
    assert after[60:120, 120:200].mean() > before[60:120, 120:200].mean() + 10  # a brighter key light
    dragged = client.state()["values"]["keyIntensity"]

    # one drag is one undo step: Ctrl+Z goes straight back to the default, Ctrl+Shift+Z redoes it
    click(xdo, st, st["image_rect"])  # leave the filter box so keys reach the shortcuts
    xdo("key", "ctrl+z")
    client.wait_for(lambda s: s["values"]["keyIntensity"] == pytest.approx(1.2))
    xdo("key", "ctrl+shift+z")
    client.wait_for(lambda s: s["values"]["keyIntensity"] == pytest.approx(dragged))

    click(xdo, st, st["rects"]["__filter__"])  # clear the filter again
    xdo("keydown", "ctrl")  # held as a hand holds it: xdotool's "ctrl+a" lets go of Ctrl first
    time.sleep(0.05)
    xdo("key", "a")
    time.sleep(0.05)
    xdo("keyup", "ctrl")
    xdo("key", "BackSpace")
    click(xdo, st, st["image_rect"])
    client.wait_for(lambda s: "rimScale" in s["rects"])


def test_a_vim_save_reloads_and_keeps_the_values(workbench: Workbench) -> None:
    client, effect = workbench
    frag = effect / "lookdev.frag"
    kept = client.state()["values"]["keyIntensity"]
    reloads = client.state()["reloads"]
    before = client.viewport("03-before-vim")
    vim_save(frag, frag.read_text().replace("fragColor = vec4(color, 1.0);", "fragColor = vec4(color.bgr, 1.0);"))
    st = client.wait_for(lambda s: s["reloads"] == reloads + 1)
    assert st["values"]["keyIntensity"] == kept
    assert any("lookdev.frag changed" in e["text"] for e in st["log"] if e["level"] == "reload")
    after = client.viewport("03-after-vim")
    centre_b, centre_a = before[80:100, 150:170].mean(axis=(0, 1)), after[80:100, 150:170].mean(axis=(0, 1))
    assert centre_a[2] > centre_a[0]  # red and blue swapped: the ball turned blue
    assert centre_b[0] == pytest.approx(centre_a[2], abs=3)
    assert client.state()["reloads"] == reloads + 1  # the save was one reload, not three


def test_a_jetbrains_save_of_an_include_reloads(workbench: Workbench) -> None:
    client, effect = workbench
    inc = effect / "common" / "lighting.glsl"
    reloads = client.state()["reloads"]
    before = client.viewport("04-before-jetbrains")
    text = inc.read_text()
    assert "float wrapDiffuse" in text
    jetbrains_save(inc, text.replace("float wrapDiffuse(", "float wrapDiffuseOld(").replace(
        "#endif", "float wrapDiffuse(vec3 N, vec3 L, float w) { return 0.1; }\n#endif", 1))
    st = client.wait_for(lambda s: s["reloads"] == reloads + 1)
    assert any("common/lighting.glsl changed (pass main)" in e["text"] for e in st["log"])
    after = client.viewport("04-after-jetbrains")
    assert changed_fraction(before, after) > 0.04  # the material ball: about 8% of the frame on its stage
    client.window("04-window-after-jetbrains")


def test_a_broken_edit_keeps_the_last_image_and_logs_file_line(workbench: Workbench) -> None:
    client, effect = workbench
    frag = effect / "lookdev.frag"
    good_text = frag.read_text()
    before = client.viewport("05-before-break")
    lines = good_text.splitlines()
    broken_line = next(i for i, ln in enumerate(lines, 1) if "vec3 V = -dir;" in ln)
    vim_save(frag, good_text.replace("vec3 V = -dir;", "vec3 V = -viewDirection;"))  # undeclared
    st = client.wait_for(lambda s: s["broken"])
    errors = [e for e in st["log"] if e["level"] == "error" and e["location"]]
    assert errors and {e["location"] for e in errors} == {f"lookdev.frag:{broken_line}"}, errors
    assert any("viewDirection" in e["text"] and "undeclared" in e["text"] for e in errors)
    assert any(e.startswith(f"lookdev.frag:{broken_line}:") for e in st["errors"])
    window = client.window("05-window-broken")
    after = client.viewport("05-after-break")
    assert np.array_equal(before, after)  # the last good image stays
    assert image_region(window, st["image_rect"]).std() > 20

    vim_save(frag, good_text)  # fixed again
    st = client.wait_for(lambda s: not s["broken"])
    assert st["errors"] == [] and st["last_reload"]["ok"]
    assert np.array_equal(client.viewport("05-after-fix"), before)
    client.window("05-window-fixed")


def test_a_new_uniform_gets_its_widget_at_once(workbench: Workbench) -> None:
    client, effect = workbench
    frag = effect / "lookdev.frag"
    text = frag.read_text()
    jetbrains_save(frag, text.replace("uniform float ballRadius = 1.0;",
                                      "uniform float exposure = 1.0;  // @range(0, 4) @group(\"Lights\")\n"
                                      "uniform float ballRadius = 1.0;").replace(
        "fragColor = vec4(color.bgr, 1.0);", "fragColor = vec4(color.bgr * exposure, 1.0);"))
    st = client.wait_for(lambda s: "exposure" in s["widgets"])
    assert st["widgets"]["exposure"] == "Lights" and st["values"]["exposure"] == 1.0
    before = client.viewport("06-exposure-1")
    assert client.call("set", name="exposure", value=0.25)["changed"]
    client.wait_for(lambda s: s["values"]["exposure"] == 0.25)
    assert client.viewport("06-exposure-quarter").mean() < before.mean() - 10


def test_saving_a_preset_is_not_a_reload_but_an_outside_edit_is(workbench: Workbench) -> None:
    client, effect = workbench
    assert client.call("load_preset", name="warm")["ok"]
    st = client.wait_for(lambda s: s["preset"] == "warm" and not s["dirty"])
    assert st["values"]["keyIntensity"] == 1.6
    client.call("set", name="rimPower", value=3.0)
    assert client.state()["dirty"]
    reloads, log_len = st["reloads"], len(client.state()["log"])
    saved = client.call("save_preset")
    assert saved["ok"] and Path(saved["path"]) == (effect / "presets" / "warm.yaml")
    time.sleep(0.5)  # the watcher sees fxlab's own write and must stay quiet
    st = client.state()
    assert not st["dirty"] and st["reloads"] == reloads
    assert not any("changed on disk" in e["text"] for e in st["log"][log_len - 80:])
    preset = effect / "presets" / "warm.yaml"
    vim_save(preset, preset.read_text().replace("rimPower: 3.0", "rimPower: 6.5"))
    client.wait_for(lambda s: s["values"]["rimPower"] == 6.5)


def test_a_texture_slot_picks_a_file_and_follows_it_on_disk(workbench: Workbench, xdo: Callable[..., None]) -> None:
    client, effect = workbench
    green = effect / "textures" / "green.png"
    Image.new("RGB", (16, 16), (40, 220, 60)).save(green)
    for name, value in (("mapAmount", 1.0), ("exposure", 1.0)):  # albedo = base colour x map, full brightness
        assert client.call("set", name=name, value=value)["ok"]
    st = client.state()
    before = client.viewport("09-before-pick")
    click(xdo, st, st["rects"]["albedoMap"])  # the path button opens the picker
    st = client.wait_for(lambda s: "green.png" in s["picker"])
    client.window("09-picker")
    # the entries are reported where they show, not where the modal's hidden first frame had them
    assert client.wait_for(lambda s: s["frame"] >= st["frame"] + 2)["picker"] == st["picker"]
    click(xdo, st, st["picker"]["green.png"])
    client.wait_for(lambda s: s["values"]["albedoMap"] == "textures/green.png")
    after = client.viewport("09-after-pick")
    ball = (slice(70, 110), slice(130, 190))
    assert changed_fraction(before[ball], after[ball], 20) > 0.5  # the checker is gone from the ball
    assert after[ball].std(axis=(0, 1)).max() < before[ball].std(axis=(0, 1)).max()  # a flat map now
    Image.new("RGB", (16, 16), (230, 40, 200)).save(green)  # repainted in another program
    client.wait_for(lambda s: any("textures/green.png changed (texture)" in e["text"] for e in s["log"]))
    assert changed_fraction(after[ball], client.viewport("09-after-repaint")[ball], 20) > 0.5


def test_f12_saves_the_output_at_render_resolution(workbench: Workbench, xdo: Callable[..., None]) -> None:
    client, effect = workbench
    st = client.state()
    click(xdo, st, st["image_rect"])  # keys reach the shortcuts, not a text field
    xdo("key", "F12")
    st = client.wait_for(lambda s: any(e["text"].startswith("screenshot out/") for e in s["log"]))
    line = next(e["text"] for e in reversed(st["log"]) if e["text"].startswith("screenshot out/"))
    path = effect.parent / line.split()[1]  # the workbench runs in the folder above the effect
    shot = np.asarray(Image.open(path).convert("RGB"), dtype=np.int16)
    assert shot.shape == (180, 320, 3) and line.endswith("(320x180)")
    assert np.array_equal(shot, client.viewport("11-after-f12"))
    reply = client.call("set", name="wrap", value="not a number")  # a bad value is refused, not fatal
    assert not reply["ok"] and "expected float" in reply["error"]
    assert client.state()["values"]["wrap"] == st["values"]["wrap"]


def test_orbiting_with_the_mouse_and_resizing_the_window(workbench: Workbench, xdo: Callable[..., None]) -> None:
    client, _ = workbench
    st = client.state()
    before = client.viewport("08-before-orbit")
    x0, y0, x1, y1 = st["image_rect"]
    wx, wy = st["window_pos"]
    cx, cy = int(wx + (x0 + x1) / 2), int(wy + (y0 + y1) / 2)
    xdo("mousemove", str(cx), str(cy))
    time.sleep(0.1)
    xdo("mousedown", "1")
    for k in range(1, 7):
        time.sleep(0.04)
        xdo("mousemove", str(cx + 25 * k), str(cy))
    xdo("mouseup", "1")
    yaw = st["camera"]["yaw"]
    st = client.wait_for(lambda s: abs((s["camera"]["yaw"] - yaw + 180) % 360 - 180) > 30)  # 150 px at 0.35 deg/px
    after = client.viewport("08-after-orbit")
    assert changed_fraction(before, after) > 0.02  # the checker pattern and the highlight turned
    xdo("search", "--name", "^fxlab - uitest$", "windowsize", "%@", "900", "620")
    st = client.wait_for(lambda s: s["window_size"] == [900, 620] and s["image_rect"][2] <= 900)
    assert st["render_size"] == [320, 180]  # the render resolution does not follow the window
    x0, y0, x1, y1 = st["image_rect"]
    assert x1 <= 900 and y1 <= 620 and (x1 - x0) / (y1 - y0) == pytest.approx(320 / 180, rel=0.01)
    client.window("08-window-resized")
    assert np.array_equal(client.viewport("08-after-resize"), after)
    xdo("search", "--name", "^fxlab - uitest$", "windowsize", "%@", "1280", "800")
    client.wait_for(lambda s: s["window_size"] == [1280, 800])


def test_screenshot_flags_of_the_console_script(xvfb: str, tmp_path: Path) -> None:
    effect = copy_effect(tmp_path / "fx", "flagtest")
    shot = tmp_path / "window.png"
    env = dict(os.environ, DISPLAY=xvfb)
    out = subprocess.run([str(FXLAB), "open", str(effect), "--preset", "warm", "--size", "256x144", "--paused",
                          "--screenshot-after", "1.0", "--screenshot-path", str(shot), "--quit-after", "1.5"],
                         env=env, capture_output=True, text=True, timeout=60, cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    image = np.asarray(Image.open(shot).convert("RGB"))
    assert image.shape == (800, 1280, 3) and image.std() > 20
    Image.fromarray(image).save(SHOTS / "07-flags.png")


def test_open_without_a_display_says_what_to_do(tmp_path: Path) -> None:
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    out = subprocess.run([str(FXLAB), "open", "lookdev"], env=env, capture_output=True, text=True, timeout=60)
    assert out.returncode == 2
    assert "no display" in out.stderr and "xvfb-run" in out.stderr and "Traceback" not in out.stderr
