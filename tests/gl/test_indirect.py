"""effects/indirect against the TECHNIQUES §5 / §7 (soft) oracles, on float read-backs.

Test-only effects under tests/gl/data/indirect_*/ run the effect's own GLSL files (by path or
through include_paths) around probes that expose what the effect computes.
"""

from __future__ import annotations

from collections.abc import Collection, Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from fxlab.app.opening import load_values
from fxlab.effects import Effect, load_effect
from fxlab.gl.context import set_seamless_cube
from fxlab.params.spec import Value
from fxlab.runtime.executor import Renderer
from fxlab.scene.camera import cube_direction, cube_faces_for_directions, cube_texel_directions

pytestmark = pytest.mark.gl

DATA = Path(__file__).resolve().parent / "data"
N = 96  # face size of the radiance cubes
SMALL = 24  # face size of the shipped effect's reduced and blurred cubes
AXES = {"blur_x": np.array([1.0, 0.0, 0.0]), "blur_y": np.array([0.0, 1.0, 0.0]),
        "irradiance": np.array([0.0, 0.0, 1.0])}  # fmt: skip
# the same three blurs in tests/gl/data/indirect_blur with MERGE_TAPS defined
MERGED_AXES = dict(zip(("merged_x", "merged_y", "merged_z"), AXES.values(), strict=True))


def _effect(name: str) -> Effect:
    return load_effect(DATA / name if name.startswith("indirect_") else name)


def _run(ctx: Any, effect: Effect, values: Mapping[str, Value], passes: Collection[str],
         size: tuple[int, int] = (64, 64), seamless: bool = True) -> dict[str, np.ndarray]:  # fmt: skip
    """One frame; the captures of `passes` ("pass" and "pass:resource")."""
    renderer = Renderer(ctx, effect, size, keep=tuple(passes))
    try:
        set_seamless_cube(ctx, seamless)
        result = renderer.render(values, capture=passes)
    finally:
        set_seamless_cube(ctx, True)
        renderer.release()
    for key, data in result.captures.items():
        assert np.all(np.isfinite(data)), key
    return result.captures


def _angle_deg(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    a = a / np.linalg.norm(a, axis=-1, keepdims=True)
    b = b / np.linalg.norm(b, axis=-1, keepdims=True)
    return np.degrees(np.arccos(np.clip(np.sum(a * b, axis=-1), -1.0, 1.0)))


# --- the radiance cube and the lookup ----------------------------------------------------------


@pytest.mark.parametrize("origin", [(0.3, -0.2, 0.15), (-0.9, 0.6, -0.4)])
def test_direction_box_comes_back_within_a_fifth_of_a_degree(gl_ctx: Any, origin: tuple[float, ...]) -> None:
    """Face views follow cube_origin_param; texels and lookups both land on the right direction."""
    caps = _run(gl_ctx, _effect("indirect_probe"), {"probeOrigin": origin}, ["radiance", "lookup"])
    cube = caps["radiance"]
    assert cube.shape == (6, N, N, 4)
    texel_err = _angle_deg(cube[..., :3], cube_texel_directions(N))
    assert texel_err.max() < 0.2, texel_err.max()
    v = caps["lookup:lookups"][..., :3]
    near = caps["lookup:near"][..., :3]
    err = _angle_deg(near, v)
    assert err.max() < 0.2, err.max()
    # the lookup vector is used unnormalised: v and 3.7 v read the same texels
    far = caps["lookup:far"][..., :3]
    assert np.abs(far - near).max() < 1e-5
    # N + C (P - centre) with P - centre = w and C = 1.7 reads direction v + 1.7 w
    w = caps["lookup:bentDir"][..., :3]
    bent_err = _angle_deg(caps["lookup:bent"][..., :3], v + 1.7 * w)
    assert bent_err.max() < 0.2, bent_err.max()


def test_mesh_index_counts_the_draw_list(gl_ctx: Any) -> None:
    ids = _run(gl_ctx, _effect("indirect_probe"), {}, ["mesh_ids"])["mesh_ids"][..., 0]
    assert ids.shape == (16, 32)
    assert np.all(ids[4:12, 10:15] == 0.0) and np.all(ids[4:12, 18:23] == 1.0)
    assert np.all(ids[:, :6] == -1.0) and np.all(ids[:, 27:] == -1.0)


# --- the blur ----------------------------------------------------------------------------------


def blur_weights(half_angle_deg: float, taps: int, sigma_fraction: float,
                 merged: bool = False) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    """The angles and normalised weights cube.glsl's cylinderBlur uses, or with `merged` those of
    cylinderBlurMerged: side taps paired outwards from the centre, each pair one tap at the
    pair's weight-averaged angle carrying both weights."""
    half = np.radians(half_angle_deg)
    sigma = sigma_fraction * half
    k = np.arange(taps)
    phi = half * (2.0 * k / (taps - 1) - 1.0)
    w = np.exp(-0.5 * (phi / sigma) ** 2)
    if merged:
        centre, side = phi[taps // 2 :], w[taps // 2 :]  # the centre (odd taps) and one side
        if taps % 2:
            phi_m, w_m = [0.0], [1.0]
            centre, side = centre[1:], side[1:]
        else:
            phi_m, w_m = [], []
        for j in range(0, len(centre), 2):
            pw = side[j : j + 2]
            p = float(np.sum(pw * centre[j : j + 2]) / np.sum(pw))
            phi_m += [p, -p]
            w_m += [float(np.sum(pw))] * 2
        phi, w = np.array(phi_m), np.array(w_m)
    return phi, w / w.sum()


def blur_matrix(axis: np.ndarray, phi: np.ndarray, w: np.ndarray) -> np.ndarray:
    """M_A = A A^T + c(I - A A^T), c = sum w_k cos phi_k: one pass on a linear field."""
    aat = np.outer(axis, axis)
    return aat + float(np.sum(w * np.cos(phi))) * (np.eye(3) - aat)


BLUR = {"blurHalfAngle": 40.0, "blurTaps": 15, "blurSigma": 0.6}


def test_constant_cube_stays_constant_through_every_pass(gl_ctx: Any) -> None:
    c = (0.25, 0.5, 0.75, 1.0)
    caps = _run(gl_ctx, _effect("indirect_blur"), {**BLUR, "fillBias": c}, ["fill", *AXES, *MERGED_AXES])
    for name in ("fill", *AXES, *MERGED_AXES):
        assert np.abs(caps[name] - np.array(c)).max() < 1e-5, name


@pytest.mark.parametrize("merged", [True, False])
def test_linear_field_matches_the_closed_form_after_each_pass(gl_ctx: Any, merged: bool) -> None:
    """Merged or not, a linear field comes out as the closed form of the kernel actually used."""
    b = np.array([0.5, 0.4, 0.6, 0.7])
    g = np.array([[0.3, -0.1, 0.05], [0.0, 0.25, -0.2], [-0.15, 0.1, 0.3], [0.1, 0.1, 0.1]])  # 4x3
    values = {**BLUR, "fillBias": tuple(b), "fillGainX": tuple(g[:, 0]), "fillGainY": tuple(g[:, 1]),
              "fillGainZ": tuple(g[:, 2])}  # fmt: skip
    axes = MERGED_AXES if merged else AXES
    caps = _run(gl_ctx, _effect("indirect_blur"), values, ["fill", *axes])
    d = cube_texel_directions(N)
    assert np.abs(caps["fill"] - (b + d @ g.T)).max() < 1e-5  # cubeFaceDirection matches GL's faces
    phi, w = blur_weights(BLUR["blurHalfAngle"], BLUR["blurTaps"], BLUR["blurSigma"], merged)
    m = np.eye(3)
    for name, axis in axes.items():
        m = m @ blur_matrix(axis, phi, w)  # out_n(d) = b + G M_1 ... M_n d
        err = np.abs(caps[name] - (b + d @ (g @ m).T)).max()
        # 1.5e-4 measured; the other kernel's closed form misses by 3.3e-4 to 6.9e-4
        assert err < 2.5e-4, (name, err)
    first = next(iter(axes))
    single = blur_matrix(axes[first], phi, w)
    assert np.abs(caps[first] - (b + d @ (g @ single).T)).max() < 2.5e-4


def test_reduced_cube_is_the_box_average_of_the_radiance_cube(gl_ctx: Any) -> None:
    caps = _run(gl_ctx, _effect("indirect"), {}, ["shadow", "downsample"])
    env, small = caps["shadow"], caps["downsample"]
    f = N // SMALL
    box = env.reshape(6, SMALL, f, SMALL, f, 4).mean(axis=(2, 4))
    assert small.shape == (6, SMALL, SMALL, 4)
    assert np.abs(small - box).max() < 2e-3 * max(1.0, float(np.abs(box).max()))  # rgba16f rounding


def test_the_coarse_shadow_caster_stands_in_for_the_figure(gl_ctx: Any, tmp_path: Path) -> None:
    """The shadow cube draws `shadowCaster`, the figure at detail 12, not the detailed one: after
    the reduction and the blurs its shadow alpha is within 0.02 of the detailed figure's (0.011
    measured), the radiance is untouched, and the shadow is there (alpha 0.33 at its darkest)."""
    import shutil

    root = Path(__file__).resolve().parents[2] / "effects" / "indirect"
    yaml = (root / "effect.yaml").read_text(encoding="utf-8")
    assert "draw: {meshes: [shadowCaster]}" in yaml
    folder = tmp_path / "indirect"
    shutil.copytree(root, folder)
    detailed_yaml = yaml.replace("draw: {meshes: [shadowCaster]}", "draw: {meshes: [character]}")
    (folder / "effect.yaml").write_text(detailed_yaml, encoding="utf-8")
    detailed = _run(gl_ctx, load_effect(folder), {}, ["irradiance"])["irradiance"]
    shipped = _run(gl_ctx, _effect("indirect"), {}, ["irradiance"])["irradiance"]
    assert np.abs(shipped[..., :3] - detailed[..., :3]).max() == 0.0
    alpha = np.abs(shipped[..., 3] - detailed[..., 3]).max()
    assert alpha < 0.02, alpha
    assert shipped[..., 3].min() < 0.5 and detailed[..., 3].min() < 0.5


def test_merged_taps_blur_as_the_one_fetch_per_tap_reference(gl_ctx: Any) -> None:
    """effects/indirect's blurs with tap pairs merged against the same kernel fetched tap by
    tap, on the room's radiance reduced to 24x24 as in the effect: within 3% of the range after
    the first pass (sharp edges in its source; 2.2% measured) and 1.5% after all three (0.8%
    measured). At 3.75 degree texels the 3 degree taps are neighbours; with 7 taps (10 degrees,
    2.7 texels apart) the same comparison misses by 17% and 8.5%."""
    passes = ["merged_x", "merged_z", "per_tap_x", "per_tap_z"]
    for values, bounds in (({}, (0.03, 0.015)), ({"blurTaps": 7}, (0.1, 0.05))):
        caps = _run(gl_ctx, _effect("indirect_merge"), values, passes)
        errors = []
        for merged, single in (("merged_x", "per_tap_x"), ("merged_z", "per_tap_z")):
            ref = caps[single][..., :3]
            errors.append(float(np.abs(caps[merged][..., :3] - ref).max() / (ref.max() - ref.min())))
        if values:  # the sensitivity check: pairs of taps several texels apart do not merge
            assert errors[0] > bounds[0] and errors[1] > bounds[1], errors
        else:
            assert 0.0 < errors[0] < bounds[0] and 0.0 < errors[1] < bounds[1], errors


# --- seams -------------------------------------------------------------------------------------


def _border_step(r: np.ndarray, c: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    """One texel into the face from the border row/column (r, c) lies on."""
    if np.all(r == 0):
        return r + 1, c
    if np.all(r == n - 1):
        return r - 1, c
    if np.all(c == 0):
        return r, c + 1
    assert np.all(c == n - 1)
    return r, c - 1


def edge_seam_ratios(cube: np.ndarray) -> dict[tuple[int, int], float]:
    """Per cube edge: median jump between the two border texels facing each other across it,
    over the median difference between each of them and its in-face neighbour one texel in."""
    ratios: dict[tuple[int, int], float] = {}
    n = cube.shape[1]
    centre = (np.arange(n) + 0.5) / n
    beyond = np.full(n, 1.0 + 0.5 / n)
    for face in range(6):
        for s, t in ((beyond, centre), (1.0 - beyond, centre), (centre, beyond), (centre, 1.0 - beyond)):
            other, so, to = cube_faces_for_directions(cube_direction(face, s, t))
            assert len(set(other.tolist())) == 1
            key = (min(face, int(other[0])), max(face, int(other[0])))
            if key in ratios:
                continue
            ra = np.clip((t * n).astype(int), 0, n - 1)
            ca = np.clip((s * n).astype(int), 0, n - 1)
            rb = np.clip((to * n).astype(int), 0, n - 1)
            cb = np.clip((so * n).astype(int), 0, n - 1)
            a0, b0 = cube[face, ra, ca, :3], cube[int(other[0]), rb, cb, :3]
            a1 = cube[face][_border_step(ra, ca, n)][:, :3]
            b1 = cube[int(other[0])][_border_step(rb, cb, n)][:, :3]
            jump = np.linalg.norm(a0 - b0, axis=-1)
            inside = np.concatenate([np.linalg.norm(a0 - a1, axis=-1), np.linalg.norm(b0 - b1, axis=-1)])
            ratios[key] = float(np.median(jump) / np.median(inside))
    assert len(ratios) == 12
    return ratios


def test_blurred_cube_has_no_seams_and_a_per_face_blur_does(gl_ctx: Any) -> None:
    """The effect's irradiance cube, texel by texel across all 12 edges (and the plain per-face
    blur of the same radiance, which must fail the same check)."""
    effect = _effect("indirect")
    real = edge_seam_ratios(_run(gl_ctx, effect, {}, ["irradiance"])["irradiance"])
    assert max(real.values()) <= 1.5, real
    radiance = _run(gl_ctx, _effect("indirect_seams"), {}, ["perface"])["perface"]
    per_face = edge_seam_ratios(radiance)
    assert max(per_face.values()) > 3.0, per_face


def lookup_seam_ratios(probe: np.ndarray) -> np.ndarray:
    """[12] ratios: the step across the edge over the median step elsewhere on the same arc
    (median over 16 arcs per edge). Arcs are sampled at 0.05 deg, about 1/12 of a border texel."""
    steps = np.linalg.norm(np.diff(probe[..., :3], axis=1), axis=-1)  # [192][47]
    crossing = steps[:, 23]
    rest = np.median(np.delete(steps, 23, axis=1), axis=1)
    return np.asarray(np.median((crossing / np.maximum(rest, 1e-9)).reshape(12, 16), axis=1))


def test_lookups_cross_every_edge_smoothly_only_with_seamless_filtering(gl_ctx: Any) -> None:
    effect = _effect("indirect_seams")
    on = _run(gl_ctx, effect, {}, ["probe", "probe_perface"])
    off = _run(gl_ctx, effect, {}, ["probe"], seamless=False)
    smooth = lookup_seam_ratios(on["probe"])
    assert smooth.max() <= 1.5, smooth
    assert lookup_seam_ratios(off["probe"]).min() > 3.0  # every edge shows its seam
    assert lookup_seam_ratios(on["probe_perface"]).min() > 3.0


# --- the soft shadow ---------------------------------------------------------------------------


def test_soft_shadow_mask_is_the_casters_cone_in_alpha_only(gl_ctx: Any) -> None:
    light = np.array([0.2, 0.6, 0.3])
    ball, radius = np.array([1.2, 0.4, -0.7]), 0.5
    caps = _run(gl_ctx, _effect("indirect_shadow"), {"carriedPos": tuple(light), "fillBias": (0.2, 0.4, 0.6, 1.0)},
                ["shadow", "irradiance", "probe"])  # fmt: skip
    mask = caps["shadow"]
    assert np.allclose(mask[..., :3], (0.2, 0.4, 0.6), atol=1e-3)  # colour_mask kept the RGB
    to_ball = ball - light
    half = np.degrees(np.arcsin(radius / np.linalg.norm(to_ball)))
    off_axis = _angle_deg(cube_texel_directions(N), to_ball)
    texel = 90.0 / N  # a border-to-centre upper bound of one texel's angle
    assert np.all(mask[..., 3][off_axis < half - texel] == 0.0)
    assert np.all(mask[..., 3][off_axis > half + texel] == 1.0)
    blurred = caps["irradiance"][..., 3]
    assert blurred.min() >= -1e-3 and blurred.max() <= 1.0 + 1e-3
    behind, opposite = caps["probe"][0, :, 0]
    assert behind < 0.5 and opposite == pytest.approx(1.0, abs=2e-3)


# --- the shipped effect ------------------------------------------------------------------------


def _image(ctx: Any, effect: Effect, values: Mapping[str, Value], size: tuple[int, int] = (160, 120)) -> np.ndarray:
    renderer = Renderer(ctx, effect, size)
    try:
        renderer.render(values)
        return renderer.output_image()[..., :3].astype(np.float64) / 255.0
    finally:
        renderer.release()


def test_indirect_light_tints_the_unlit_side_red(gl_ctx: Any) -> None:
    """The by-eye check in numbers: where no light reaches the character and its lookup leans to
    the toolbox, the small room's image is visibly red and the direct-only preset is black."""
    effect = _effect("indirect")
    default, _ = load_values(effect, "small_room", strict=True)
    direct, _ = load_values(effect, "direct_only", strict=True)
    shadow = _image(gl_ctx, effect, {**default, "characterView": 4})
    lookup = _image(gl_ctx, effect, {**default, "characterView": 3})
    on_character = np.abs(shadow - lookup).max(axis=-1) > 0.0  # only the character's pixels change
    side = on_character & (shadow[..., 0] < 0.02) & (lookup[..., 0] > 0.6)
    assert side.sum() > 30
    lit = _image(gl_ctx, effect, default)[side].mean(axis=0)
    dark = _image(gl_ctx, effect, direct)[side].mean(axis=0)
    assert dark.max() < 0.02, dark
    assert lit.mean() > 0.15 and lit[0] > 1.25 * lit[1] and lit[0] > 1.25 * lit[2], lit


def test_cli_dumps_the_six_blurred_faces_as_floats(gl_ctx: Any, tmp_path: Path) -> None:
    from fxlab.cli import main

    out = tmp_path / "c.npy"
    assert main(["render", "indirect", "--pass", "irradiance", "--raw", str(out), "--size", "64x48"]) == 0
    data = np.load(out)
    assert data.shape == (6, SMALL, SMALL, 4) and data.dtype == np.float32
    assert np.array_equal(data, _run(gl_ctx, _effect("indirect"), {}, ["irradiance"])["irradiance"])


SLIDERS: dict[str, Value] = {
    "lookupScale": 2.5, "blurHalfAngle": 12.0, "blurTaps": 9, "blurSigma": 1.5, "mipBias": 0.0,
    "attFar": 1.0, "radianceGain": 2.0, "cubeCentre": (0.3, 1.2, 0.2), "carriedPos": (-0.3, 1.3, -0.5),
    "shadowAmount": 0.0, "envShadowFloor": 0.0, "indirectAmount": 0.6, "toolboxColor": (0.1, 0.1, 0.9),
}  # fmt: skip


def test_every_look_slider_and_preset_changes_the_image(gl_ctx: Any) -> None:
    effect = _effect("indirect")
    base = _image(gl_ctx, effect, {}, (96, 72))
    for name, value in SLIDERS.items():
        assert effect.param(name) is not None, name
        assert np.abs(_image(gl_ctx, effect, {name: value}, (96, 72)) - base).max() > 0.0, name
    looks = {}
    for preset in ("far", "large_room", "small_room", "direct_only"):
        values, issues = load_values(effect, preset, strict=True)
        assert not issues
        looks[preset] = _image(gl_ctx, effect, values, (96, 72))
    assert np.array_equal(looks["small_room"], base)  # the default is the small room
    for a, b in (("far", "large_room"), ("large_room", "small_room"), ("small_room", "direct_only")):
        assert np.abs(looks[a] - looks[b]).max() > 0.02, (a, b)
