"""The reload soak, short: the real workbench through 200 random good, broken, partial, renamed,
Vim-saved, deleted-and-recreated and include edits (tools/soak_reload.py), every one checked."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from tests.helpers import REPO

pytestmark = pytest.mark.ui


def test_two_hundred_random_edits_keep_the_window_and_the_last_good_frame(xvfb: str) -> None:
    env = dict(os.environ, DISPLAY=xvfb, EGL_PLATFORM="surfaceless")
    res = subprocess.run([sys.executable, str(REPO / "tools" / "soak_reload.py"), "--cycles", "200",
                          "--every", "100", "--seed", "17"], capture_output=True, text=True, env=env,
                         timeout=300)  # fmt: skip
    summary = json.loads(res.stdout)
    assert res.returncode == 0, summary["failures"] or res.stderr
    assert summary["cycles"] == 200 and summary["alive_at_end"]
    assert all(summary["kinds"][k] > 0 for k in summary["kinds"]), summary["kinds"]
