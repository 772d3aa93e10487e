"""Helpers for the windowed tests: a copy of an effect to edit, and a client for the --hook channel."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
from PIL import Image

REPO = Path(__file__).resolve().parents[2]
FXLAB = Path(sys.executable).with_name("fxlab")
SHOTS = Path(os.environ.get("FXLAB_UI_SHOTS", "/tmp/fxlab-ui-shots"))


def copy_effect(dst: Path, name: str = "uitest") -> Path:
    """The lookdev effect under another name, with a local preset, so saves never touch the repo."""
    shutil.copytree(REPO / "effects" / "lookdev", dst)
    yaml = dst / "effect.yaml"
    yaml.write_text(yaml.read_text().replace("name: lookdev", f"name: {name}"))
    (dst / "presets").mkdir()
    (dst / "presets" / "warm.yaml").write_text(
        f"effect: {name}\nversion: 1\nvalues:\n  baseColor: [0.9, 0.55, 0.2]\n  keyIntensity: 1.6\n")
    return dst


class HookClient:
    """Talks to a running workbench through its --hook folder."""

    def __init__(self, folder: Path, proc: subprocess.Popen[bytes]) -> None:
        self.folder = folder
        self.proc = proc
        self._n = 0

    def call(self, op: str, timeout: float = 15.0, **args: Any) -> dict[str, Any]:
        self._n += 1
        ident = f"{self._n:05d}"
        tmp = self.folder / f".cmd-{ident}.tmp"
        tmp.write_text(json.dumps({"op": op, **args}))
        os.replace(tmp, self.folder / f"cmd-{ident}.json")
        reply = self.folder / f"reply-{ident}.json"
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if reply.exists():
                data: dict[str, Any] = json.loads(reply.read_text())
                reply.unlink()
                return data
            if self.proc.poll() is not None:
                raise AssertionError(f"the workbench exited with {self.proc.returncode} during {op!r}")
            time.sleep(0.01)
        raise AssertionError(f"no reply to {op!r} within {timeout} s")

    def state(self) -> dict[str, Any]:
        return self.call("state")

    def wait_for(self, what: Callable[[dict[str, Any]], bool], timeout: float = 10.0) -> dict[str, Any]:
        deadline = time.monotonic() + timeout
        st = self.state()
        while not what(st):
            if time.monotonic() > deadline:
                raise AssertionError(f"timed out; last state: {json.dumps(st)[:2000]}")
            time.sleep(0.03)
            st = self.state()
        return st

    def viewport(self, name: str) -> np.ndarray:
        """The output at render resolution, as the workbench's screenshot button writes it."""
        path = SHOTS / f"{name}.png"
        assert self.call("screenshot", what="viewport", path=str(path))["ok"]
        return np.asarray(Image.open(path).convert("RGB"), dtype=np.int16)

    def window(self, name: str) -> np.ndarray:
        """The whole window, read from its framebuffer."""
        path = SHOTS / f"{name}.png"
        assert self.call("screenshot", what="window", path=str(path))["ok"]
        return np.asarray(Image.open(path).convert("RGB"), dtype=np.int16)
