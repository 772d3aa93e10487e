"""MSAA targets on llvmpipe: resolve, the depth copy later passes read, alpha to coverage, the oracle.

The oracle (TECHNIQUES: antialiasing is measured, not judged): a slanted box edge drawn into a
4x MSAA target has at most half the mean edge error of the single-sample render, both against
a 16x16 supersampled reference of the same scene.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from fxlab.effects import load_effect
from fxlab.gl.multisample import max_samples
from fxlab.runtime.executor import Renderer, RenderError
from fxlab.runtime.render import render_effect
from fxlab.runtime.supersample import downsample
from tests.gl.executor_kit import write_effect

pytestmark = pytest.mark.gl

SIZE = 64
VERT = """
in vec3 a_position;
uniform mat4 u_modelViewProjection;
void main() { gl_Position = u_modelViewProjection * vec4(a_position, 1.0); }
"""
FLAT = """
out vec4 fragColor;
uniform float coverage = 1.0;
void main() { fragColor = vec4(1.0, 1.0, 1.0, coverage); }
"""
DEPTH_COPY = """
uniform sampler2D u_depth;
uniform sampler2D u_colour;
in vec2 v_uv;
out vec4 fragColor;
void main() { fragColor = vec4(texture(u_colour, v_uv).r, texture(u_depth, v_uv).r, 0.0, 1.0); }
"""


def _effect(root: Path, samples: int, extra: str = "") -> Path:
    s = f", samples: {samples}" if samples > 1 else ""
    yaml = f"""
camera: {{type: perspective, fov: 40, distance: 4, yaw: 23, pitch: 17}}
meshes:
  box: {{generator: box, rotate: [0, 0, 11]}}
resources:
  scene: {{format: rgba16f{s}}}
  depth: {{kind: depth{s}}}
  output: {{format: rgba16f}}
passes:
  - name: draw
    vertex: box.vert
    fragment: flat.frag
    draw: {{mesh: box}}
    writes: {{color: [scene], depth: depth}}
    clear: {{color: [0, 0, 0, 1], depth: 1.0}}
{extra}
  - name: show
    fragment: copy.frag
    reads: {{u_depth: depth, u_colour: scene}}
"""
    return write_effect(root, yaml, {"box.vert": VERT, "flat.frag": FLAT, "copy.frag": DEPTH_COPY})


def _render(ctx: Any, root: Path, size: int, values: dict[str, Any] | None = None) -> np.ndarray:
    image = render_effect(load_effect(root), values, size=(size, size), ctx=ctx).image
    return np.asarray(image, dtype=np.float64)


def test_llvmpipe_offers_4x_msaa(gl_ctx: Any) -> None:
    assert max_samples(gl_ctx) >= 4


def test_4x_msaa_at_least_halves_the_edge_error_against_a_16x_reference(gl_ctx: Any, tmp_path: Path) -> None:
    reference = downsample(_render(gl_ctx, _effect(tmp_path / "ref", 1), SIZE * 16).astype(np.float32), 16)
    ref = reference[..., 0].astype(np.float64)
    edge = (ref > 0.01) & (ref < 0.99)  # pixels the silhouette crosses
    assert 0.01 < edge.mean() < 0.3
    plain = _render(gl_ctx, _effect(tmp_path / "plain", 1), SIZE)[..., 0]
    msaa = _render(gl_ctx, _effect(tmp_path / "msaa", 4), SIZE)[..., 0]
    errors = {n: float(np.abs(img - ref)[edge].mean()) for n, img in (("1x", plain), ("4x", msaa))}
    print("mean edge error vs 16x reference:", errors)
    assert errors["4x"] <= 0.5 * errors["1x"], errors
    # away from the edges MSAA changes nothing: the resolve of a covered pixel is the colour itself
    assert np.array_equal(msaa[~edge & (ref > 0.99)], plain[~edge & (ref > 0.99)])
    assert np.unique(plain).tolist() == [0.0, 1.0] and len(np.unique(msaa)) > 2  # 4x gives partial values


def test_later_passes_read_the_resolved_colour_and_a_single_sample_depth_copy(gl_ctx: Any, tmp_path: Path) -> None:
    root = _effect(tmp_path / "msaa", 4)
    renderer = Renderer(gl_ctx, load_effect(root), (SIZE, SIZE))
    try:
        result = renderer.render(capture=["draw", "show"])
        shown = result.captures["show"]
        scene = result.captures["draw:scene"]
        depth = result.captures["draw:depth"]
        assert renderer.resources.multisample["scene"].samples == 4
        assert renderer.resources.multisample["depth"].fmt.depth
        np.testing.assert_allclose(shown[..., 0], scene[..., 0], atol=1e-3)  # the resolved colour, read back
        np.testing.assert_allclose(shown[..., 1], depth[..., 0], atol=1e-3)  # the depth copy, read back
        inside = scene[..., 0] > 0.999
        assert inside.mean() > 0.05 and depth[..., 0][inside].max() < 1.0  # the box's depth, not the clear
        assert np.all(depth[..., 0][scene[..., 0] < 1e-4] == 1.0)
    finally:
        renderer.release()


def test_a_second_pass_depth_tests_against_the_multisampled_depth(gl_ctx: Any, tmp_path: Path) -> None:
    """The MSAA depth lives on between passes: a pass drawing the same box behind it (depth less) draws nothing."""
    extra = """  - name: again
    vertex: box.vert
    fragment: flat.frag
    draw: {mesh: box}
    writes: {color: [scene], depth: depth}
    depth: {func: less}
    blend: add"""
    root = _effect(tmp_path / "twice", 4, extra)
    once = _render(gl_ctx, _effect(tmp_path / "once", 4), SIZE)
    twice = _render(gl_ctx, root, SIZE)
    np.testing.assert_allclose(twice, once, atol=1e-3)  # nothing passes `less` against its own depth


def test_alpha_to_coverage_turns_alpha_into_covered_samples(gl_ctx: Any, tmp_path: Path) -> None:
    root = _effect(tmp_path / "a2c", 4)
    text = (root / "effect.yaml").read_text().replace("    clear: {color: [0, 0, 0, 1], depth: 1.0}",
                                                      "    clear: {color: [0, 0, 0, 1], depth: 1.0}\n"
                                                      "    alpha_to_coverage: true")  # fmt: skip
    (root / "effect.yaml").write_text(text)
    full = _render(gl_ctx, root, SIZE, {"coverage": 1.0})[..., 0]
    half = _render(gl_ctx, root, SIZE, {"coverage": 0.5})[..., 0]
    inside = full > 0.999
    assert inside.mean() > 0.05
    # 2 of 4 samples covered: the resolve averages to one half inside the box (no blending is on)
    np.testing.assert_allclose(half[inside], 0.5, atol=0.01)
    # without alpha to coverage the same alpha changes nothing (no blend): the colour is written whole
    off = _render(gl_ctx, _effect(tmp_path / "off", 4), SIZE, {"coverage": 0.5})[..., 0]
    assert np.all(off[inside] > 0.999)


def test_more_samples_than_gl_allows_is_a_clear_error(gl_ctx: Any, tmp_path: Path) -> None:
    if max_samples(gl_ctx) >= 8:
        pytest.skip("this GL allows 8 samples")
    root = _effect(tmp_path / "eight", 8)
    with pytest.raises(RenderError) as info:
        Renderer(gl_ctx, load_effect(root), (SIZE, SIZE))
    (msg,) = info.value.messages[:1]
    assert "resource 'scene'" in msg and "effect.yaml:6" in msg and "GL_MAX_SAMPLES" in msg
