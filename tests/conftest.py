"""Shared test set-up: one GL probe per run, in a subprocess with a timeout.

Without GL the GL tests skip with the reason; with FXLAB_REQUIRE_GL=1 (set in CI by
tools/test.sh) a missing context fails them instead, so CI can never go green by skipping.
"""

from __future__ import annotations

import os
import subprocess
import sys
from functools import cache
from pathlib import Path
from typing import Any

import pytest
from hypothesis import settings

# CI explores a fixed set of examples so a run is reproducible; locally every run explores anew.
settings.register_profile("ci", derandomize=True, deadline=None)
if os.environ.get("CI"):
    settings.load_profile("ci")

REPO = Path(__file__).resolve().parent.parent

_PROBE = (
    "import moderngl; ctx = moderngl.create_standalone_context(backend='egl', require=330); "
    "print(ctx.info['GL_RENDERER'])"
)


@cache
def gl_probe() -> tuple[bool, str]:
    env = dict(os.environ, EGL_PLATFORM=os.environ.get("EGL_PLATFORM", "surfaceless"))
    try:
        out = subprocess.run(
            [sys.executable, "-c", _PROBE], capture_output=True, text=True, timeout=60, env=env
        )
    except subprocess.TimeoutExpired:
        return False, "GL probe timed out"
    if out.returncode != 0:
        return False, (out.stderr.strip().splitlines() or ["GL probe failed"])[-1]
    return True, out.stdout.strip()


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    if not any(item.get_closest_marker("gl") for item in items):
        return
    ok, reason = gl_probe()
    if ok:
        return
    if os.environ.get("FXLAB_REQUIRE_GL"):
        fail = pytest.mark.usefixtures("_gl_required_failure")
        for item in items:
            if item.get_closest_marker("gl"):
                item.add_marker(fail)
        return
    skip = pytest.mark.skip(reason=f"no GL context: {reason}")
    for item in items:
        if item.get_closest_marker("gl"):
            item.add_marker(skip)


@pytest.fixture
def _gl_required_failure() -> None:
    ok, reason = gl_probe()
    if not ok:
        pytest.fail(f"FXLAB_REQUIRE_GL is set but no GL context can be created: {reason}")


@pytest.fixture(scope="session")
def gl_ctx() -> Any:
    """The process-wide headless context fxlab's renderer uses."""
    from fxlab.runtime.render import shared_context

    return shared_context()
