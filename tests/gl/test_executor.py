"""The executor on headless llvmpipe: every resource kind and format, inputs, draw state, uniforms, errors.

Each test writes a small effect (real effect.yaml and GLSL files) and checks float read-backs
against numpy. Formulas are GL's (blend equations, depth tests, filtering); where llvmpipe
rounds (unorm8, fp16, depth24) the tolerance is the format's own step.
"""

from __future__ import annotations

import ctypes
import ctypes.util
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from scipy import ndimage

from fxlab import imageio
from fxlab.effects import load_effect
from fxlab.runtime.executor import Renderer, RenderError
from fxlab.scene.camera import cube_direction
from fxlab.scene.textures import generate_texture

pytestmark = pytest.mark.gl

COLOR_FORMATS = ("r8", "rg8", "rgba8", "r16f", "rg16f", "rgba16f", "r32f", "rg32f", "rgba32f")


def write_effect(root: Path, yaml: str, files: dict[str, str]) -> Path:
    root.mkdir(parents=True, exist_ok=True)
    (root / "effect.yaml").write_text(yaml)
    for name, text in files.items():
        (root / name).write_text(text)
    return root


def run(ctx: Any, root: Path, size: tuple[int, int], values: dict[str, Any] | None = None,
        keep: tuple[str, ...] = ()) -> tuple[Renderer, Any]:  # fmt: skip
    renderer = Renderer(ctx, load_effect(root), size, keep=keep)
    result = renderer.render(values, capture=[p.name for p in renderer.plan.passes])
    return renderer, result


def texel_uv(w: int, h: int) -> tuple[np.ndarray, np.ndarray]:
    """(fx, fy) at texel centres, [h][w], GL order."""
    fx, fy = np.meshgrid((np.arange(w) + 0.5) / w, (np.arange(h) + 0.5) / h)
    return fx, fy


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


# -- sampling state and inputs ---------------------------------------------------------------

SAMPLING = """
out vec4 outRow;
out vec4 outMip;
uniform sampler2D u_lin;
uniform sampler2D u_near;
uniform sampler2D u_rep;
uniform sampler2D u_mir;
uniform sampler2D u_quad;
uniform sampler2DShadow u_shadow;
uniform sampler2D u_raw;
uniform float us[8];
uniform float refs[8];
void main() {
    int i = int(gl_FragCoord.x);
    vec2 p = vec2(us[i], 0.5);
    outRow = vec4(texture(u_lin, p).r, texture(u_near, p).r, texture(u_rep, p).r, texture(u_mir, p).r);
    outMip = vec4(textureLod(u_quad, vec2(0.25), 1.0).r, textureLod(u_quad, vec2(0.5), 2.0).r,
                  texture(u_shadow, vec3(0.5, 0.5, refs[i])), texture(u_raw, vec2(0.5)).r);
}
"""
FILL_DEPTH = "void main() { gl_FragDepth = 0.5; }\n"
SAMPLING_YAML = """
resources:
  row_lin:  {file: row.npy, format: r32f}
  row_near: {file: row.npy, format: r32f, filter: nearest}
  row_rep:  {file: row.npy, format: r32f, wrap: repeat}
  row_mir:  {file: row.npy, format: r32f, wrap: mirror}
  quad:     {file: quad.npy, format: r32f, mipmaps: true, filter: nearest}
  shadow:   {kind: depth, format: depth24, size: [4, 4], compare: less_equal}
  rawdepth: {kind: depth, format: depth24, size: [4, 4]}
  mips:     {format: rgba32f, size: [8, 1]}
  output:   {format: rgba32f, size: [8, 1]}
passes:
  - {name: fill_shadow, fragment: fill.frag, writes: {depth: shadow}, depth: {test: true, func: always}}
  - {name: fill_raw, fragment: fill.frag, writes: {depth: rawdepth}, depth: {test: true, func: always}}
  - name: probe
    fragment: sampling.frag
    reads: {u_lin: row_lin, u_near: row_near, u_rep: row_rep, u_mir: row_mir, u_quad: quad,
            u_shadow: shadow, u_raw: rawdepth}
    writes: [output, mips]
"""


def _linear(row: np.ndarray, u: float, index: Any) -> float:
    x = u * len(row) - 0.5
    i0 = int(np.floor(x))
    f = x - i0
    return float((1 - f) * row[index(i0)] + f * row[index(i0 + 1)])


def test_filter_wrap_mipmaps_and_compare(gl_ctx: Any, tmp_path: Path) -> None:
    root = write_effect(tmp_path / "sampling", SAMPLING_YAML, {"sampling.frag": SAMPLING, "fill.frag": FILL_DEPTH})
    row = np.array([0.0, 1.0, 2.0, 4.0], dtype=np.float32)
    np.save(root / "row.npy", row[None, :])  # [h=1][w=4]
    quad = np.arange(16, dtype=np.float32).reshape(4, 4) ** 1.5
    np.save(root / "quad.npy", quad)
    us = [0.3, 1.3, -0.2, 0.125, 0.6, 0.9, 2.3, 0.5]
    refs = [0.4, 0.6, 0.5, 0.1, 0.9, 0.49, 0.51, 0.0]
    renderer, result = run(gl_ctx, root, (8, 1), {"us": tuple(us), "refs": tuple(refs)})
    try:
        out, mips = result.captures["probe:output"][0], result.captures["probe:mips"][0]
        n = len(row)

        def mirror(i: int) -> int:
            m = i % (2 * n)
            return m if m < n else 2 * n - 1 - m

        for k, u in enumerate(us):
            want = (_linear(row, u, lambda i: min(max(i, 0), n - 1)),
                    row[min(max(int(np.floor(u * n)), 0), n - 1)],
                    _linear(row, u, lambda i: i % n),
                    _linear(row, u, mirror))  # fmt: skip
            np.testing.assert_allclose(out[k], want, atol=2e-3, err_msg=f"u = {u}")
        assert mips[0, 0] == pytest.approx(quad[:2, :2].mean(), rel=1e-5)  # level 1: 2x2 box average
        assert mips[0, 1] == pytest.approx(quad.mean(), rel=1e-5)  # level 2: the whole texture
        np.testing.assert_array_equal(mips[:, 2], [1.0 if r <= 0.5 else 0.0 for r in refs])  # less_equal
        np.testing.assert_allclose(mips[:, 3], 0.5, atol=2.0**-23)  # compare none reads raw depth
    finally:
        renderer.release()


INPUTS = """
in vec2 v_uv;
out vec4 outImg;
out vec4 outSky;
out vec4 outVol;
out vec4 outRamp;
uniform sampler2D u_img;
uniform samplerCube u_sky;
uniform sampler3D u_vol;
uniform sampler2D u_ramp;
uniform vec3 dirs[12];
uniform vec3 points[12];
void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    int i = p.x;
    outImg = texelFetch(u_img, p, 0);
    outSky = texture(u_sky, dirs[i]);
    outVol = texture(u_vol, points[i]);
    outRamp = texelFetch(u_ramp, ivec2(p.x, 0), 0);
}
"""
INPUTS_YAML = """
resources:
  img:   {file: img.png, filter: nearest}
  sky:   {kind: cube, file: [px.png, nx.png, py.png, ny.png, pz.png, nz.png], filter: nearest}
  cross: {kind: cube, format: rgba16f, file: cross.png}
  vol:   {kind: 3d, format: r32f, file: vol.npy}
  ramp:  {generator: ramp, format: rgba32f, args: {width: 12, thin: [1, 0.75, 0.55], thick: [0.45, 0.03, 0.02]}}
  sky_out:  {format: rgba32f, size: [12, 4]}
  vol_out:  {format: rgba32f, size: [12, 4]}
  ramp_out: {format: rgba32f, size: [12, 4]}
  output:   {format: rgba32f, size: [12, 4]}
passes:
  - name: probe
    fragment: inputs.frag
    reads: {u_img: img, u_sky: sky, u_vol: vol, u_ramp: ramp}
    writes: [output, sky_out, vol_out, ramp_out]
  - {name: cross_user, fragment: cross.frag, reads: {u_cross: cross}, writes: [output]}
"""
CROSS = """
out vec4 fragColor;
uniform samplerCube u_cross;
void main() { fragColor += texture(u_cross, vec3(1.0, 0.0, 0.0)) * 0.0; }
"""


def test_inputs_from_png_six_images_cross_npy_and_generator(gl_ctx: Any, tmp_path: Path) -> None:
    root = write_effect(tmp_path / "inputs", INPUTS_YAML, {"inputs.frag": INPUTS, "cross.frag": CROSS})
    rng = np.random.default_rng(7)
    img = rng.integers(0, 256, (4, 12, 4), dtype=np.uint8)
    imageio.save_png(root / "img.png", img)  # GL order in, flipped to file order on disk
    n = 4
    faces = rng.integers(0, 256, (6, n, n, 4), dtype=np.uint8)
    faces[..., 3] = 255
    for f, name in enumerate(("px", "nx", "py", "ny", "pz", "nz")):
        imageio.save_png(root / f"{name}.png", faces[f][::-1])  # file row 0 = t = 0 (top of the face image)
    cross_file = np.zeros((3 * n, 4 * n, 4), dtype=np.uint8)  # the same faces as a horizontal cross:
    for f, (r, c) in enumerate(((1, 2), (1, 0), (0, 1), (2, 1), (1, 1), (1, 3))):  # +Y on top, -Y below
        cross_file[r * n:(r + 1) * n, c * n:(c + 1) * n] = faces[f]  # file order: top row first
    imageio.save_png(root / "cross.png", cross_file[::-1])
    vol = rng.random((5, 6, 7), dtype=np.float32)  # [d][h][w]
    np.save(root / "vol.npy", vol)
    texels = [(f, (i + 0.5) / n, (j + 0.5) / n) for f in range(6) for i, j in ((0, 3), (2, 1))]
    dirs = tuple(tuple(cube_direction(f, s, t).tolist()) for f, s, t in texels)
    points = rng.random((12, 3)) * 1.2 - 0.1  # some outside [0, 1]: clamped
    values = {"dirs": dirs, "points": tuple(tuple(p) for p in points.tolist())}
    renderer, result = run(gl_ctx, root, (12, 4), values)
    try:
        cap = result.captures
        np.testing.assert_allclose(cap["probe:output"], img / 255.0, atol=1e-6)
        sky = renderer.read("sky")
        np.testing.assert_array_equal(sky, faces)  # [6][t][s][c], +X..-Z
        for k, (f, s, t) in enumerate(texels):  # a GL lookup of the direction lands on that texel
            np.testing.assert_allclose(cap["probe:sky_out"][0, k], faces[f, int(t * n), int(s * n)] / 255.0,
                                       atol=1e-6, err_msg=f"face {f} s {s} t {t}")  # fmt: skip
        np.testing.assert_allclose(renderer.read("cross"), faces / 255.0, atol=1e-3)  # = the six files
        xyz = vol.transpose(2, 1, 0)  # [x][y][z] for map_coordinates
        d, h, w = vol.shape
        coords = [points[:, 0] * w - 0.5, points[:, 1] * h - 0.5, points[:, 2] * d - 0.5]
        want = ndimage.map_coordinates(xyz.astype(np.float64), coords, order=1, mode="nearest")
        np.testing.assert_allclose(cap["probe:vol_out"][0, :, 0], want, atol=2e-3)
        ramp = generate_texture("ramp", {"width": 12, "thin": [1, 0.75, 0.55], "thick": [0.45, 0.03, 0.02],
                                         "channels": 4})  # fmt: skip
        np.testing.assert_allclose(cap["probe:ramp_out"][0], ramp[0], atol=1e-6)
    finally:
        renderer.release()


def test_unreadable_input_is_a_render_error_naming_the_resource(gl_ctx: Any, tmp_path: Path) -> None:
    root = write_effect(tmp_path / "badpng", INPUTS_YAML, {"inputs.frag": INPUTS, "cross.frag": CROSS})
    for name in ("img", "px", "nx", "py", "ny", "pz", "nz", "cross"):
        (root / f"{name}.png").write_bytes(b"not a png")
    np.save(root / "vol.npy", np.zeros((2, 2, 2), np.float32))
    with pytest.raises(RenderError) as info:
        Renderer(gl_ctx, load_effect(root), (12, 4))
    text = str(info.value)
    assert "resource 'img' (effect.yaml:3)" in text and "resource 'sky' (effect.yaml:4)" in text


# -- what passes draw ------------------------------------------------------------------------


def test_meshes_transforms_mrt_viewports_and_culling(gl_ctx: Any) -> None:
    from fxlab.scene.transforms import model_matrix

    n = 128
    renderer = Renderer(gl_ctx, load_effect(Path(__file__).parent / "data" / "draws"), (n, n))
    try:
        result = renderer.render(capture=["gbuffer", "card", "atlas_5", "cull_n", "cull_b", "cull_f"])
        cap = result.captures
        # MRT + depth: a rotated, non-uniformly scaled sphere; normals through u_normalMatrix (mat3)
        normals, world, depth = cap["gbuffer:normals"], cap["gbuffer:world"], cap["gbuffer:depth"][..., 0]
        covered = normals[..., 3] > 0.5
        assert covered.sum() > 3000 and np.all(depth[~covered] == 1.0)
        model = model_matrix((0.1, -0.1, 0.0), (0.0, 30.0, 20.0), (1.6, 0.9, 0.7))
        inv = np.linalg.inv(model)
        p = world[covered][:, :3].astype(np.float64)
        q = p @ inv[:3, :3].T + inv[:3, 3]  # object space: on the unit sphere (facets: just inside)
        assert np.abs(np.linalg.norm(q, axis=1) - 1).max() < 2e-3
        grad = q @ inv[:3, :3]  # the ellipsoid's analytic normal, inv^T q, as rows
        grad /= np.linalg.norm(grad, axis=1, keepdims=True)
        cos = np.clip((grad * normals[covered][:, :3]).sum(1), -1, 1)
        assert np.degrees(np.arccos(cos)).max() < 0.5
        cam = renderer.camera
        clip = np.c_[p, np.ones(len(p))] @ (cam.projection(1.0) @ cam.view()).T
        np.testing.assert_allclose(depth[covered], (clip[:, 2] / clip[:, 3] + 1) / 2, atol=1e-5)
        # a plane moved by its mesh transform covers exactly its rectangle
        c = -2 + (np.arange(n) + 0.5) * 4 / n
        x, y = np.meshgrid(c, c)
        rect = (x > -1.5) & (x < -0.5) & (y > 0.75) & (y < 1.25)
        np.testing.assert_array_equal(cap["card"][..., 0], rect.astype(np.float32))
        # six passes, six viewports of a 3x2 atlas
        atlas = cap["atlas_5"][..., 0]
        for k in range(6):
            x0, y0 = (k % 3) * 16, (k // 3) * 16
            assert np.all(atlas[y0:y0 + 16, x0:x0 + 16] == k + 1), k
        # culling: front faces add 1, back faces 10
        assert set(np.unique(cap["cull_n"])) == {0.0, 11.0}
        assert set(np.unique(cap["cull_b"])) == {0.0, 1.0}
        assert set(np.unique(cap["cull_f"])) == {0.0, 10.0}
        np.testing.assert_array_equal(cap["cull_n"] > 0, cap["cull_b"] > 0)
    finally:
        renderer.release()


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


# -- uniforms --------------------------------------------------------------------------------

UNIFORMS = """
out vec4 o0;
out vec4 o1;
out vec4 o2;
out vec4 o3;
out vec4 o4;
uniform float scalar = 1.5;
uniform int count = 3;
uniform uint big = 7u;
uniform bool flag = false;
uniform bvec2 flags = bvec2(false, true);
uniform ivec3 cells = ivec3(1, 2, 3);
uniform vec3 tint = vec3(0.1, 0.2, 0.3);  // @color
uniform mat3 basis = mat3(1.0);
uniform mat4 xform = mat4(1.0);
uniform vec3 points[3];
uniform float w[11];
void main() {
    o0 = vec4(scalar, float(count), float(big), flag ? 1.0 : 0.0);
    o1 = vec4(float(flags.x), float(flags.y), float(cells.y), float(cells.z));
    o2 = vec4(basis[0][1], basis[1][0], basis[2][1], xform[3][0]);  // m[column][row]
    o3 = vec4(points[0].x, points[1].y, points[2].z, tint.b);
    o4 = vec4(w[0], w[1], w[2], w[3]);  // the rest of w is unused: the active array is shorter
}
"""


def test_uniform_types_arrays_and_column_major_matrices(gl_ctx: Any, tmp_path: Path) -> None:
    yaml = ("resources:\n" + "".join(f"  r{i}: {{format: rgba32f, size: [2, 2]}}\n" for i in range(1, 5))
            + "passes:\n  - {name: u, fragment: u.frag, writes: [output, r1, r2, r3, r4]}\n"
            "  - {name: out, fragment: u.frag, writes: [output]}\n")  # fmt: skip
    yaml = yaml.replace("resources:\n", "resources:\n  output: {format: rgba32f, size: [2, 2]}\n")
    root = write_effect(tmp_path / "uniforms", yaml, {"u.frag": UNIFORMS})
    basis = (1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0)  # column-major: columns (1,2,3), (4,5,6), (7,8,9)
    xform = tuple(float(v) for v in range(16))  # column 3 = (12, 13, 14, 15)
    values = {"scalar": -2.25, "count": 42, "big": 4000000000, "flag": True, "flags": (True, False),
              "cells": (5, -6, 7), "tint": (0.5, 0.6, 0.7), "basis": basis, "xform": xform,
              "points": ((1.0, 2.0, 3.0), (4.0, 5.0, 6.0), (7.0, 8.0, 9.0)),
              "w": tuple(0.5 * k for k in range(11))}  # fmt: skip
    renderer, result = run(gl_ctx, root, (2, 2), values, keep=("u",))
    try:
        cap = result.captures
        np.testing.assert_array_equal(cap["u:output"][0, 0], [-2.25, 42.0, 4e9, 1.0])
        np.testing.assert_array_equal(cap["u:r1"][0, 0], [1.0, 0.0, -6.0, 7.0])
        np.testing.assert_array_equal(cap["u:r2"][0, 0], [2.0, 4.0, 8.0, 12.0])
        np.testing.assert_allclose(cap["u:r3"][0, 0], [1.0, 5.0, 9.0, 0.7], rtol=1e-7)
        np.testing.assert_array_equal(cap["u:r4"][0, 0], [0.0, 0.5, 1.0, 1.5])
        renderer.render()  # defaults from the GLSL initialisers
        np.testing.assert_array_equal(renderer.output_image()[0, 0], [1.5, 3.0, 7.0, 0.0])
    finally:
        renderer.release()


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
