"""The executor on headless llvmpipe: fixed-function state (blend, depth, offset, masks, enabled_by).

Each case is checked against GL's own formulas. Split from the executor suite by topic
(helpers: executor_kit).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from fxlab.effects import load_effect
from fxlab.runtime.executor import Renderer
from tests.gl.executor_kit import run, write_effect

pytestmark = pytest.mark.gl


# -- fixed-function state --------------------------------------------------------------------

CONST = """
out vec4 fragColor;
void main() { fragColor = COLOR; }
"""
DST = np.array([0.2, 0.4, 0.6, 0.5])
SRC = np.array([0.7, 0.1, 0.5, 0.25])
BLENDS: dict[str, tuple[str, Any]] = {
    "add": ("add", SRC + DST),
    "subtract": ("subtract", SRC - DST),
    "reverse_subtract": ("reverse_subtract", DST - SRC),
    "alpha": ("alpha", np.r_[SRC[:3] * SRC[3] + DST[:3] * (1 - SRC[3]), SRC[3] + DST[3] * (1 - SRC[3])]),
    "premultiplied": ("premultiplied", SRC + DST * (1 - SRC[3])),
    "min": ("min", np.minimum(SRC, DST)),
    "max": ("max", np.maximum(SRC, DST)),
    # constant colour times src plus (1 - src) times dst; alpha: src_a * 1 + dst_a * dst_a
    "custom": ("{src: constant_color, dst: one_minus_src_color, src_alpha: one, dst_alpha: dst_alpha, "
               "constant: [0.5, 0.25, 1.0, 0.75]}",
               np.r_[np.array([0.5, 0.25, 1.0]) * SRC[:3] + (1 - SRC[:3]) * DST[:3], SRC[3] + DST[3] * DST[3]]),
    "custom_sub": ("{src: dst_alpha, dst: constant_alpha, op: reverse_subtract, constant: [0, 0, 0, 0.5]}",
                   DST * 0.5 - SRC * DST[3]),
}  # fmt: skip


def test_blend_presets_and_custom_factors(gl_ctx: Any, tmp_path: Path) -> None:
    color = "vec4(" + ", ".join(map(str, SRC)) + ")"
    clear = "[" + ", ".join(map(str, DST)) + "]"
    res = [f"  b_{k}: {{format: rgba32f, size: [4, 4]}}" for k in BLENDS]
    passes = [f"  - {{name: p_{k}, fragment: const.frag, defines: {{COLOR: '{color}'}}, writes: [b_{k}], "
              f"clear: {{color: {clear}}}, blend: {b}}}" for k, (b, _) in BLENDS.items()]  # fmt: skip
    passes.append(f"  - {{name: show, fragment: const.frag, defines: {{COLOR: '{color}'}}}}")
    yaml = "resources:\n" + "\n".join(res) + "\npasses:\n" + "\n".join(passes) + "\n"
    root = write_effect(tmp_path / "blend", yaml, {"const.frag": CONST})
    renderer, result = run(gl_ctx, root, (4, 4), keep=tuple(f"p_{k}" for k in BLENDS))
    try:
        for k, (_, want) in BLENDS.items():
            got = result.captures[f"p_{k}"]
            np.testing.assert_allclose(got, np.broadcast_to(want, got.shape), atol=1e-6, err_msg=k)
    finally:
        renderer.release()


DEPTH_WRITE = """
out vec4 fragColor;
void main() { gl_FragDepth = DEPTH; fragColor = vec4(VALUE, 0.0, 0.0, 1.0); }
"""
# (depth block of the far pass, colour seen, depth kept): the near pass drew 1 at depth 0.3 first
DEPTH_CASES = {
    "less": ("{func: less}", 1.0, 0.3),
    "greater": ("{func: greater}", 2.0, 0.7),
    "greater_nowrite": ("{func: greater, write: false}", 2.0, 0.3),
    "always": ("{func: always}", 2.0, 0.7),
    "never": ("{func: never}", 1.0, 0.3),
    "untested": ("{test: false}", 2.0, 0.7),  # no test, still written: GL's 'always'
    "equal": ("{func: equal}", 1.0, 0.3),
}


def test_depth_test_function_and_write(gl_ctx: Any, tmp_path: Path) -> None:
    res, passes = [], []
    for k, (depth, _, _) in DEPTH_CASES.items():
        res += [f"  c_{k}: {{format: r32f, size: [4, 4]}}", f"  d_{k}: {{kind: depth, format: depth32f, size: [4, 4]}}"]
        passes += [f"  - {{name: near_{k}, fragment: dw.frag, defines: {{DEPTH: 0.3, VALUE: 1.0}}, "
                   f"writes: {{color: [c_{k}], depth: d_{k}}}}}",
                   f"  - {{name: far_{k}, fragment: dw.frag, defines: {{DEPTH: 0.7, VALUE: 2.0}}, "
                   f"writes: {{color: [c_{k}], depth: d_{k}}}, depth: {depth}}}"]  # fmt: skip
    passes.append("  - {name: show, fragment: dw.frag, defines: {DEPTH: 0.5, VALUE: 0.5}}")
    yaml = "resources:\n" + "\n".join(res) + "\npasses:\n" + "\n".join(passes) + "\n"
    root = write_effect(tmp_path / "depth", yaml, {"dw.frag": DEPTH_WRITE})
    renderer, result = run(gl_ctx, root, (4, 4), keep=tuple(f"far_{k}" for k in DEPTH_CASES))
    try:
        for k, (_, color, depth) in DEPTH_CASES.items():
            assert np.all(result.captures[f"far_{k}:c_{k}"] == color), k
            np.testing.assert_allclose(result.captures[f"far_{k}:d_{k}"], depth, atol=1e-7, err_msg=k)
    finally:
        renderer.release()


OFFSET_YAML = """
camera: {type: orthographic, extent: [-1, 1, -1, 1], distance: 3, yaw: 0, pitch: 0, near: 1, far: 5}
meshes:
  card: {generator: plane, size: [4, 4], rotate: [90, 0, 0]}
  tilt: {generator: plane, size: [4, 4], rotate: [60, 0, 0]}
resources:
  flat0: {kind: depth, format: depth24, size: [16, 16]}
  flat1: {kind: depth, format: depth24, size: [16, 16]}
  tilt0: {kind: depth, format: depth32f, size: [16, 16]}
  tilt1: {kind: depth, format: depth32f, size: [16, 16]}
passes:
  - {name: a, vertex: fxlab/mesh.vert, fragment: none.frag, draw: {mesh: card}, writes: {depth: flat0}}
  - {name: b, vertex: fxlab/mesh.vert, fragment: none.frag, draw: {mesh: card}, writes: {depth: flat1},
     polygon_offset: [0, 1000]}
  - {name: c, vertex: fxlab/mesh.vert, fragment: none.frag, draw: {mesh: tilt}, writes: {depth: tilt0}}
  - {name: d, vertex: fxlab/mesh.vert, fragment: none.frag, draw: {mesh: tilt}, writes: {depth: tilt1},
     polygon_offset: [1.5, 0]}
  - {name: show, fragment: none.frag}
"""


def test_polygon_offset_units_and_slope_factor(gl_ctx: Any, tmp_path: Path) -> None:
    root = write_effect(tmp_path / "offset", OFFSET_YAML, {"none.frag": "void main() {}\n"})
    renderer, result = run(gl_ctx, root, (16, 16), keep=("a", "b", "c", "d"))
    try:
        flat0, flat1 = (result.captures[k][..., 0].astype(np.float64) for k in ("a", "b"))
        assert np.allclose(flat0, 0.5, atol=1e-6)  # the card sits halfway between near and far
        units = (flat1 - flat0) / 1000.0  # GL: offset = units * r, r the smallest resolvable step
        assert np.all(units >= 0.9 * 2.0**-24) and np.all(units <= 1.1 * 2.0**-22)
        tilt0, tilt1 = (result.captures[k][..., 0].astype(np.float64) for k in ("c", "d"))
        slope = np.abs(np.diff(tilt0, axis=0)).mean()  # depth change per pixel: the plane tilts along y
        np.testing.assert_allclose(tilt1 - tilt0, 1.5 * slope, rtol=0.02)  # offset = factor * max slope
    finally:
        renderer.release()


MASK_YAML = """
resources:
  one: {format: rgba32f, size: [4, 4]}
  two: {format: rgba32f, size: [4, 4]}
passes:
  - {name: single, fragment: ones.frag, writes: [one], clear: {color: [0.25, 0.5, 0.75, 1.0]},
     color_mask: [true, false, true, false]}
  - {name: both, fragment: ones2.frag, writes: [one, two], clear: {color: [0.25, 0.5, 0.75, 1.0]},
     color_mask: [false, true, false, true]}
  - {name: show, fragment: ones.frag}
"""


def test_color_mask_on_one_and_several_attachments(gl_ctx: Any, tmp_path: Path) -> None:
    files = {"ones.frag": "out vec4 c;\nvoid main() { c = vec4(2.0); }\n",
             "ones2.frag": "out vec4 a;\nout vec4 b;\nvoid main() { a = vec4(2.0); b = vec4(3.0); }\n"}  # fmt: skip
    root = write_effect(tmp_path / "mask", MASK_YAML, files)
    renderer, result = run(gl_ctx, root, (4, 4), keep=("single", "both"))
    try:
        np.testing.assert_array_equal(result.captures["single"][0, 0], [2.0, 0.5, 2.0, 1.0])  # clears ignore masks
        np.testing.assert_array_equal(result.captures["both:one"][0, 0], [0.25, 2.0, 0.75, 2.0])
        np.testing.assert_array_equal(result.captures["both:two"][0, 0], [0.25, 3.0, 0.75, 3.0])
    finally:
        renderer.release()


ENABLED_YAML = """
resources:
  extra: {format: r32f, size: [4, 4]}
  output: {format: rgba32f, size: [4, 4]}
passes:
  - {name: base, fragment: base.frag, writes: [output]}
  - {name: boost, fragment: boost.frag, writes: [output], blend: add, enabled_by: useBoost}
  - {name: overlay, fragment: overlay.frag, writes: [extra], enabled_by: useOverlay}
  - {name: mix, fragment: mix.frag, reads: {u_extra: extra}, writes: [output], blend: add}
"""
ENABLED_FILES = {
    "base.frag": "out vec4 c;\nvoid main() { c = vec4(0.25, 0.0, 0.0, 0.0); }\n",
    "boost.frag": "out vec4 c;\nuniform bool useBoost = false;\nvoid main() { c = vec4(0.5, 0.0, 0.0, 0.0); }\n",
    "overlay.frag": "out vec4 c;\nuniform bool useOverlay = true;\nvoid main() { c = vec4(4.0); }\n",
    "mix.frag": "out vec4 c;\nuniform sampler2D u_extra;\n"
                "void main() { c = vec4(0.0, texelFetch(u_extra, ivec2(0), 0).r, 0.0, 0.0); }\n",
}  # fmt: skip


def test_enabled_by_bool_parameter(gl_ctx: Any, tmp_path: Path) -> None:
    root = write_effect(tmp_path / "enabled", ENABLED_YAML, ENABLED_FILES)
    renderer = Renderer(gl_ctx, load_effect(root), (4, 4))
    try:
        result = renderer.render()  # defaults: boost off, overlay on
        assert result.skipped == ["boost"]
        np.testing.assert_array_equal(renderer.output_image()[0, 0], [0.25, 4.0, 0.0, 0.0])
        result = renderer.render({"useBoost": True, "useOverlay": False})
        assert result.skipped == ["overlay"]  # its target is cleared: mix reads zeros, not last frame's 4
        np.testing.assert_array_equal(renderer.output_image()[0, 0], [0.75, 0.0, 0.0, 0.0])
        result = renderer.render({"useBoost": True}, skip={"base"})  # the workbench's pass switches
        assert result.skipped == ["base"]
        np.testing.assert_array_equal(renderer.output_image()[0, 0], [0.5, 4.0, 0.0, 0.0])
    finally:
        renderer.release()
