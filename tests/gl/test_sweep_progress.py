"""Sweep progress (#23): a tqdm bar with count, elapsed time and an ETA on a terminal; nothing
of it in a log or a pipe."""

from __future__ import annotations

import os
import pty
import subprocess
from pathlib import Path

import pytest

from tests.helpers import FXLAB, REPO, run_fxlab

pytestmark = pytest.mark.gl

ARGS = ("sweep", "lookdev", "--vary", "keyIntensity=0..2:3", "--size", "32x32")


def test_a_terminal_gets_a_bar_with_an_eta(tmp_path: Path) -> None:
    main, child = pty.openpty()
    env = dict(os.environ, EGL_PLATFORM="surfaceless", COLUMNS="160")
    proc = subprocess.Popen([str(FXLAB), *ARGS, "--out", str(tmp_path / "sw")], cwd=REPO, env=env,
                            stdin=child, stdout=child, stderr=child)  # fmt: skip
    os.close(child)
    chunks = []
    while True:
        try:
            data = os.read(main, 4096)
        except OSError:  # the child closed the terminal
            break
        if not data:
            break
        chunks.append(data)
    os.close(main)
    assert proc.wait(timeout=120) == 0
    text = b"".join(chunks).decode(errors="replace")
    assert "[3/3]" in text and "elapsed" in text and "left (" in text and "image/s" in text, text
    assert "\r" in text and "Traceback" not in text


def test_a_pipe_gets_no_bar(tmp_path: Path) -> None:
    res = run_fxlab(*ARGS, "--out", str(tmp_path / "sw"))
    assert res.returncode == 0, res.stderr
    assert "\r" not in res.stderr and "elapsed" not in res.stderr and "[1/3]" not in res.stderr
    assert len(list((tmp_path / "sw" / "images").glob("*.png"))) == 3
