"""The executor on headless llvmpipe: every resource kind and format is written and read back.

Split from the executor suite by topic; the shared effect-writing helpers are in executor_kit.
Tolerances are each format's own step where llvmpipe rounds (unorm8, fp16, depth24).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from fxlab.effects import load_effect
from tests.gl.executor_kit import run, texel_uv, write_effect

pytestmark = pytest.mark.gl

COLOR_FORMATS = ("r8", "rg8", "rgba8", "r16f", "rg16f", "rgba16f", "r32f", "rg32f", "rgba32f")


# -- resource kinds and formats --------------------------------------------------------------

PATTERN = """
out vec4 fragColor;
uniform vec2 u_resolution;
uniform int u_face;
uniform int u_layer;
void main() {
    vec2 f = gl_FragCoord.xy / u_resolution;
    vec4 c = vec4(f.x, f.y, f.x * f.y, 1.0 - 0.5 * f.x) * SCALE + OFFSET;
#ifdef KIND
    c.b = float(u_face) + 10.0 * float(u_layer);
#endif
    fragColor = c;
}
"""
DEPTH = """
uniform vec2 u_resolution;
uniform int u_face;
void main() {
    vec2 f = gl_FragCoord.xy / u_resolution;
    gl_FragDepth = 0.5 * f.x + 0.25 * f.y + 0.04 * float(u_face);
}
"""
LAYERED_GEOM = """
layout(triangles) in;
layout(triangle_strip, max_vertices = 9) out;
in vec2 v_uv[];
out vec2 g_uv;
flat out int g_layer;
void main() {
    for (int layer = 0; layer < 3; ++layer) {
        for (int i = 0; i < 3; ++i) {
            gl_Layer = layer;
            g_uv = v_uv[i];
            g_layer = layer;
            gl_Position = gl_in[i].gl_Position;
            EmitVertex();
        }
        EndPrimitive();
    }
}
"""
LAYER_FRAG = """
in vec2 g_uv;
flat in int g_layer;
out vec4 fragColor;
void main() { fragColor = vec4(g_uv, float(g_layer), 1.0); }
"""


def _formats_effect(root: Path) -> Path:
    res, passes = [], []
    for n, fmt in enumerate(COLOR_FORMATS):
        size = "0.5" if n % 2 else "[20, 12]"
        scale, offset = ("1.0", "0.0") if fmt.endswith("8") else ("3.0", "-1.0")
        res.append(f"  t_{fmt}: {{format: {fmt}, size: {size}}}")
        passes.append(f"  - {{name: w_{fmt}, fragment: pattern.frag, defines: {{SCALE: {scale}, OFFSET: {offset}}},"
                      f" writes: [t_{fmt}]}}")  # fmt: skip
    kinds = {"SCALE": "1.0", "OFFSET": "0.0", "KIND": "1"}
    kd = "{" + ", ".join(f"{k}: {v}" for k, v in kinds.items()) + "}"
    res += ["  k_cube: {kind: cube, format: rgba16f, size: [8, 8]}",
            "  k_vol: {kind: 3d, format: rgba32f, size: [8, 6, 4]}",
            "  k_arr: {kind: 2d_array, format: rgba32f, size: [8, 6], layers: 3}",
            "  k_arr2: {kind: 2d_array, format: rgba32f, size: [8, 6], layers: 3}",
            "  k_d24: {kind: depth, format: depth24, size: [16, 8]}",
            "  k_d32: {kind: depth, format: depth32f, size: 0.25}",
            "  k_dc24: {kind: depth_cube, format: depth24, size: 12}",
            "  k_dc32: {kind: depth_cube, format: depth32f, size: 12}"]  # fmt: skip
    passes += [f"  - {{name: w_cube, fragment: pattern.frag, defines: {kd}, writes: [k_cube]}}"]
    passes += [f"  - {{name: w_vol{z}, fragment: pattern.frag, defines: {kd}, writes: [k_vol], layer: {z}}}"
               for z in range(4)]  # fmt: skip
    passes += [f"  - {{name: w_arr, fragment: pattern.frag, defines: {kd}, writes: [k_arr], layer: 1}}",
               "  - {name: w_arr2, geometry: layers.geom, fragment: layer.frag, writes: [k_arr2]}"]  # fmt: skip
    passes += [f"  - {{name: w_{r}, fragment: depth.frag, writes: {{depth: {r}}}, depth: {{test: false}}}}"
               for r in ("k_d24", "k_d32", "k_dc24", "k_dc32")]  # fmt: skip
    passes.append("  - {name: show, fragment: pattern.frag, defines: {SCALE: 1.0, OFFSET: 0.0}, writes: [output]}")
    yaml = "resources:\n" + "\n".join(res) + "\npasses:\n" + "\n".join(passes) + "\n"
    return write_effect(root, yaml, {"pattern.frag": PATTERN, "depth.frag": DEPTH, "layers.geom": LAYERED_GEOM,
                                     "layer.frag": LAYER_FRAG})  # fmt: skip


def _pattern(w: int, h: int, scale: float, offset: float) -> np.ndarray:
    fx, fy = texel_uv(w, h)
    return np.stack([fx, fy, fx * fy, 1.0 - 0.5 * fx], axis=-1) * scale + offset


def test_every_kind_and_format_is_written_and_read_back(gl_ctx: Any, tmp_path: Path) -> None:
    root = _formats_effect(tmp_path / "formats")
    renderer, result = run(gl_ctx, root, (64, 48), keep=tuple(p.name for p in load_effect(root).spec.passes))
    try:
        cap = result.captures
        for n, fmt in enumerate(COLOR_FORMATS):
            w, h = (32, 24) if n % 2 else (20, 12)
            assert renderer.textures[f"t_{fmt}"].size == (w, h), fmt  # relative 0.5 of 64x48, or absolute
            got = cap[f"w_{fmt}"]
            comps = got.shape[-1]
            if fmt.endswith("8"):
                want = np.rint(_pattern(w, h, 1.0, 0.0)[..., :comps] * 255)
                assert got.dtype == np.uint8
                assert np.abs(got.astype(float) - want).max() <= 1, fmt
            else:
                want = _pattern(w, h, 3.0, -1.0)[..., :comps]
                tol = 2e-3 if "16" in fmt else 1e-6
                assert got.dtype == np.float32
                np.testing.assert_allclose(got, want, atol=tol, err_msg=fmt)
        fx, fy = texel_uv(8, 8)
        cube = cap["w_cube"]
        assert cube.shape == (6, 8, 8, 4)
        for face in range(6):
            np.testing.assert_allclose(cube[face, ..., :2], np.stack([fx, fy], -1), atol=1e-3)
            assert np.all(cube[face, ..., 2] == face)
        fx, fy = texel_uv(8, 6)
        vol = cap["w_vol3"]
        assert vol.shape == (4, 6, 8, 4)  # [d][h][w][c]
        for z in range(4):
            np.testing.assert_allclose(vol[z, ..., 0], fx, atol=1e-6)
            assert np.all(vol[z, ..., 2] == 10 * z)  # u_layer is the slice drawn
        arr = cap["w_arr"]
        assert arr.shape == (3, 6, 8, 4)
        assert np.all(arr[1, ..., 2] == 10) and np.all(arr[[0, 2]] == 0)  # one layer written, the rest cleared
        arr2 = cap["w_arr2"]  # a geometry shader routed one draw into every layer
        for layer in range(3):
            np.testing.assert_allclose(arr2[layer, ..., :2], np.stack([fx, fy], -1), atol=1e-5)
            assert np.all(arr2[layer, ..., 2] == layer)
        for name, size, tol in (("k_d24", (16, 8), 2.0**-23), ("k_d32", (16, 12), 1e-7)):
            fx, fy = texel_uv(*size)
            depth = cap[f"w_{name}"]
            assert depth.shape == (size[1], size[0], 1) and depth.dtype == np.float32
            np.testing.assert_allclose(depth[..., 0], 0.5 * fx + 0.25 * fy, atol=tol, rtol=0, err_msg=name)
        fx, fy = texel_uv(12, 12)
        for name, tol in (("k_dc24", 2.0**-23), ("k_dc32", 1e-7)):
            depth = cap[f"w_{name}"]
            assert depth.shape == (6, 12, 12, 1)
            for face in range(6):
                np.testing.assert_allclose(depth[face, ..., 0], 0.5 * fx + 0.25 * fy + 0.04 * face, atol=tol,
                                           rtol=0, err_msg=f"{name} face {face}")  # fmt: skip
    finally:
        renderer.release()
