"""Renderers that borrow programs from a pool draw exactly what fresh ones draw, whatever the values."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from fxlab.effects import load_effect
from fxlab.params.spec import Value
from fxlab.runtime.executor import Renderer, RenderError
from fxlab.runtime.programs import ProgramPool

pytestmark = pytest.mark.gl

EFFECT = """
name: pooled
resources:
  base: {format: rgba16f}
passes:
  - {name: base, fragment: base.frag, writes: [base]}
  - {name: grade, fragment: grade.frag, reads: {u_src: base}, writes: [output]}
"""
BASE = """
in vec2 v_uv;
out vec4 fragColor;
uniform vec3 tint = vec3(1.0, 0.5, 0.25);
uniform float stripes = 4.0;
void main() { fragColor = vec4(tint * (0.5 + 0.5 * sin(v_uv.x * stripes * 6.2831853)), 1.0); }
"""
GRADE = """
in vec2 v_uv;
out vec4 fragColor;
uniform sampler2D u_src;
uniform float gain = 1.0;
void main() { fragColor = vec4(texture(u_src, v_uv).rgb * gain, 1.0); }
"""


def _effect(tmp_path: Path, grade: str = GRADE) -> Any:
    (tmp_path / "effect.yaml").write_text(EFFECT)
    (tmp_path / "base.frag").write_text(BASE)
    (tmp_path / "grade.frag").write_text(grade)
    return load_effect(tmp_path)


def _render(ctx: Any, effect: Any, values: dict[str, Value], pool: ProgramPool | None) -> np.ndarray:
    renderer = Renderer(ctx, effect, (48, 32), pool=pool)
    try:
        renderer.render(values)
        return np.array(renderer.output_image())
    finally:
        renderer.release()


LOOKS: list[dict[str, Value]] = [{}, {"gain": 0.5, "stripes": 9.0}, {"tint": (0.2, 0.9, 0.4)}, {}]


def test_pooled_renders_equal_fresh_ones_look_after_look(gl_ctx: Any, tmp_path: Path) -> None:
    effect = _effect(tmp_path)
    pool = ProgramPool(gl_ctx)
    try:
        pooled = [_render(gl_ctx, effect, v, pool) for v in LOOKS]
        assert (pool.built, pool.reused) == (2, 6)  # two passes linked once, lent to three later Renderers
    finally:
        pool.release()
    fresh = [_render(gl_ctx, effect, v, None) for v in LOOKS]
    for a, b in zip(pooled, fresh, strict=True):
        assert np.array_equal(a, b)
    assert not np.array_equal(fresh[0], fresh[1]) and not np.array_equal(fresh[0], fresh[2])
    assert np.array_equal(fresh[0], fresh[3])  # a look after others is back to the first


def test_an_edited_source_gets_its_own_program(gl_ctx: Any, tmp_path: Path) -> None:
    pool = ProgramPool(gl_ctx)
    try:
        _render(gl_ctx, _effect(tmp_path), {}, pool)
        brighter = _render(gl_ctx, _effect(tmp_path, GRADE.replace("* gain", "* gain * 2.0")), {}, pool)
        assert (pool.built, pool.reused) == (3, 1)
        assert np.array_equal(brighter, _render(gl_ctx, _effect(tmp_path, GRADE.replace("* gain", "* gain * 2.0")),
                                                {}, None))  # fmt: skip
    finally:
        pool.release()


def test_a_failed_build_keeps_nothing_and_leaves_the_pool_working(gl_ctx: Any, tmp_path: Path) -> None:
    pool = ProgramPool(gl_ctx)
    try:
        with pytest.raises(RenderError, match="grade"):
            Renderer(gl_ctx, _effect(tmp_path, GRADE.replace("gain, 1.0", "gain 1.0")), (16, 16), pool=pool)
        assert pool.built == 1  # the base pass linked; the broken grade pass is not kept
        image = _render(gl_ctx, _effect(tmp_path), {}, pool)
        assert np.array_equal(image, _render(gl_ctx, _effect(tmp_path), {}, None))
    finally:
        pool.release()
