"""The last resort (#17.4): a workbench stopped by a signal or by an error escaping its frame
loop keeps its unsaved values and view in a recovery preset in the state folder (never in
the effect); the next `fxlab open` offers them, `--recover` brings them back, a clean exit
after that or `--discard-recovery` removes the file."""

from __future__ import annotations

import os
import signal
import subprocess
from pathlib import Path

import numpy as np
import pytest

from tests.ui.kit import FXLAB, HookClient, copy_effect, quit_workbench

pytestmark = pytest.mark.ui


class Bench:
    def __init__(self, base: Path, xvfb: str, effect: Path, *extra: str) -> None:
        self.hook = base / f"hook{len(list(base.glob('hook*')))}"
        self.hook.mkdir()
        self.err = self.hook / "stderr.txt"
        env = dict(os.environ, DISPLAY=xvfb, XDG_STATE_HOME=str(base / "state"))
        env.pop("WAYLAND_DISPLAY", None)
        with open(self.err, "wb") as log:
            self.proc = subprocess.Popen([str(FXLAB), "open", str(effect), "--size", "64x36", "--paused",
                                          "--hook", str(self.hook), *extra], env=env, stdout=log,
                                         stderr=subprocess.STDOUT, cwd=base)  # fmt: skip
        self.client = HookClient(self.hook, self.proc)
        self.client.wait_for(lambda s: s["rendered_frames"] >= 1 and s["rects"], timeout=60)

    def said(self) -> str:
        return self.err.read_text(errors="replace")

    def stop(self) -> int:
        if self.proc.poll() is None:
            quit_workbench(self.client, self.proc)
        return self.proc.wait()


def _effect_files(effect: Path) -> dict[str, bytes]:
    return {str(p.relative_to(effect)): p.read_bytes() for p in sorted(effect.rglob("*")) if p.is_file()}


def _kept(base: Path) -> list[Path]:
    return sorted((base / "state" / "fxlab" / "recovery").glob("uitest-*.yaml"))


def test_sigterm_keeps_the_edits_and_the_next_open_offers_and_recovers_them(tmp_path: Path, xvfb: str) -> None:
    effect = copy_effect(tmp_path / "fx")
    before = _effect_files(effect)
    first = Bench(tmp_path, xvfb, effect, "--preset", "warm")
    try:
        c = first.client
        assert c.call("set", name="keyIntensity", value=2.75)["ok"]
        assert c.call("set", name="baseColor", value=[0.1, 0.8, 0.3])["ok"]
        assert c.call("camera", yaw=41.5, pitch=12.0)["ok"]
        edited = c.wait_for(lambda s: s["dirty"] and s["camera"]["yaw"] == 41.5)
        shot_edited = c.viewport("recovery-edited")
        first.proc.send_signal(signal.SIGTERM)
        assert first.proc.wait(timeout=20) == 128 + signal.SIGTERM
    finally:
        first.stop()
    said = first.said()
    assert "stopped by SIGTERM" in said and "unsaved values were kept in" in said and "--recover" in said
    assert "Traceback" not in said
    kept = _kept(tmp_path)
    assert len(kept) == 1
    text = kept[0].read_text()
    assert "keyIntensity: 2.75" in text and "yaw: 41.5" in text and "unsaved edits of preset warm" in text
    assert _effect_files(effect) == before  # nothing written into the effect

    offered = Bench(tmp_path, xvfb, effect)
    try:
        st = offered.client.state()
        assert any("ended with unsaved values" in e["text"] and "--recover" in e["text"] for e in st["log"])
        assert st["values"]["keyIntensity"] != 2.75 and st["preset"] is None  # offered, not applied
    finally:
        assert offered.stop() == 0
    assert "--recover brings them back" in offered.said().replace("`", "") and kept[0].exists()

    back = Bench(tmp_path, xvfb, effect, "--recover")
    try:
        c = back.client
        st = c.state()
        assert st["values"]["keyIntensity"] == 2.75 and st["values"]["baseColor"] == [0.1, 0.8, 0.3]
        assert st["preset"] == "warm" and st["dirty"] and st["can_undo"]  # unsaved edits of warm again
        assert st["camera"]["yaw"] == pytest.approx(41.5) and st["camera"]["pitch"] == pytest.approx(12.0)
        assert any(e["text"].startswith("recovered the unsaved values") for e in st["log"])
        assert np.array_equal(c.viewport("recovery-recovered"), shot_edited)  # the same image as before the kill
        assert edited["values"] == st["values"]
        assert kept[0].exists()  # kept until this session ends well
    finally:
        assert back.stop() == 0
    assert not kept[0].exists()  # a clean exit after recovering removes it


def test_an_error_escaping_the_frame_loop_keeps_the_edits_and_discard_removes_them(tmp_path: Path,
                                                                                  xvfb: str) -> None:
    effect = copy_effect(tmp_path / "fx")
    bench = Bench(tmp_path, xvfb, effect)
    try:
        c = bench.client
        assert c.call("set", name="rimPower", value=3.25)["ok"]
        c.wait_for(lambda s: s["dirty"])
        assert c.call("fault", message="boom in the frame loop")["ok"]
        assert bench.proc.wait(timeout=20) == 1
    finally:
        bench.stop()
    said = bench.said()
    assert "RuntimeError: boom in the frame loop" in said and "please report it" in said
    assert "unsaved values were kept in" in said
    kept = _kept(tmp_path)
    assert len(kept) == 1 and "rimPower: 3.25" in kept[0].read_text()
    assert "unsaved edits of the defaults" in kept[0].read_text()

    env = dict(os.environ, DISPLAY=xvfb, XDG_STATE_HOME=str(tmp_path / "state"))
    done = subprocess.run([str(FXLAB), "open", str(effect), "--size", "64x36", "--paused", "--discard-recovery",
                           "--quit-after", "0"], env=env, capture_output=True, text=True, timeout=60)  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert "removed the recovery file" in done.stderr and not kept[0].exists()


def test_ctrl_c_without_unsaved_edits_writes_nothing(tmp_path: Path, xvfb: str) -> None:
    effect = copy_effect(tmp_path / "fx")
    bench = Bench(tmp_path, xvfb, effect)
    try:
        bench.proc.send_signal(signal.SIGINT)
        assert bench.proc.wait(timeout=20) == 130
    finally:
        bench.stop()
    assert "interrupted; there were no unsaved values" in bench.said() and "Traceback" not in bench.said()
    assert _kept(tmp_path) == []
