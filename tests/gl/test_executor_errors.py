"""The executor on headless llvmpipe: failures end as RenderError naming the pass.

Also reload keeping the last good effect and per-pass timing. Split from the executor suite by
topic (helpers: executor_kit).
"""

from __future__ import annotations

import ctypes
import ctypes.util
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from fxlab.effects import load_effect
from fxlab.runtime.executor import Renderer, RenderError
from tests.gl.executor_kit import write_effect

pytestmark = pytest.mark.gl


# -- failures end as RenderError naming the pass ---------------------------------------------

SIMPLE_YAML = """
resources:
  half: {format: r32f, size: 0.5}
  output: {format: rgba32f}
passes:
  - {name: first, fragment: first.frag, writes: [half]}
  - {name: second, fragment: second.frag, reads: {u_half: half}}
"""
SIMPLE_FILES = {
    "first.frag": "out vec4 c;\nuniform float level = 0.25;\nvoid main() { c = vec4(level); }\n",
    "second.frag": "out vec4 c;\nuniform sampler2D u_half;\nuniform vec2 u_resolution;\n"
                   "void main() { c = vec4(texture(u_half, vec2(0.5)).r, u_resolution, 1.0); }\n",
}  # fmt: skip


def test_size_zero_is_refused_and_resize_keeps_the_last_good_size(gl_ctx: Any, tmp_path: Path) -> None:
    root = write_effect(tmp_path / "simple", SIMPLE_YAML, SIMPLE_FILES)
    effect = load_effect(root)
    with pytest.raises(RenderError, match="output size 0x16"):
        Renderer(gl_ctx, effect, (0, 16))
    renderer = Renderer(gl_ctx, effect, (8, 6))
    try:
        with pytest.raises(RenderError, match="output size 12x0"):
            renderer.resize((12, 0))
        renderer.render()
        np.testing.assert_array_equal(renderer.output_image()[0, 0], [0.25, 8.0, 6.0, 1.0])
        renderer.resize((20, 10))
        renderer.render()
        assert renderer.textures["half"].size == (10, 5)
        np.testing.assert_array_equal(renderer.output_image()[0, 0], [0.25, 20.0, 10.0, 1.0])
    finally:
        renderer.release()


def test_shader_and_uniform_errors_name_pass_and_file(gl_ctx: Any, tmp_path: Path) -> None:
    files = dict(SIMPLE_FILES, **{"first.frag": "out vec4 c;\nvoid main() { c = vec4(missing); }\n"})
    root = write_effect(tmp_path / "broken", SIMPLE_YAML, files)
    with pytest.raises(RenderError) as info:
        Renderer(gl_ctx, load_effect(root), (8, 8))
    assert "pass 'first': shader build failed" in str(info.value)
    assert f"{root / 'first.frag'}:2:" in str(info.value)
    wrong = "out vec4 c;\nuniform vec2 u_time;\nvoid main() { c = vec4(u_time, 0, 1); }\n"  # u_time is a float
    files = dict(SIMPLE_FILES, **{"first.frag": wrong})
    root = write_effect(tmp_path / "badtype", SIMPLE_YAML, files)
    renderer = Renderer(gl_ctx, load_effect(root), (8, 8))
    try:
        with pytest.raises(RenderError, match=r"pass 'first' \(.*effect.yaml:6\): uniform 'u_time' takes 2 number"):
            renderer.render()
    finally:
        renderer.release()
    root = write_effect(tmp_path / "badvalue", SIMPLE_YAML, SIMPLE_FILES)
    renderer = Renderer(gl_ctx, load_effect(root), (8, 8))
    try:
        with pytest.raises(RenderError, match=r"pass 'first' .*uniform 'level' takes 1 number\(s\), got 3"):
            renderer.render({"level": (1.0, 2.0, 3.0)})
        renderer.render({"level": 0.5})  # the renderer is still usable after a failed frame
        assert renderer.output_image()[0, 0, 0] == 0.5
    finally:
        renderer.release()


def test_incomplete_framebuffer_is_a_render_error_naming_the_pass(gl_ctx: Any) -> None:
    # A layered cube with a 2d depth target: the compiler cannot know, GL refuses the framebuffer.
    root = Path(__file__).parent / "data" / "bad_layered"
    renderer = Renderer(gl_ctx, load_effect(root), (16, 16))
    try:
        with pytest.raises(RenderError, match=r"pass 'faces' \(.*effect.yaml:9\): framebuffer incomplete"):
            renderer.render()
    finally:
        renderer.release()


def test_reload_keeps_the_last_good_effect(gl_ctx: Any, tmp_path: Path) -> None:
    root = write_effect(tmp_path / "live", SIMPLE_YAML, SIMPLE_FILES)
    renderer = Renderer(gl_ctx, load_effect(root), (8, 8))
    try:
        renderer.render()
        before = renderer.output_image().copy()
        (root / "first.frag").write_text("out vec4 c;\nvoid main() { c = vec4(nope); }\n")
        errors = renderer.reload(load_effect(root))
        assert errors and "first.frag:2" in errors[0]
        renderer.render()
        np.testing.assert_array_equal(renderer.output_image(), before)
        (root / "first.frag").write_text("out vec4 c;\nvoid main() { c = vec4(1.0); }\n")
        assert renderer.reload(load_effect(root)) == []
        renderer.render()
        assert renderer.output_image()[0, 0, 0] == 1.0
    finally:
        renderer.release()


def test_per_pass_timing_names_its_method(gl_ctx: Any, tmp_path: Path) -> None:
    root = write_effect(tmp_path / "timed", SIMPLE_YAML, SIMPLE_FILES)
    for method in ("finish", "timer-query"):  # timer queries run on llvmpipe too, they just miss raster time
        renderer = Renderer(gl_ctx, load_effect(root), (8, 8), timing=method)
        try:
            for _ in range(2):
                timings = renderer.render().timings
            assert [t.name for t in timings] == ["first", "second"]
            assert all(t.method == method and np.isfinite(t.gpu_ms) and t.gpu_ms >= 0 and t.cpu_ms >= 0
                       for t in timings)  # fmt: skip
        finally:
            renderer.release()
    with pytest.raises(RenderError, match="unknown timing method 'stopwatch'"):
        Renderer(gl_ctx, load_effect(root), (8, 8), timing="stopwatch")


def test_a_gl_error_in_a_later_frame_still_names_its_pass(gl_ctx: Any, tmp_path: Path) -> None:
    # After a clean first frame the GL error flag is read once per frame; a frame that raised it
    # runs again checking after every pass. Here a texture is deleted behind the renderer's back,
    # so binding it for sampling is GL_INVALID_OPERATION in the pass that reads it.
    root = write_effect(tmp_path / "late", SIMPLE_YAML, SIMPLE_FILES)
    renderer = Renderer(gl_ctx, load_effect(root), (8, 8))
    try:
        renderer.render()
        renderer.render()
        lib = ctypes.CDLL(ctypes.util.find_library("OpenGL") or "libGL.so.1")
        lib.glDeleteTextures.argtypes = [ctypes.c_int, ctypes.POINTER(ctypes.c_uint)]
        lib.glDeleteTextures(1, ctypes.byref(ctypes.c_uint(renderer.textures["half"].glo)))
        with pytest.raises(RenderError, match=r"pass 'second' \(.*effect.yaml:7\): GL reported GL_INVALID_OPERATION"):
            renderer.render()
    finally:
        renderer.release()
