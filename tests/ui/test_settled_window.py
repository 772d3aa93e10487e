"""The real window under Xvfb: a still image is redrawn by the optimised process, byte for byte.

One window (160x90 render) for both checks: the settled frame on screen is the process's
(its key, its bytes) and equals the window's own `nopt` frame; killing the process leaves
the window drawing, with one log line, and the next still image starts it again.
"""

from __future__ import annotations

import os
import signal
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from tests.ui.kit import copy_effect, launched_workbench

pytestmark = [pytest.mark.ui, pytest.mark.gl]


def optimised(st: dict[str, Any]) -> bool:
    s = st["settled"]
    return bool(s["status"] == "optimised" and s["shown_key"] == s["key"])


def test_the_settled_frame_is_the_optimised_process_and_the_same_bytes(xvfb: str, tmp_path: Path) -> None:
    effect = copy_effect(tmp_path / "uitest")
    with launched_workbench(effect, tmp_path, xvfb, "160x90", "rects", "settled-stderr.txt",
                            env={"FXLAB_SETTLE_S": "0.3"}) as c:
        c.wait_for(optimised, timeout=60)
        assert c.call("set", name="keyIntensity", value=1.9)["ok"]  # the edit's first frame: the window's own
        st = c.state()
        assert st["settled"]["status"] != "optimised" and st["settled"]["shown_key"] != st["settled"]["key"]
        c.wait_for(optimised, timeout=60)
        st = c.call("state", digest=True)
        s = st["settled"]
        assert s["window_perf"] == "nopt" and "nopt" not in (s["perf"] or "")  # two processes, two settings
        assert s["pid"] != c.proc.pid and s["alive"]
        assert s["output_digest"] == s["digest"]  # what the viewport shows is the bytes the process wrote
        shot = c.viewport("settled-optimised")

        frames = st["rendered_frames"]
        assert c.call("settle", value=False)["ok"]  # off: the window draws its own frame of the same state
        c.wait_for(lambda t: t["settled"]["status"] == "off" and t["rendered_frames"] > frames)
        own = c.call("state", digest=True)
        assert own["settled"]["output_digest"] == s["digest"]  # nopt and optimised: the same bytes
        assert np.array_equal(c.viewport("settled-own"), shot)

        assert c.call("settle", value=True, delay=0.3)["ok"]
        c.wait_for(optimised, timeout=60)
        os.kill(s["pid"], signal.SIGKILL)
        assert c.call("set", name="keyIntensity", value=1.2)["ok"]
        st = c.wait_for(lambda t: any("render process exited" in e["text"] for e in t["log"]), timeout=30)
        frames = st["rendered_frames"]
        assert c.call("set", name="keyIntensity", value=0.8)["ok"]
        st = c.wait_for(lambda t: t["rendered_frames"] > frames)  # still drawing its own frames
        assert st["values"]["keyIntensity"] == pytest.approx(0.8)
        st = c.wait_for(optimised, timeout=60)  # started again for the next still image
        assert st["settled"]["starts"] == 2 and st["settled"]["pid"] != s["pid"]
        assert sum("render process exited" in e["text"] for e in st["log"]) == 1
