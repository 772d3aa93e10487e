"""The workbench does not exit on an error (#17.4): a reload that raises something no handler
expects, F12's screenshot into an unwritable folder and a refused save are log lines with the
window still up and the unsaved edits still in it."""

from __future__ import annotations

import os
import subprocess
from collections.abc import Iterator
from pathlib import Path

import pytest

from tests.ui.kit import FXLAB, HookClient, copy_effect, quit_workbench

pytestmark = pytest.mark.ui


class Bench:
    def __init__(self, base: Path, xvfb: str, effect: Path, *extra: str, env: dict[str, str] | None = None) -> None:
        self.hook = base / f"hook{len(list(base.glob('hook*')))}"
        self.hook.mkdir()
        self.err = self.hook / "stderr.txt"
        full = dict(os.environ, DISPLAY=xvfb, **(env or {}))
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
            quit_workbench(self.client, self.proc)


@pytest.fixture
def base(tmp_path: Path) -> Iterator[Path]:
    yield tmp_path


def test_unexpected_errors_are_log_lines_and_the_window_stays(base: Path, xvfb: str) -> None:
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

        # F12's screenshot (the session call F12 makes, to its default folder) with that folder
        # blocked by a file: a log line, not an exit
        (base / "out").write_text("not a folder")
        assert not client.call("screenshot", what="viewport")["ok"]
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
