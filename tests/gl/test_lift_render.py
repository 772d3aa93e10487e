"""A lifted shader renders the image of the original at its defaults, and every lifted slider is live."""

from __future__ import annotations

import shutil
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from fxlab.effects import load_effect
from fxlab.lift import lift_file, lift_source
from fxlab.runtime.executor import Renderer
from fxlab.runtime.render import render_effect
from tests.helpers import REPO, write_effect

pytestmark = pytest.mark.gl

SIZE = (96, 96)

# A plain procedural shader with the constructs lift must handle: global consts (one needed as
# a constant expression), a loop, unary minus, exponents, vector constructors, pow, #define.
PLAIN = {
    "effect.yaml": """
        description: plain shader, no uniforms of its own
        passes:
          - name: main
            fragment: plain.frag
    """,
    "plain.frag": """
        #version 330 core
        #define RINGS 4
        in vec2 v_uv;
        out vec4 fragColor;
        const float BANDS = 7.5;
        const vec3 WARM = vec3(0.95, 0.55, 0.2);
        const float TAPS = 3.0;
        float weights[int(TAPS)];

        float ring(vec2 p, float r) {
            return smoothstep(0.045, 0.0, abs(length(p) - r));
        }

        void main() {
            vec2 p = (v_uv - 0.5) * 2.4;
            float a = 0.0;
            for (int i = 0; i < RINGS; ++i) {
                a += ring(p, 0.25 + 0.2 * float(i)) * 0.6;
            }
            float bands = 0.5 + 0.5 * sin(length(p) * BANDS + p.x * -2.5);
            vec3 cool = vec3(0.15, 0.35, 0.8);
            vec3 col = mix(cool, WARM, bands * 0.8);
            col += a * vec3(0.9, 0.75, 0.6);
            col *= pow(clamp(1.2 - dot(p, p) * 0.35, 0.0, 1.0), 1.6);
            col = col / (1.0 + col * 2.5e-1);
            fragColor = vec4(pow(col, vec3(1.0 / 2.2)), 1.0);
        }
    """,
}


def _lifted_copy(src: Path, dst: Path, shader: str) -> int:
    shutil.copytree(src, dst)
    result = lift_file(src / shader)
    (dst / shader).write_text(result.text)
    return len(result.lifted)


@pytest.mark.parametrize(("effect", "shader"),
                         [("lookdev", "lookdev.frag"), ("iris", "eye.frag"), ("plain", "plain.frag")])  # fmt: skip
def test_lifted_shader_renders_the_same_image(tmp_path: Path, gl_ctx: Any, effect: str, shader: str) -> None:
    src = write_effect(tmp_path / "plain", PLAIN) if effect == "plain" else REPO / "effects" / effect
    count = _lifted_copy(src, tmp_path / "lifted", shader)
    assert count >= 5
    original = render_effect(load_effect(src), size=SIZE, ctx=gl_ctx).image.astype(np.int16)
    lifted_effect = load_effect(tmp_path / "lifted")
    assert len(lifted_effect.params) >= len(load_effect(src).params) + count - 1
    lifted = render_effect(lifted_effect, size=SIZE, ctx=gl_ctx).image.astype(np.int16)
    assert original.std() > 5
    assert np.abs(original - lifted).max() <= 1


def test_every_lifted_slider_changes_the_image(tmp_path: Path, gl_ctx: Any) -> None:
    folder = write_effect(tmp_path / "plain", PLAIN)
    result = lift_source((folder / "plain.frag").read_text(), "plain.frag")
    names = {x.name for x in result.lifted}
    assert {"BANDS", "WARM"} <= names and "TAPS" not in names  # TAPS sizes an array: stays const
    (folder / "plain.frag").write_text(result.text)
    effect = load_effect(folder)
    renderer = Renderer(gl_ctx, effect, (64, 64))
    try:
        renderer.render()
        base = renderer.output_image()
        still = []
        for item in result.lifted:
            far = item.maximum if item.value[0] != item.maximum else item.minimum
            value = far if item.type == "float" else (far,) * len(item.value)
            renderer.render({item.name: value})
            if np.array_equal(renderer.output_image(), base):
                still.append(item.name)
        assert still == []
    finally:
        renderer.release()


def test_a_shader_that_only_lifts_structure_with_all_still_matches(tmp_path: Path, gl_ctx: Any) -> None:
    folder = write_effect(tmp_path / "plain", PLAIN)
    original = render_effect(load_effect(folder), size=(64, 64), ctx=gl_ctx).image.astype(np.int16)
    text = lift_source((folder / "plain.frag").read_text(), "plain.frag", lift_all=True).text
    (folder / "plain.frag").write_text(text)
    lifted = render_effect(load_effect(folder), size=(64, 64), ctx=gl_ctx).image.astype(np.int16)
    assert np.abs(original - lifted).max() <= 1
