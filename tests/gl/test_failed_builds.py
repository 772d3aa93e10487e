"""A shader that does not compile leaves nothing behind (#17.10): moderngl 5.13 keeps the GL
objects of a failed program (about 7 KB each), so fxlab compiles each stage on its own first.
A live-reload session is mostly half-typed shaders, so 300 failed builds must not grow memory."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

pytestmark = pytest.mark.gl

CHILD = """
from pathlib import Path
from fxlab.gl.program import ShaderBuildError, build_program
from fxlab.runtime.render import shared_context
from fxlab.shaders.source import expand_text

def rss():
    return int(next(l for l in open("/proc/self/status") if l.startswith("VmRSS")).split()[1])

ctx = shared_context()
vert = expand_text("#version 330\\nvoid main() { gl_Position = vec4(0.0); }\\n", "v.vert", Path("."))
def fail(k):
    text = "#version 330\\nout vec4 c;\\nvoid main() { c = vec4(missing%d); }\\n" % k
    try:
        build_program(ctx, vert, expand_text(text, "f.frag", Path(".")))
    except ShaderBuildError as exc:
        assert "f.frag:3" in str(exc), exc
    else:
        raise AssertionError("built a broken shader")
for k in range(50):
    fail(k)
start = rss()
for k in range(50, 350):
    fail(k)
print(rss() - start)
"""


@pytest.mark.skipif(not os.path.exists("/proc/self/status"), reason="reads VmRSS from /proc")
def test_three_hundred_failed_builds_do_not_grow_memory() -> None:
    env = dict(os.environ, EGL_PLATFORM="surfaceless", MESA_SHADER_CACHE_DISABLE="true")
    res = subprocess.run([sys.executable, "-c", CHILD], capture_output=True, text=True, env=env, timeout=120)
    assert res.returncode == 0, res.stderr
    grew_kb = int(res.stdout.split()[-1])
    assert grew_kb < 1000, f"{grew_kb} KB after 300 failed builds (moderngl alone leaks about 2100)"
