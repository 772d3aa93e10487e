"""Per-pass state that decides what a pass samples: seamless cube filtering and ping-pong spares.

Each test shows the difference the feature makes: the same effect with the key flipped, or the
texels a partial ping-pong pass must leave as the resource held them.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from fxlab.effects import EffectError, load_effect
from fxlab.runtime.executor import Renderer

pytestmark = pytest.mark.gl


def _write(root: Path, yaml: str, files: dict[str, str]) -> Path:
    root.mkdir(parents=True, exist_ok=True)
    (root / "effect.yaml").write_text(yaml)
    for name, text in files.items():
        (root / name).write_text(text)
    return root


def _render(ctx: Any, root: Path, size: tuple[int, int], frames: int = 1) -> np.ndarray:
    renderer = Renderer(ctx, load_effect(root), size)
    try:
        for _ in range(frames):
            renderer.render()
        return renderer.output_image()
    finally:
        renderer.release()


# -- seamless cube filtering ------------------------------------------------------------------

FACES = """
out vec4 fragColor;
uniform int u_face;
void main() { fragColor = vec4(u_face == 0 ? 1.0 : 0.0, u_face == 2 ? 1.0 : 0.0, 0.0, 1.0); }
"""
PROBE = """
out vec4 fragColor;
uniform samplerCube u_env;
void main() {
    // on the +X / +Y edge, a hair inside +X: per-face filtering clamps to +X's own texels,
    // seamless filtering blends in the +Y face's texels across the edge
    fragColor = vec4(texture(u_env, normalize(vec3(1.0, 0.999, 0.3))).rgb, 1.0);
}
"""
SEAMLESS = """
resources:
  env: {kind: cube, format: rgba16f, size: 16}
  probe: {format: rgba16f, size: [4, 4]}
passes:
  - {name: faces, fragment: faces.frag, writes: [env]}
  - {name: probe, fragment: probe.frag, reads: {u_env: env}, writes: [probe]SEAMLESS}
  - {name: show, fragment: show.frag, reads: {u_src: probe}}
"""
SHOW = """
in vec2 v_uv;
out vec4 fragColor;
uniform sampler2D u_src;
void main() { fragColor = texture(u_src, v_uv); }
"""


@pytest.mark.parametrize("seamless", [True, False])
def test_a_pass_can_turn_seamless_cube_filtering_off(gl_ctx: Any, tmp_path: Path, seamless: bool) -> None:
    key = "" if seamless else ", seamless: false"
    root = _write(tmp_path / "seams", SEAMLESS.replace("SEAMLESS", key),
                  {"faces.frag": FACES, "probe.frag": PROBE, "show.frag": SHOW})  # fmt: skip
    out = _render(gl_ctx, root, (4, 4)).astype(float) / 255.0
    red, green = out[..., 0].mean(), out[..., 1].mean()
    if seamless:  # half +X (red), half +Y (green) across the edge
        assert 0.3 < red < 0.7 and 0.3 < green < 0.7, (red, green)
    else:  # +X alone
        assert red == 1.0 and green == 0.0, (red, green)
    # the context is left with seamless filtering on for the passes and effects that follow
    again = _write(tmp_path / "again", SEAMLESS.replace("SEAMLESS", ""),
                   {"faces.frag": FACES, "probe.frag": PROBE, "show.frag": SHOW})  # fmt: skip
    assert 0.3 < _render(gl_ctx, again, (4, 4))[..., 0].mean() / 255.0 < 0.7


def test_seamless_must_be_a_bool(tmp_path: Path) -> None:
    root = _write(tmp_path / "bad", SEAMLESS.replace("SEAMLESS", ", seamless: 0"),
                  {"faces.frag": FACES, "probe.frag": PROBE, "show.frag": SHOW})  # fmt: skip
    with pytest.raises(EffectError, match=r"effect.yaml:7: error: pass 'probe': 'seamless' must be true or false"):
        load_effect(root)


# -- ping-pong passes that leave texels unwritten ---------------------------------------------

INIT = """
out vec4 fragColor;
void main() { fragColor = vec4(1.0, 0.0, 0.0, 1.0); }
"""
GROW = """
out vec4 fragColor;
uniform sampler2D u_src;
void main() { fragColor = texelFetch(u_src, ivec2(gl_FragCoord.xy), 0) + vec4(1.0, 0.0, 0.0, 0.0); }
"""
COPY = """
out vec4 fragColor;
uniform sampler2D u_src;
void main() { fragColor = texelFetch(u_src, ivec2(gl_FragCoord.xy), 0); }
"""
PARTIAL = """
resources:
  acc: {format: r32f, size: [8, 8]}
  result: {format: rgba32f, size: [8, 8]}
passes:
  - {name: init, fragment: init.frag, writes: [acc]}
  - {name: grow, fragment: grow.frag, reads: {u_src: acc}, writes: [acc], repeat: REPEAT, STATE}
  - {name: copy, fragment: copy.frag, reads: {u_src: acc}, writes: [result]}
  - {name: show, fragment: copy.frag, reads: {u_src: result}}
"""


@pytest.mark.parametrize("repeat", [2, 3])
def test_ping_pong_in_a_viewport_keeps_the_texels_outside_it(gl_ctx: Any, tmp_path: Path, repeat: int) -> None:
    yaml = PARTIAL.replace("REPEAT", str(repeat)).replace("STATE", "viewport: [0, 0, 4, 4]")
    root = _write(tmp_path / "vp", yaml, {"init.frag": INIT, "grow.frag": GROW, "copy.frag": COPY})
    renderer = Renderer(gl_ctx, load_effect(root), (8, 8), keep=("copy",))
    try:
        for _ in range(2):  # the second frame starts again from init, whichever texture holds acc
            result = renderer.render(capture=["copy"])
            acc = result.captures["copy"][..., 0]
            np.testing.assert_array_equal(acc[:4, :4], 1 + repeat)
            outside = acc.copy()
            outside[:4, :4] = 1.0
            np.testing.assert_array_equal(outside, 1.0)  # as init left them, not the spare's stale zeros
    finally:
        renderer.release()


def test_ping_pong_with_blending_adds_to_the_previous_iteration(gl_ctx: Any, tmp_path: Path) -> None:
    # dst of each iteration is the texture it draws into: the previous result, not two iterations ago
    yaml = PARTIAL.replace("REPEAT", "3").replace("STATE", "blend: add")
    root = _write(tmp_path / "blend", yaml, {"init.frag": INIT, "grow.frag": GROW, "copy.frag": COPY})
    renderer = Renderer(gl_ctx, load_effect(root), (8, 8), keep=("copy",))
    try:
        acc = renderer.render(capture=["copy"]).captures["copy"][..., 0]
    finally:
        renderer.release()
    np.testing.assert_array_equal(acc, 15.0)  # x -> (x + 1) + x: 1 -> 3 -> 7 -> 15
