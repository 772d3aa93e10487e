"""The translucency effect (TECHNIQUES §1) against its oracles, on float targets read back from GL.

Thickness of a unit sphere through the real CLI, methods A and B on one and on two spheres,
the separable blur against scipy, the ramp, the influence term and the wrap remap, plus the
bone and vein layers doing what a designer expects of them.
"""

from __future__ import annotations

import shutil
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from scipy.ndimage import convolve1d, map_coordinates

from fxlab.app.opening import load_values
from fxlab.effects import load_effect
from fxlab.params.values import coerce_value
from fxlab.runtime.executor import Renderer
from fxlab.runtime.render import render_effect
from fxlab.scene.textures import ramp
from tests.helpers import REPO, run_fxlab, write_effect

pytestmark = pytest.mark.gl

EFFECT = REPO / "effects" / "translucency"
HALF = 1.25  # the oracle camera spans [-1.25, 1.25] in x and y
SKIN_THIN = np.array([1.0, 0.75, 0.55])
SKIN_THICK = np.array([0.45, 0.03, 0.02])


def _radius(n: int) -> np.ndarray:
    """Distance from the view axis of each pixel centre of an n x n oracle render."""
    c = -HALF + 2 * HALF * (np.arange(n) + 0.5) / n
    return np.hypot(c[None, :], c[:, None])


def _upsampled(half: np.ndarray, shape: tuple[int, ...]) -> np.ndarray:
    """A half-size map as the full-size passes read it: a filtered (LINEAR, CLAMP) fetch at each
    full-size pixel centre, as scipy map_coordinates order 1, mode "nearest"."""
    h, w = shape[:2]
    y = (np.arange(h) + 0.5) * half.shape[0] / h - 0.5
    x = (np.arange(w) + 0.5) * half.shape[1] / w - 0.5
    yy, xx = np.meshgrid(y, x, indexing="ij")
    return np.stack([map_coordinates(half[..., c], (yy, xx), order=1, mode="nearest")
                     for c in range(half.shape[2])], -1)  # fmt: skip


def _oracle_values(**extra: object) -> dict[str, object]:
    vals, issues = load_values(load_effect(EFFECT), "oracle-sphere", strict=True)
    assert not issues
    return {**vals, **extra}


@pytest.fixture(scope="module")
def renderer(gl_ctx: Any) -> Iterator[Renderer]:
    """One renderer of the shipped effect at 128x128, every intermediate pass kept."""
    r = Renderer(gl_ctx, load_effect(EFFECT), (128, 128), keep=("thickness", "blur_y", "shade"))
    yield r
    r.release()


def _frame(r: Renderer, values: Mapping[str, object], passes: Sequence[str]) -> dict[str, np.ndarray]:
    """Render once with `values` (enum names allowed, as in presets) and read back `passes`."""
    specs = {p.name: p for p in r.effect.params}
    caps = r.render({k: coerce_value(specs[k], v) for k, v in values.items()}, capture=passes).captures
    out = {p: np.asarray(caps[p], dtype=np.float64) for p in passes}
    for p, a in out.items():
        assert np.isfinite(a).all(), f"non-finite values in {p}"
    return out


def _variant(tmp: Path, *, fp32_layers: bool = False, second_sphere: bool = False) -> Path:
    """A copy of the effect with test-only changes to its effect.yaml (the shaders stay the same)."""
    folder = tmp / "translucency"
    shutil.copytree(EFFECT, folder)
    yaml = (folder / "effect.yaml").read_text()

    def edit(old: str, new: str) -> None:
        nonlocal yaml
        assert old in yaml, f"effect.yaml no longer has {old!r}"
        yaml = yaml.replace(old, new)

    if fp32_layers:
        edit("{format: r16f, filter: nearest, size: 0.5}", "{format: r32f, filter: nearest, size: 0.5}")
    if second_sphere:  # a half-size sphere behind the unit one, on the same view rays
        ball = "  ball:  {generator: sphere, segments: [50, 50], radius: 1.0, enabled_by: oracleSphere}\n"
        edit(ball, ball + "  ball2: {generator: sphere, segments: [50, 50], radius: 0.5, translate: [0, 0, -2],"
                          " enabled_by: oracleSphere}\n")  # fmt: skip
        edit("draw: {meshes: [hand, ball]}", "draw: {meshes: [hand, ball, ball2]}")
    (folder / "effect.yaml").write_text(yaml)
    return folder


# -- thickness ----------------------------------------------------------------------------


def test_oracle_sphere_thickness_through_the_cli(tmp_path: Path) -> None:
    raw = tmp_path / "t.npy"
    res = run_fxlab("render", "translucency", "--preset", "oracle-sphere", "--pass", "thickness",
                    "--raw", str(raw), "--size", "256x256")  # fmt: skip
    assert res.returncode == 0, res.stderr
    t = np.load(raw)
    assert t.shape == (128, 128, 2) and t.dtype == np.float32  # measured at half the output size
    assert np.isfinite(t).all()
    r = _radius(128)
    thick = t[..., 0].astype(np.float64)
    err = np.abs(thick - 2 * np.sqrt(np.clip(1 - r * r, 0, None)))
    assert err[r < 0.5].max() <= 0.006
    assert err[r < 0.9].max() <= 0.012
    assert (thick[r > 1.0] == 0.0).all()  # exactly zero outside the silhouette
    assert (t[..., 1] == 0.0).all()  # the oracle scene has no bones


def test_methods_agree_on_a_convex_mesh(renderer: Renderer, tmp_path: Path, gl_ctx: Any) -> None:
    b = _frame(renderer, _oracle_values(allLayers=True), ["thickness"])["thickness"][..., 0]
    a16 = _frame(renderer, _oracle_values(allLayers=False), ["thickness"])["thickness"][..., 0]
    r = _radius(b.shape[0])
    inside = r < 0.97
    # Shipped A stores distances relative to the sphere's centre in fp16: each layer (|value| <= 1)
    # is off by at most one ulp, 2^-11 (llvmpipe truncates; measured 9.76e-4 for the pair at 256^2).
    assert np.abs(a16 - b)[inside].max() <= 2.0**-10 + 1e-5
    assert (a16[r > 1.0] == 0.0).all()
    # With fp32 layers the two methods are the same measurement.
    fp32 = load_effect(_variant(tmp_path, fp32_layers=True))
    r32 = Renderer(gl_ctx, fp32, (128, 128), keep=("thickness",))
    try:
        a32 = _frame(r32, _oracle_values(allLayers=False), ["thickness"])["thickness"][..., 0]
    finally:
        r32.release()
    assert (np.abs(a32 - b) <= 1e-4 * np.maximum(b, 1.0))[inside].all()


def test_two_spheres_on_one_ray(tmp_path: Path, gl_ctx: Any) -> None:
    """B adds both chords; A spans from the front of the first to the back of the second."""
    eff = load_effect(_variant(tmp_path, second_sphere=True))
    rend = Renderer(gl_ctx, eff, (128, 128), keep=("thickness",))
    try:
        b = _frame(rend, _oracle_values(allLayers=True), ["thickness"])["thickness"][..., 0]
        a = _frame(rend, _oracle_values(allLayers=False), ["thickness"])["thickness"][..., 0]
    finally:
        rend.release()
    r = _radius(b.shape[0])
    big = np.sqrt(np.clip(1 - r * r, 0, None))
    small = np.sqrt(np.clip(0.25 - r * r, 0, None))
    both, one = r < 0.4, (r > 0.55) & (r < 0.9)
    assert np.abs(b - (2 * big + 2 * small))[both].max() <= 0.012
    assert np.abs(a - (big + 2.0 + small))[both].max() <= 0.012  # front z = big, back z = -2 - small
    assert np.abs(b - 2 * big)[one].max() <= 0.012
    assert np.abs(a - 2 * big)[one].max() <= 0.012
    assert (a - b)[both].min() > 0.45  # A also counts the gap between them: 2 - big - small >= 0.5


# -- blur ---------------------------------------------------------------------------------


def test_blur_is_scipy_separable_convolution(renderer: Renderer) -> None:
    """At a one-texel step the six merged fetches are the eleven-tap convolution exactly."""
    rng = np.random.default_rng(8)
    weights = rng.uniform(0.0, 0.2, 11)  # asymmetric: a flipped or transposed kernel would show
    out = _frame(renderer, {"blurWeights": tuple(float(w) for w in weights), "blurStep": 1.0}, ["thickness", "blur_y"])
    raw, blurred = out["thickness"], out["blur_y"]
    assert raw[..., 1].max() > 0.02, "the hand's bones should be in G"
    w32 = weights.astype(np.float32).astype(np.float64)  # what the uniform holds
    expected = convolve1d(convolve1d(raw, w32, axis=1, mode="nearest"), w32, axis=0, mode="nearest")
    assert np.abs(blurred - expected).max() <= 1e-5  # R32F targets (thick, blurX, blurred: rg32f)


def _linear_taps(data: np.ndarray, weights: np.ndarray, step: float, axis: int) -> np.ndarray:
    """sum_i w_i data(x + (5 - i) step) along one axis, read between texels linearly (CLAMP)."""
    n = data.shape[axis]
    out = np.zeros_like(data)
    for i, w in enumerate(weights):
        at = np.clip(np.arange(n) + (5 - i) * step, 0, n - 1)
        lo = np.floor(at).astype(int)
        hi = np.minimum(lo + 1, n - 1)
        f = (at - lo).reshape([-1 if k == axis else 1 for k in range(data.ndim)])
        out += w * (np.take(data, lo, axis=axis) * (1 - f) + np.take(data, hi, axis=axis) * f)
    return out


def test_half_texel_taps_merge_exactly_and_wider_ones_do_not(renderer: Renderer) -> None:
    """The shipped step, half a texel (one output pixel): both taps of every merged pair lie
    between the same two texel centres, so the six fetches equal the eleven taps read one by
    one. At a step of 2 the pairs straddle texels and the merged blur departs from it."""
    rng = np.random.default_rng(9)
    weights = rng.uniform(0.0, 0.2, 11)
    w32 = weights.astype(np.float32).astype(np.float64)
    errors = {}
    for step in (0.5, 2.0):
        out = _frame(renderer, {"blurWeights": tuple(float(w) for w in weights), "blurStep": step},
                     ["thickness", "blur_y"])  # fmt: skip
        expected = _linear_taps(_linear_taps(out["thickness"], w32, step, 1), w32, step, 0)
        errors[step] = np.abs(out["blur_y"] - expected).max() / np.abs(expected).max()
    assert errors[0.5] <= 1e-5 and errors[2.0] > 1e-3, errors


# -- shading terms ------------------------------------------------------------------------


@pytest.mark.parametrize("ramp_set", ["Skin", "Wax"])
def test_ramp_lookup_follows_the_generator(renderer: Renderer, ramp_set: str) -> None:
    """Skin is the two-colour ramp: lerp(thin, thick, t); Wax has a middle stop."""
    vals = {"debugView": "Ramp", "rampSet": ramp_set, "thicknessMin": 0.02, "thicknessMax": 0.22}
    out = _frame(renderer, vals, ["blur_y", "shade"])
    shade = out["shade"]
    blurred = _upsampled(out["blur_y"], shade.shape)
    covered = shade[..., 3] > 0
    t = np.clip((blurred[..., 0] - 0.02) / 0.20, 0.0, 1.0)[covered]
    assert t.min() < 0.1 and t.max() == 1.0 and 0.2 < np.median(t) < 0.9, "t should span the ramp"
    if ramp_set == "Skin":
        expected = SKIN_THIN + t[:, None] * (SKIN_THICK - SKIN_THIN)
    else:
        spec = load_effect(EFFECT).spec.resources["rampWax"].args
        row = ramp(**{k: v for k, v in spec.items()})[0, :, :3].astype(np.float64)  # type: ignore[arg-type]
        texel = np.clip(t * row.shape[0] - 0.5, 0, row.shape[0] - 1)  # LINEAR + CLAMP fetch
        expected = np.stack([np.interp(texel, np.arange(row.shape[0]), row[:, k]) for k in range(3)], -1)
    assert np.abs(shade[..., :3][covered] - expected).max() <= 1 / 255


def test_influence_is_one_with_the_light_behind_and_zero_in_front(renderer: Renderer) -> None:
    r = _radius(128)
    terms = {"debugView": "Influence", "influencePower": 4.0, "wrapShiftAmount": 0.2}
    behind = _frame(renderer, _oracle_values(**terms, lightPosition=(0.0, 0.0, -4.0)), ["shade"])["shade"]
    covered = behind[..., 3] > 0
    assert covered[r < 0.98].all() and not covered[r > 1.0].any()
    centre = behind[..., 0][r < 0.02]
    assert np.abs(centre - 1.0).max() <= 2e-3
    # the whole disc against float64 with analytic sphere normals (n = 4, s = 0.2)
    c = -HALF + 2 * HALF * (np.arange(128) + 0.5) / 128
    x, y = np.meshgrid(c, c)
    p = np.stack([x, y, np.sqrt(np.clip(1 - r * r, 0, None))], -1)
    light = p - np.array([0.0, 0.0, -4.0])
    light /= np.linalg.norm(light, axis=-1, keepdims=True)
    wrap = np.clip((np.sum(p * light, -1) + 0.2) / 1.2, 0, 1)
    expected = np.clip(light[..., 2], 0, 1) ** 4 * wrap
    assert np.abs(behind[..., 0] - expected)[r < 0.9].max() <= 0.01
    front = _frame(renderer, _oracle_values(**terms, lightPosition=(0.0, 0.0, 4.0)), ["shade"])["shade"]
    assert (front[..., :3][front[..., 3] > 0] == 0.0).all()


WRAP_PROBE = {
    "effect.yaml": """
        description: evaluates the translucency formulas at chosen inputs
        include_paths: [INCLUDE]
        resources:
          output: {format: rgba32f}
        passes:
          - name: probe
            fragment: probe.frag
    """,
    "probe.frag": """
        #include "skin.glsl"
        out vec4 fragColor;
        void main() {
            float w = 0.1 * floor(gl_FragCoord.x);        // shift 0.0 .. 0.7 across x
            vec3 d = normalize(vec3(0.3, -0.2, 0.9));
            fragColor = vec4(wrapShift(-w, w), wrapShift(0.0, w), wrapShift(1.0, w),
                             influence(d, d, d, 1.0 + w * 10.0, w) - influence(-d, d, d, 4.0, w));
        }
    """,
}


def test_wrap_remap_identities(tmp_path: Path, gl_ctx: Any) -> None:
    files = dict(WRAP_PROBE)
    files["effect.yaml"] = files["effect.yaml"].replace("INCLUDE", str(EFFECT / "common"))
    out = render_effect(write_effect(tmp_path / "probe", files), size=(8, 1), ctx=gl_ctx).image[0]
    w = 0.1 * np.arange(8)
    np.testing.assert_allclose(out[:, 0], 0.0, atol=1e-7)  # wrap(-w) = 0
    np.testing.assert_allclose(out[:, 1], w / (1 + w), atol=1e-6)  # wrap(0) = w / (1 + w)
    np.testing.assert_allclose(out[:, 2], 1.0, atol=1e-6)  # wrap(1) = 1
    np.testing.assert_allclose(out[:, 3], 1.0, atol=1e-5)  # V = L = N: 1; V = -L: 0


# -- layers a designer sees ----------------------------------------------------------------


def test_bones_darken_only_where_they_are(renderer: Renderer) -> None:
    base = {"debugView": "Translucent", "veinStrength": 0.0}
    off = _frame(renderer, {**base, "boneStrength": 0.0}, ["blur_y", "shade"])
    on = _frame(renderer, {**base, "boneStrength": 1.0}, ["shade"])["shade"]
    covered = off["shade"][..., 3] > 0
    bones = _upsampled(off["blur_y"], on.shape)[..., 1] / 0.08  # boneMax
    ratio = on[..., 0][covered] / np.maximum(off["shade"][..., 0][covered], 1e-6)
    expected = 1.0 - np.clip(bones[covered], 0, 1)
    assert np.abs(ratio - expected).max() <= 4e-3
    assert (bones[covered] > 0.25).sum() > 50, "bones should cover part of the hand"


def test_veins_fade_where_the_flesh_is_thick(renderer: Renderer) -> None:
    out = _frame(renderer, {"debugView": "Veins", "veinStrength": 1.0, "thicknessMax": 0.2},
                 ["blur_y", "shade"])  # fmt: skip
    covered = out["shade"][..., 3] > 0
    t = np.clip(_upsampled(out["blur_y"], out["shade"].shape)[..., 0] / 0.2, 0, 1)
    veins = out["shade"][..., 0]
    assert (veins[covered & (t >= 1.0)] == 0.0).all()
    thin, mid = covered & (t < 0.5), covered & (t > 0.5) & (t < 1.0)
    assert veins[thin].max() > 0.15, "veins should show where the flesh is thin"
    assert veins[thin].mean() > veins[mid].mean()


def _hand_thickness(out: dict[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """The blurred thickness at the hand's pixels (where the raw map has flesh), at the raw map's size."""
    raw, blurred = out["thickness"][..., 0], out["blur_y"][..., 0]
    rows = np.arange(raw.shape[0]) * blurred.shape[0] // raw.shape[0]  # the blur may run at another size
    cols = np.arange(raw.shape[1]) * blurred.shape[1] // raw.shape[1]
    return blurred[np.ix_(rows, cols)][raw > 1e-4], raw


@pytest.mark.parametrize("preset", [None, "skin"])
def test_the_thick_limit_fits_the_measured_hand(renderer: Renderer, preset: str | None) -> None:
    """Item 7 of #21: with thicknessMax at 0.18 the palm clamped (38% of hand pixels at the thick
    end); the limit now sits at the hand's measured thickest part, so the ramp's whole range is
    used and under 5% of the hand is clamped."""
    vals = load_values(load_effect(EFFECT), preset, strict=True)[0] if preset else {}
    limit = float(vals.get("thicknessMax", next(p.default for p in renderer.effect.params
                                                if p.name == "thicknessMax")))  # type: ignore[arg-type]
    t, _ = _hand_thickness(_frame(renderer, vals, ["thickness", "blur_y"]))
    assert t.size > 400  # the hand covers hundreds of texels of the (half-size) thickness map
    assert (t >= limit).mean() < 0.05, (limit, np.percentile(t, [50, 90, 99]))
    assert np.percentile(t, 99) > 0.9 * limit  # and the thick end of the ramp is still reached


def test_front_sheen_adds_the_fill_highlight_on_the_camera_side(renderer: Renderer) -> None:
    base = {"debugView": "Final"}
    off = _frame(renderer, {**base, "frontSheen": 0.0}, ["shade"])["shade"]
    on = _frame(renderer, {**base, "frontSheen": 2.0}, ["shade"])["shade"]
    covered = off[..., 3] > 0
    added = on[..., :3] - off[..., :3]
    fill = np.array([0.16, 0.17, 0.20])  # fillColor's default
    assert np.abs(added[~covered]).max() == 0.0
    assert added.min() >= -2e-3  # only ever added
    strength = added[covered] / fill  # Blinn-Phong: the same factor on every channel of the fill colour
    lit = strength.max(axis=1) > 0.05
    assert lit.mean() > 0.2, "the sheen should cover a good part of the hand's front"
    assert np.abs(strength[lit] - strength[lit].mean(axis=1, keepdims=True)).max() < 0.02
    assert strength.max() <= 2.0 + 1e-2 and strength.max() > 1.0  # at most frontSheen, near it at N = H


def test_every_preset_loads_strictly_and_renders(renderer: Renderer) -> None:
    effect = load_effect(EFFECT)
    folder = REPO / "presets" / "translucency"
    names = sorted(p.stem for p in folder.glob("*.yaml"))
    assert {"skin", "wax", "jade", "debug-thickness", "oracle-sphere"} <= set(names)
    assert "default" not in names  # it was skin under a second name; the shader defaults are the skin look
    for name in names:
        vals, issues = load_values(effect, name, strict=True)
        assert not issues, (name, issues)
        hand = renderer.render(vals, capture=["shade"]).captures["shade"][..., 3] > 0
        img = renderer.output_image()[..., :3].astype(np.float64)
        assert img.std() > 5 and hand.any(), f"{name}: blank render"
        if name == "skin":  # the hand glows red against the light
            red, green, blue = img[hand].T
            assert np.median(red) > 100 and (red > green + 30).mean() > 0.9 and (green >= blue).mean() > 0.9
