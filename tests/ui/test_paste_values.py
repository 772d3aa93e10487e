"""Open a sweep cell as a look (#23): the sweep page copies a cell's values as preset YAML; in
the workbench Ctrl+V (or "Paste values") applies them as unsaved edits, the image the sweep
rendered for that cell on screen; Undo drops them; a preset of another effect is refused."""

from __future__ import annotations

import contextlib
import html
import json
import os
import re
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from tests.ui.kit import FXLAB, HookClient, copy_effect, quit_workbench

pytestmark = pytest.mark.ui

OWNER = Path(__file__).with_name("clip_owner.py")


@contextlib.contextmanager
def clipboard(xvfb: str, text: str) -> Iterator[None]:
    """Another X client owns the clipboard with `text` while the block runs."""
    proc = subprocess.Popen([sys.executable, str(OWNER), "30"], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                            env=dict(os.environ, DISPLAY=xvfb), text=True)  # fmt: skip
    assert proc.stdin is not None and proc.stdout is not None
    proc.stdin.write(text)
    proc.stdin.close()
    assert proc.stdout.readline().strip() == "ready"
    try:
        yield
    finally:
        proc.terminate()
        proc.wait(timeout=10)


def _point(xdo: Callable[..., None], st: dict, rect: list[float], click: bool = False) -> None:
    wx, wy = st["window_pos"]
    x0, y0, x1, y1 = rect
    xdo("mousemove", str(int(wx + (x0 + x1) / 2)), str(int(wy + (y0 + y1) / 2)))
    time.sleep(0.2)  # the move is seen in a frame of its own: a click with it could read as a drag
    if click:
        xdo("click", "1")


def test_a_sweep_cell_pasted_into_the_workbench_shows_that_cell(tmp_path: Path, xvfb: str,
                                                               xdo: Callable[..., None]) -> None:  # fmt: skip
    effect = copy_effect(tmp_path / "fx")
    env = dict(os.environ, DISPLAY=xvfb, EGL_PLATFORM="surfaceless")
    env.pop("WAYLAND_DISPLAY", None)
    sweep = subprocess.run([str(FXLAB), "sweep", str(effect), "--vary", "keyIntensity=0.5,2.5", "--vary",
                            "rimPower=1,7", "--size", "64x36", "--out", str(tmp_path / "sw")],
                           capture_output=True, text=True, env=env, timeout=120)  # fmt: skip
    assert sweep.returncode == 0, sweep.stderr
    page = (tmp_path / "sw" / "index.html").read_text()
    copied = [html.unescape(t) for t in re.findall(r'data-preset="([^"]*)"', page)]  # what a click copies
    cells = json.loads((tmp_path / "sw" / "sweep.json").read_text())["cells"]
    assert len(copied) == 4 and cells[3]["values"] == {"keyIntensity": 2.5, "rimPower": 7.0}

    hook = tmp_path / "hook"
    hook.mkdir()
    with open(tmp_path / "stderr.txt", "wb") as log:
        proc = subprocess.Popen([str(FXLAB), "open", str(effect), "--size", "64x36", "--paused", "--hook", str(hook)],
                                env=env, stdout=log, stderr=subprocess.STDOUT, cwd=tmp_path)  # fmt: skip
    client = HookClient(hook, proc)
    try:
        st = client.wait_for(lambda s: s["rendered_frames"] >= 1 and s["rects"], timeout=60)
        before, before_camera = dict(st["values"]), dict(st["camera"])
        with clipboard(xvfb, copied[3]):
            _point(xdo, st, st["image_rect"])  # over the image, no text field active: keys reach the shortcuts
            xdo("key", "ctrl+v")
            st = client.wait_for(lambda s: s["values"]["rimPower"] == 7.0)
        assert st["values"]["keyIntensity"] == 2.5 and st["dirty"] and st["preset"] is None
        assert st["camera"] == before_camera  # the sweep's view, so its image can be compared
        assert any(e["text"].startswith("pasted from a sweep of uitest") for e in st["log"])
        cell = np.asarray(Image.open(tmp_path / "sw" / "images" / "0003.png").convert("RGB"), dtype=np.int16)
        shown = client.viewport("paste-cell-3")
        assert np.abs(shown - cell).max() <= 2  # the sweep's image of that cell is what the window shows
        assert client.call("undo")["ok"] and client.state()["values"] == before  # one undo step

        # the button, with values copied as bare JSON
        with clipboard(xvfb, '{"rimPower": 2.25, "wrap": 0.4}'):
            _point(xdo, st, st["preset_rects"]["paste"], click=True)
            st = client.wait_for(lambda s: s["values"]["rimPower"] == 2.25)
        assert st["values"]["wrap"] == 0.4 and st["values"]["keyIntensity"] == before["keyIntensity"]

        # a preset of another effect changes nothing and says why
        with clipboard(xvfb, "effect: iris\nversion: 1\nvalues:\n  rimPower: 5\n"):
            _point(xdo, st, st["image_rect"])
            xdo("key", "ctrl+v")
            st = client.wait_for(lambda s: any("paste values" in e["text"] and e["level"] == "error"
                                               for e in s["log"]))  # fmt: skip
        assert st["values"]["rimPower"] == 2.25 and proc.poll() is None
    finally:
        quit_workbench(client, proc)
    assert "Traceback" not in (tmp_path / "stderr.txt").read_text()
