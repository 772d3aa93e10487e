"""The executor on headless llvmpipe: sampling state and the inputs an effect reads.

Filtering, wrap modes, mipmaps and depth compare against numpy formulas; inputs from PNG, six
images, a cross, npy and a generator. Split from the executor suite by topic (helpers: executor_kit).
"""

from __future__ import annotations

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
from tests.gl.executor_kit import run, write_effect

pytestmark = pytest.mark.gl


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
