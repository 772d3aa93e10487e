"""The workbench window asks llvmpipe for fast, unoptimised shader compiles (reload latency).

Headless renders keep the optimiser (tests/gl/test_compile_policy.py); this is the other half.
Runs in a fresh process because Mesa reads GALLIVM_PERF once, when the driver loads.
"""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

pytestmark = [pytest.mark.ui, pytest.mark.gl]

_WINDOW = (
    "import os; from fxlab.ui.backend import open_window; open_window('fxlab', (64, 64), visible=False); "
    "print(repr(os.environ.get('GALLIVM_PERF')))"
)


def test_window_asks_for_fast_compiles(xvfb: str) -> None:
    env = {k: v for k, v in os.environ.items() if k != "GALLIVM_PERF"}
    out = subprocess.run([sys.executable, "-c", _WINDOW], env={**env, "DISPLAY": xvfb}, capture_output=True,
                         text=True, timeout=120, check=True)  # fmt: skip
    assert out.stdout.strip().splitlines()[-1] == "'nopt'"
