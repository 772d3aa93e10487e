"""Helpers for the windowed tests: a copy of an effect to edit, and a client for the --hook channel."""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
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



def quit_workbench(client: HookClient, proc: subprocess.Popen[bytes]) -> None:
    """Ask a workbench launched for a test to quit through its hook; kill it if it hangs."""
    with contextlib.suppress(AssertionError):
        client.call("quit", timeout=5)
    try:
        proc.wait(timeout=10)
    except subprocess.TimeoutExpired:
        proc.kill()

@contextlib.contextmanager
def launched_workbench(effect: Path, base: Path, xvfb: str, size: str, ready: str,
                       log_name: str, env: dict[str, str] | None = None) -> Iterator[HookClient]:
    """`fxlab open EFFECT --paused --hook` under Xvfb through the console script, until the block ends.

    Waits for the first rendered frame and a non-empty `ready` entry of the hook state (the rects
    of the panel the tests click); on the way out asks the window to quit, kills it if it hangs,
    and keeps its stderr as SHOTS/log_name for a failed run. `env` adds to the environment (e.g.
    FXLAB_SETTLE_S, which tests/ui/conftest.py sets to off for the other tests' windows).
    """
    hook = base / "hook"
    hook.mkdir()
    env = dict(os.environ, DISPLAY=xvfb, **(env or {}))
    env.pop("WAYLAND_DISPLAY", None)
    log = open(base / "stderr.txt", "wb")  # noqa: SIM115 - closed below
    proc = subprocess.Popen([str(FXLAB), "open", str(effect), "--size", size, "--paused", "--log",
                             "--hook", str(hook)], env=env, stdout=log, stderr=subprocess.STDOUT, cwd=base)
    client = HookClient(hook, proc)
    try:
        client.wait_for(lambda s: s["rendered_frames"] >= 1 and s[ready], timeout=60)
        yield client
    finally:
        if proc.poll() is None:
            quit_workbench(client, proc)
        log.close()
        SHOTS.mkdir(parents=True, exist_ok=True)
        (SHOTS / log_name).write_text((base / "stderr.txt").read_text(errors="replace"))


def click_rect(xdo: Callable[..., None], st: dict[str, Any], rect: list[float]) -> None:
    """Click the middle of a hook-state rect (window coordinates) with xdotool."""
    wx, wy = st["window_pos"]
    x0, y0, x1, y1 = rect
    xdo("mousemove", str(int(wx + (x0 + x1) / 2)), str(int(wy + (y0 + y1) / 2)))
    time.sleep(0.1)
    xdo("click", "1")
