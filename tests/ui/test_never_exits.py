"""The workbench never exits on an error and never loses unsaved edits (#17.4): a reload that
raises something no handler expects, F12 into an unwritable folder and a refused save are
log lines with the window still up; a workbench that is stopped keeps its unsaved values in a
recovery preset that the next `fxlab open` offers and `--recover` brings back."""

from __future__ import annotations

import contextlib
import os
import signal
import subprocess
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest

from tests.ui.kit import FXLAB, HookClient, copy_effect

pytestmark = pytest.mark.ui


class Bench:
    def __init__(self, base: Path, xvfb: str, effect: Path, *extra: str, env: dict[str, str] | None = None) -> None:
        self.hook = base / f"hook{len(list(base.glob('hook*')))}"
        self.hook.mkdir()
        self.err = self.hook / "stderr.txt"
        full = dict(os.environ, DISPLAY=xvfb, XDG_STATE_HOME=str(base / "state"), **(env or {}))
        full.pop("WAYLAND_DISPLAY", None)
        with open(self.err, "wb") as log:
            self.proc = subprocess.Popen([str(FXLAB), "open", str(effect), "--size", "64x36", "--paused",
                                          "--hook", str(self.hook), *extra], env=full, stdout=log,
                                         stderr=subprocess.STDOUT, cwd=base)  # fmt: skip
        self.client = HookClient(self.hook, self.proc)
        self.client.wait_for(lambda s: s["rendered_frames"] >= 1 and s["rects"], timeout=60)

    def errors_logged(self) -> list[str]:
        return [e["text"] for e in self.client.state()["log"] if e["level"] == "error"]

    def stop(self) -> None:
        if self.proc.poll() is None:
            with contextlib.suppress(AssertionError):
                self.client.call("quit", timeout=5)
            try:
                self.proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.proc.kill()


@pytest.fixture
def base(tmp_path: Path) -> Iterator[Path]:
    yield tmp_path


def test_unexpected_errors_are_log_lines_and_the_window_stays(base: Path, xvfb: str,
                                                             xdo: Callable[..., None]) -> None:
    effect = copy_effect(base / "fx")
    # With the depth limit raised past what Python's recursion allows, a 600-file include chain
    # raises RecursionError, an exception no reload handler names.
    bench = Bench(base, xvfb, effect, env={"FXLAB_MAX_INCLUDE_DEPTH": "100000"})
    try:
        client = bench.client
        for i in range(600):
            (effect / f"c{i}.glsl").write_text(f'#include "c{i + 1}.glsl"\n')
        (effect / "c600.glsl").write_text("// end\n")
        frag = effect / "lookdev.frag"
        frag.write_text(frag.read_text().replace("void main", '#include "c0.glsl"\nvoid main', 1))
        st = client.wait_for(lambda s: s["broken"] and any("RecursionError" in e for e in s["errors"]), timeout=30)
        assert bench.proc.poll() is None and st["rendered_frames"] >= 1

        # F12 with the screenshot folder blocked by a file: a log line, not an exit
        (base / "out").write_text("not a folder")
        click_at = client.state()
        wx, wy = click_at["window_pos"]
        x0, y0, x1, y1 = click_at["image_rect"]
        xdo("mousemove", str(int(wx + (x0 + x1) / 2)), str(int(wy + (y0 + y1) / 2)))
        xdo("click", "1")
        xdo("key", "F12")
        client.wait_for(lambda s: any(e["text"].startswith("screenshot failed") for e in s["log"]), timeout=15)
        assert any("is a file, not a folder" in e for e in bench.errors_logged())

        # a save onto a read-only preset: refused with a message, edits kept
        assert client.call("load_preset", name="warm")["ok"]
        assert client.call("set", name="keyIntensity", value=2.5)["ok"]
        (effect / "presets" / "warm.yaml").chmod(0o444)
        assert not client.call("save_preset")["ok"]
        assert any("read-only" in e for e in bench.errors_logged())
        st = client.state()
        assert bench.proc.poll() is None and st["dirty"] and st["values"]["keyIntensity"] == 2.5
    finally:
        bench.stop()
    assert bench.proc.returncode == 0, bench.err.read_text()
    assert "Traceback" not in bench.err.read_text()


def test_a_stopped_workbench_keeps_its_edits_for_the_next_open(base: Path, xvfb: str) -> None:
    effect = copy_effect(base / "fx")
    first = Bench(base, xvfb, effect, "--preset", "warm")
    try:
        assert first.client.call("set", name="keyIntensity", value=2.75)["ok"]
        assert first.client.call("set", name="rimPower", value=3.5)["ok"]
        first.client.wait_for(lambda s: s["dirty"])
        first.proc.send_signal(signal.SIGTERM)
        assert first.proc.wait(timeout=20) == 128 + signal.SIGTERM
    finally:
        first.stop()
    said = first.err.read_text()
    assert "unsaved values were kept in" in said and "--recover" in said and "Traceback" not in said
    kept = list((base / "state" / "fxlab" / "recovery").glob("uitest-*.yaml"))
    assert len(kept) == 1 and "keyIntensity: 2.75" in kept[0].read_text()

    offered = Bench(base, xvfb, effect)
    try:
        st = offered.client.state()
        assert any("ended with unsaved values" in e["text"] and "--recover" in e["text"] for e in st["log"])
        assert st["values"]["keyIntensity"] != 2.75  # offered, not applied
    finally:
        offered.stop()
    assert "--recover" in offered.err.read_text() and kept[0].exists()

    back = Bench(base, xvfb, effect, "--recover")
    try:
        st = back.client.state()
        assert st["values"]["keyIntensity"] == 2.75 and st["values"]["rimPower"] == 3.5
        assert st["preset"] == "warm" and st["dirty"] and st["can_undo"]  # unsaved edits of warm again
        assert not kept[0].exists()
    finally:
        back.stop()
