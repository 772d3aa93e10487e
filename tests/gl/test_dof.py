"""The two-layer hybrid depth of field (chains/dof, TECHNIQUES §6) against its oracles, on float
targets read back from GL.

A probe host uses the real chain and binds its `scene` input to a pass drawing one quad that
fills an orthographic view: a constant, an impulse or a noise pattern, or a colour that says
which layer drew it. `blurOverride` pins the blur factor r so the kernels can be checked
against numpy (scipy's map_coordinates is GL's bilinear CLAMP fetch).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from scipy.ndimage import map_coordinates

from fxlab.effects import load_effect
from fxlab.runtime.executor import Renderer

pytestmark = pytest.mark.gl

PROBE_YAML = """\
name: dofprobe
camera: {type: orthographic, extent: [-1, 1, -1, 1], near: 1, far: 10, target: [0, 0, 0], distance: 3,
         yaw: 0, pitch: 0}
meshes:
  quad: {generator: plane, size: [6, 6], rotate: [90, 0, 0]}
resources:
  output: {format: rgba16f}
  shot: {format: rgba16f}
  shotDepth: {kind: depth}
uses:
  dof: {chain: dof, bind: {scene: probe}}
passes:
  - name: probe
    vertex: fxlab/mesh.vert
    fragment: probe.frag
    draw: {mesh: quad}
    writes: {color: [shot], depth: shotDepth}
    clear: {color: [0, 0, 0, 1], depth: 1.0}
"""
PROBE_FRAG = """\
uniform int probePattern = 0;
uniform ivec2 impulseAt = ivec2(40, 30);
uniform float u_cameraNear;
out vec4 fragColor;
void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    if (probePattern == 0) {
        fragColor = vec4(0.3, 0.6, 0.9, 1.0);
    } else if (probePattern == 1) {
        fragColor = p == impulseAt ? vec4(1.0) : vec4(0.0);
    } else if (probePattern == 2) {
        uint h = (uint(p.x) * 73856093u) ^ (uint(p.y) * 19349663u);
        h = (h ^ (h >> 13u)) * 1274126177u;
        fragColor = vec4(float(h & 1023u), float((h >> 10u) & 1023u), float((h >> 20u) & 1023u), 1023.0) / 1023.0;
    } else {  // which layer drew this: the far layer's near plane is the split (> 1.5 here)
        fragColor = u_cameraNear > 1.5 ? vec4(0.0, 0.0, 1.0, 1.0) : vec4(1.0, 0.0, 0.0, 1.0);
    }
}
"""
# far_blur.frag's kernel at r = 1, in far-layer texels: inner 5 weigh 17, outer 12 weigh 48
INNER = [(0.0, 0.0), (0.5, 0.5), (-0.5, 0.5), (0.5, -0.5), (-0.5, -0.5)]
OUTER = [(1.5, 1.5), (-1.5, 1.5), (1.5, -1.5), (-1.5, -1.5), (2.5, 0.5), (2.5, -0.5), (-2.5, 0.5), (-2.5, -0.5),
         (0.5, 2.5), (-0.5, 2.5), (0.5, -2.5), (-0.5, -2.5)]  # fmt: skip


@pytest.fixture(scope="module")
def probe(tmp_path_factory: pytest.TempPathFactory) -> Path:
    root = tmp_path_factory.mktemp("dofprobe")
    (root / "effect.yaml").write_text(PROBE_YAML)
    (root / "probe.frag").write_text(PROBE_FRAG)
    return root


def _frame(ctx: Any, root: Path, size: tuple[int, int], values: dict[str, Any]) -> tuple[Renderer, Any]:
    renderer = Renderer(ctx, load_effect(root), size)
    result = renderer.render(values, capture=[p.name for p in renderer.plan.passes])
    return renderer, result


def _bilinear(img: np.ndarray, ys: np.ndarray, xs: np.ndarray) -> np.ndarray:
    """GL LINEAR + CLAMP_TO_EDGE at texel coordinates (texel centres at integers), per channel."""
    return np.stack([map_coordinates(img[..., c], (ys, xs), order=1, mode="nearest")
                     for c in range(img.shape[-1])], axis=-1)  # fmt: skip


def test_far_target_is_071_of_the_output(gl_ctx: Any, probe: Path) -> None:
    _, result = _frame(gl_ctx, probe, (128, 96), {"zSplit": 2.0})
    far = result.captures["dof.far"]
    assert far.shape[:2] == (round(0.71 * 96), round(0.71 * 128)) == (68, 91)
    assert result.captures["dof.far_blur"].shape[:2] == (68, 91)
    assert result.captures["dof.near_blur"].shape[:2] == (96, 128)


@pytest.mark.parametrize("r", [0.35, 1.0])
def test_a_constant_image_stays_constant(gl_ctx: Any, probe: Path, r: float) -> None:
    renderer, result = _frame(gl_ctx, probe, (128, 128), {"zSplit": 2.0, "blurOverride": r, "probePattern": 0})
    want = np.array([0.3, 0.6, 0.9, 1.0])
    for name in ("dof.far", "dof.far_blur", "dof.near_blur"):
        img = result.captures[name].astype(np.float64)
        assert np.isfinite(img).all()
        assert np.abs(img - want).max() < 1e-3, name  # fp16 storage of 0.3, 0.6, 0.9


def test_radius_zero_returns_the_far_layer_bit_for_bit(gl_ctx: Any, probe: Path) -> None:
    _, result = _frame(gl_ctx, probe, (128, 128), {"zSplit": 2.0, "blurOverride": 0.0, "probePattern": 2})
    far, blurred = result.captures["dof.far"], result.captures["dof.far_blur"]
    assert far.std() > 0.2  # the noise really is there
    assert np.array_equal(far, blurred)


def test_an_impulse_at_radius_one_sums_to_one_and_matches_the_numpy_kernel(gl_ctx: Any, probe: Path) -> None:
    _, result = _frame(gl_ctx, probe, (128, 128), {"zSplit": 2.0, "blurOverride": 1.0, "probePattern": 1})
    far = result.captures["dof.far"][..., 0].astype(np.float64)
    assert far.sum() == 1.0 and far[30, 40] == 1.0
    out = result.captures["dof.far_blur"][..., 0].astype(np.float64)
    h, w = far.shape
    jj, ii = np.meshgrid(np.arange(h, dtype=float), np.arange(w, dtype=float), indexing="ij")
    want = np.zeros_like(far)
    for offsets, weight in ((INNER, 17.0), (OUTER, 48.0)):
        for ox, oy in offsets:
            want += weight * map_coordinates(far, (jj + oy, ii + ox), order=1, mode="nearest")
    want /= 5 * 17.0 + 12 * 48.0
    assert abs(out.sum() - 1.0) < 2e-3
    assert np.abs(out - want).max() < 5e-4
    assert (out > 0).sum() > 20  # spread over the kernel's footprint, not left as a point


def test_far_pixels_in_the_near_layer_equal_the_upsampled_far_result(gl_ctx: Any, probe: Path) -> None:
    renderer, result = _frame(gl_ctx, probe, (128, 96), {"zSplit": 2.0, "blurOverride": 1.0, "probePattern": 2})
    depth = renderer.read("dof.nearDepth")[..., 0]
    near = renderer.read("dof.near").astype(np.float64)
    out = result.captures["dof.near_blur"].astype(np.float64)
    assert (depth == 1.0).all()  # the quad is behind the split: nothing drawn in the near layer
    assert np.array_equal(out, near)  # not blurred again
    far_blur = result.captures["dof.far_blur"].astype(np.float64)
    fh, fw = far_blur.shape[:2]
    yy, xx = np.meshgrid((np.arange(96) + 0.5) * fh / 96 - 0.5, (np.arange(128) + 0.5) * fw / 128 - 0.5, indexing="ij")
    assert np.abs(near - _bilinear(far_blur, yy, xx)).max() < 4e-3  # GL filter weights are 8-bit on llvmpipe


@pytest.mark.parametrize(("seam", "colour"), [(False, (0.0, 0.0, 1.0)), (True, (1.0, 0.0, 0.0))])
def test_a_quad_exactly_at_the_split(gl_ctx: Any, probe: Path, seam: bool, colour: tuple[float, ...]) -> None:
    """near = 1, split = 3, quad at view distance 3: it lands at depth 1.0 in the near layer.

    LESS keeps the far layer's (blue) pixel there; LESS_EQUAL overwrites it with the near draw (red).
    """
    renderer, _ = _frame(gl_ctx, probe, (64, 64), {"zSplit": 3.0, "probePattern": 3, "seamLessEqual": seam})
    depth = renderer.read("dof.nearDepth")[..., 0]
    near = renderer.read("dof.near")[..., :3].astype(np.float64)
    assert (depth == 1.0).all()
    assert np.abs(near - np.array(colour)).max() < 1e-3


def test_the_near_layer_stops_at_the_split_and_is_blurred(gl_ctx: Any, probe: Path) -> None:
    renderer, result = _frame(gl_ctx, probe, (64, 64), {"zSplit": 5.0, "probePattern": 2, "blurOverride": 1.0})
    depth = renderer.read("dof.nearDepth")[..., 0]
    assert (depth < 1.0).all()  # the quad is nearer than the split: the near layer covers it
    near, out = renderer.read("dof.near"), result.captures["dof.near_blur"]
    assert np.abs(out.astype(np.float64) - near).mean() > 0.05  # r = 1 blurs it
    # the far layer saw nothing (its near plane is the split): only the clear colour
    assert np.array_equal(result.captures["dof.far"][..., :3], np.zeros((45, 45, 3), np.float16))


def test_focus_pulls_change_the_focus_scene(gl_ctx: Any) -> None:
    effect = load_effect("focus")
    renderer = Renderer(gl_ctx, effect, (160, 90))
    near_focus = renderer.render({"focusDistance": 3.0}) and renderer.output_image().astype(np.float64)
    far_focus = renderer.render({"focusDistance": 20.0}) and renderer.output_image().astype(np.float64)
    assert np.abs(near_focus - far_focus).mean() > 0.4  # 8-bit output
    assert (np.abs(near_focus - far_focus).max(axis=-1) > 2).mean() > 0.05


def test_depth_is_linearised_per_layer_so_the_focused_depth_is_not_blurred(gl_ctx: Any, probe: Path) -> None:
    """The quad is at view distance 3 in the far layer (planes 2..10): focused there, r = 0 exactly.

    (An orthographic probe stores depth linearly; the perspective formula would put it at 2.22 and blur it.)
    """
    values = {"zSplit": 2.0, "probePattern": 2, "focusDistance": 3.0}
    _, result = _frame(gl_ctx, probe, (64, 64), values)
    assert np.array_equal(result.captures["dof.far"], result.captures["dof.far_blur"])
    _, result = _frame(gl_ctx, probe, (64, 64), {**values, "focusDistance": 6.0})
    assert not np.array_equal(result.captures["dof.far"], result.captures["dof.far_blur"])


def test_the_blur_factor_follows_the_thin_lens_circle_of_confusion(gl_ctx: Any, probe: Path) -> None:
    """Impulse on the quad at view distance 3: the far blur equals the numpy kernel at the thin-lens r."""
    lens = {"focusDistance": 6.0, "fStop": 2.0, "focalLength": 85.0, "cocMax": 1.0}
    _, result = _frame(gl_ctx, probe, (128, 128), {"zSplit": 2.0, "probePattern": 1, **lens})
    f = lens["focalLength"] / 1000
    coc = (f / lens["fStop"]) * f * abs(3.0 - lens["focusDistance"]) / (3.0 * (lens["focusDistance"] - f))
    r = min(max(coc / (lens["cocMax"] / 1000), 0.0), 1.0)
    assert 0.3 < r < 0.9  # a partial blur, so both the inner offsets and the outer weight depend on r
    far = result.captures["dof.far"][..., 0].astype(np.float64)
    out = result.captures["dof.far_blur"][..., 0].astype(np.float64)
    jj, ii = np.meshgrid(np.arange(far.shape[0], dtype=float), np.arange(far.shape[1], dtype=float), indexing="ij")
    want = np.zeros_like(far)
    for offsets, weight, scale in ((INNER, 17.0, r), (OUTER, 48.0 * r, 1.0)):
        for ox, oy in offsets:
            want += weight * map_coordinates(far, (jj + oy * scale, ii + ox * scale), order=1, mode="nearest")
    want /= 5 * 17.0 + 12 * 48.0 * r
    assert np.abs(out - want).max() < 5e-4  # measured 3e-5 (peak 0.114)
