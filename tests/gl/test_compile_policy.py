"""Headless contexts JIT shaders with llvmpipe's optimiser; only the workbench window asks for fast compiles.

Mesa reads GALLIVM_PERF once per process when the driver loads, so the policy is the
environment a process has when its first context is made; each case runs in a fresh process.
Steady frames are 1.1-1.7x faster optimised (tools/bench_jit.py, docs/performance.md).
"""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

pytestmark = pytest.mark.gl

_HEADLESS = (
    "import os; from fxlab.runtime.render import shared_context; shared_context(); "
    "print(repr(os.environ.get('GALLIVM_PERF')))"
)


def _child(code: str, **env: str) -> str:
    base = {k: v for k, v in os.environ.items() if k != "GALLIVM_PERF"}
    base.setdefault("EGL_PLATFORM", "surfaceless")
    out = subprocess.run([sys.executable, "-c", code], env={**base, **env}, capture_output=True, text=True,
                         timeout=120, check=True)  # fmt: skip
    return out.stdout.strip().splitlines()[-1]


def test_headless_context_keeps_the_optimiser() -> None:
    assert _child(_HEADLESS) == "None"


def test_a_setting_the_user_made_wins() -> None:
    assert _child(_HEADLESS, GALLIVM_PERF="nopt") == "'nopt'"
