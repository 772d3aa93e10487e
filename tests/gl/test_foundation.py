"""Foundation on real headless GL: exact bytes, presets reaching pixels, active flags."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from fxlab.app.opening import load_values
from fxlab.effects import load_effect
from fxlab.gl.context import renderer_info
from fxlab.runtime.introspect import mark_effect_active
from fxlab.runtime.render import render_effect
from tests.helpers import write_effect

pytestmark = pytest.mark.gl

GRADIENT = {
    "effect.yaml": """
        description: gradient
        passes:
          - name: main
            fragment: main.frag
    """,
    "main.frag": """
        out vec4 fragColor;
        uniform vec3 tint = vec3(1.0, 1.0, 1.0);  // @color
        uniform float unused = 3.0;  // never read: the compiler drops it
        void main() {
            fragColor = vec4(gl_FragCoord.x / 16.0 * tint.r, gl_FragCoord.y / 16.0 * tint.g, 0.25 * tint.b, 1.0);
        }
    """,
}


def test_renderer_string_is_available(gl_ctx: Any) -> None:
    info = renderer_info(gl_ctx)
    assert info.renderer and info.version
    assert int(gl_ctx.version_code) >= 330


def test_fullscreen_pass_writes_exactly_the_expected_bytes(tmp_path: Path, gl_ctx: Any) -> None:
    effect = load_effect(write_effect(tmp_path / "gradient", GRADIENT))
    out = render_effect(effect, size=(16, 16), ctx=gl_ctx)
    img = out.image
    assert img.dtype == np.uint8 and img.shape == (16, 16, 4)
    centres = (np.arange(16) + 0.5) / 16.0
    expected = np.zeros((16, 16, 4), dtype=np.uint8)
    expected[..., 0] = np.rint(centres[None, :] * 255)
    expected[..., 1] = np.rint(centres[:, None] * 255)  # row 0 is the bottom (GL order)
    expected[..., 2] = np.rint(0.25 * 255)
    expected[..., 3] = 255
    np.testing.assert_array_equal(img, expected)


def test_a_preset_value_reaches_the_pixels(tmp_path: Path, gl_ctx: Any) -> None:
    folder = write_effect(tmp_path / "gradient", {
        **GRADIENT,
        "presets/dim.yaml": """
            effect: gradient
            version: 1
            values:
              tint: [0.5, 0.0, 1.0]
        """,
    })
    effect = load_effect(folder)
    values, warnings = load_values(effect, "dim")
    assert warnings == [] and values["tint"] == (0.5, 0.0, 1.0)
    img = render_effect(effect, values, size=(16, 16), ctx=gl_ctx).image
    x = (np.arange(16) + 0.5) / 16.0
    np.testing.assert_array_equal(img[0, :, 0], np.rint(x * 0.5 * 255).astype(np.uint8))
    assert (img[..., 1] == 0).all()
    assert (img[..., 2] == np.rint(0.25 * 255)).all()


def test_introspection_marks_optimised_out_parameters(tmp_path: Path, gl_ctx: Any) -> None:
    effect = load_effect(write_effect(tmp_path / "gradient", GRADIENT))
    params, note = mark_effect_active(effect, gl_ctx)
    assert note == ""
    by_name = {p.name: p for p in params}
    assert by_name["tint"].active
    assert not by_name["unused"].active and by_name["unused"].inactive_reason
    # the slider still exists: source text, not introspection, decides which parameters there are
    assert "unused" in by_name


@pytest.mark.parametrize("name", ["lookdev", "iris"])
def test_shipped_single_pass_effects_render_something(name: str, gl_ctx: Any) -> None:
    img = render_effect(name, size=(64, 64), ctx=gl_ctx).image
    assert img.std() > 5, f"{name} rendered a flat image"
