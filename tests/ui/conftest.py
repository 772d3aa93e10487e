"""Windowed tests: a private Xvfb server per test session, and a workbench driven from outside.

Xvfb is started here on a free display number (nothing else on the machine is touched).
Without Xvfb the tests skip with the reason; with FXLAB_REQUIRE_DISPLAY=1 (CI, tools/test.sh)
they fail instead, mirroring how tests/conftest.py treats a missing GL context.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import time
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest

from tests.ui.kit import SHOTS, HookClient, copy_effect, launched_workbench

# The windows of these tests draw every frame themselves: each optimised render process costs
# a second start-up and build on a 2-core machine. tests/ui/test_settled_window.py turns it on.
os.environ.setdefault("FXLAB_SETTLE_S", "off")


def _missing(tool: str) -> None:
    message = f"{tool} is not installed (Debian: apt-get install {'xvfb' if tool == 'Xvfb' else tool}; " \
              "tools/setup.sh installs it when run as root)"
    if os.environ.get("FXLAB_REQUIRE_DISPLAY"):
        pytest.fail(f"FXLAB_REQUIRE_DISPLAY is set but {message}")
    pytest.skip(message)


def _free_display() -> int:
    for n in range(90, 400):
        if not Path(f"/tmp/.X11-unix/X{n}").exists() and not Path(f"/tmp/.X{n}-lock").exists():
            return n
    raise RuntimeError("no free X display number between :90 and :399")


@pytest.fixture(scope="session")
def xvfb() -> Iterator[str]:
    """DISPLAY of a private Xvfb server (1280x800, 24 bit)."""
    exe = shutil.which("Xvfb")
    if exe is None:
        _missing("Xvfb")
    for _attempt in range(3):
        n = _free_display()
        proc = subprocess.Popen([exe, f":{n}", "-screen", "0", "1280x800x24", "-nolisten", "tcp"],
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline and proc.poll() is None and not Path(f"/tmp/.X11-unix/X{n}").exists():
            time.sleep(0.05)
        if proc.poll() is None:
            break
    else:
        pytest.fail("Xvfb would not start")
    try:
        yield f":{n}"
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=5)
        except subprocess.TimeoutExpired:
            proc.kill()


@pytest.fixture(scope="session")
def xdo(xvfb: str) -> Callable[..., None]:
    """Run xdotool against the test display: real X input events (mouse, keys) for the window."""
    exe = shutil.which("xdotool")
    if exe is None:
        _missing("xdotool")
    env = dict(os.environ, DISPLAY=xvfb)

    def run(*args: str) -> None:
        subprocess.run([str(exe), *args], check=True, timeout=10, env=env)

    return run


@pytest.fixture(scope="module")
def workbench(xvfb: str, tmp_path_factory: pytest.TempPathFactory) -> Iterator[tuple[HookClient, Path]]:
    """`fxlab open` on a copy of lookdev, started through the console script, paused, 320x180."""
    SHOTS.mkdir(parents=True, exist_ok=True)
    base = tmp_path_factory.mktemp("wb")
    effect = copy_effect(base / "uitest")
    with launched_workbench(effect, base, xvfb, "320x180", "rects", "workbench-stderr.txt") as client:
        yield client, effect
