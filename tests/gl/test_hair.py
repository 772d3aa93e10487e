"""The hair effect (TECHNIQUES §8) against its oracles, on float targets read back from GL.

Morph-then-skin on the GPU against the float64 reference in fxlab.scene.head; a rigid motion
of the head moving every hair point by that motion; a pure blend shape leaving each guide's
offset fixed in its root's frame; visible hair counts per scalp cell against the density map;
cut = 0 hiding every interpolated hair; Kajiya-Kay on the reflection cone.
"""

from __future__ import annotations

import shutil
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from fxlab.effects import load_effect
from fxlab.imageio import save_png
from fxlab.params.values import coerce_value
from fxlab.runtime.executor import Renderer
from fxlab.scene.hair import HEADER_TEXELS
from fxlab.scene.head import Pose, bone_matrices, build_head, deform, surface_frames
from fxlab.scene.textures import generate_texture
from tests.helpers import REPO

pytestmark = pytest.mark.gl

EFFECT = REPO / "effects" / "hair"
PASSES = ("deform", "deform:skinNrm", "deform:skinTan", "strands_luna", "strands_mike")


def _frame(r: Renderer, values: Mapping[str, object], passes: Sequence[str] = PASSES) -> dict[str, np.ndarray]:
    specs = {p.name: p for p in r.effect.params}
    result = r.render({k: coerce_value(specs[k], v) for k, v in values.items()}, capture=passes)
    out = {p: np.asarray(result.captures[p], dtype=np.float64) for p in passes if p in result.captures}
    for p, a in out.items():
        assert np.isfinite(a).all(), f"non-finite values in {p}"
    return out


@pytest.fixture(scope="module")
def renderer(gl_ctx: Any) -> Iterator[Renderer]:
    r = Renderer(gl_ctx, load_effect(EFFECT), (128, 128), keep=("deform", "strands_luna", "strands_mike"))
    yield r
    r.release()


def _strand_data(style: str, strands: int, region: Sequence[float]) -> np.ndarray:
    args = {"style": f"styles/{style}.hair", "strands": strands, "region": list(region)}
    return generate_texture("hair_strands", args, EFFECT).astype(np.float64)


@pytest.fixture(scope="module")
def luna_data() -> np.ndarray:
    return _strand_data("luna", 8192, (0, 1, 0.5, 1))


@pytest.fixture(scope="module")
def mike_data() -> np.ndarray:
    return _strand_data("mike", 4096, (0.25, 0.75, 0.075, 0.35))


def _vertices(a: np.ndarray, n: int) -> np.ndarray:
    return a.reshape(-1, 4)[:n]


POSE = {"jawOpen": 0.7, "cheekPuff": 0.5, "smile": 0.8, "jawAngle": 12.0, "neckYaw": 35.0,
        "neckPitch": -12.0, "neckRoll": 8.0, "headOffset": [0.1, -0.2, 0.05]}  # fmt: skip


def test_morph_then_skin_matches_the_reference(renderer: Renderer) -> None:
    head = build_head((48, 40))
    caps = _frame(renderer, POSE)
    p, n, t = deform(head, Pose.from_values(POSE))
    nv = head.vertex_count
    assert np.abs(_vertices(caps["deform"], nv)[:, :3] - p).max() < 1e-5
    assert np.abs(_vertices(caps["deform:skinNrm"], nv)[:, :3] - n).max() < 1e-5
    gpu_t = _vertices(caps["deform:skinTan"], nv)
    assert np.abs(gpu_t[:, :3] - t).max() < 1e-5
    assert np.array_equal(gpu_t[:, 3], head.mesh.tangents[:, 3])
    rest, _, _ = deform(head, Pose())
    assert np.abs(p - rest).max() > 0.1  # the pose really deforms the head


@pytest.mark.parametrize("beard", [False, True])
def test_rigid_motion_moves_every_hair_by_that_motion(renderer: Renderer, beard: bool) -> None:
    face = {"jawOpen": 0.4, "smile": 0.6, "jawAngle": 8.0, "beard": beard}
    moved = {**face, "neckYaw": 40.0, "neckPitch": 15.0, "neckRoll": -10.0, "headOffset": [0.3, -0.1, 0.2]}
    key = "strands_mike" if beard else "strands_luna"
    a, b = _frame(renderer, face)[key], _frame(renderer, moved)[key]
    # The motion between the two poses is the neck bone's change: M_b M_a^-1.
    na, _ = bone_matrices(Pose.from_values(face))
    nb, _ = bone_matrices(Pose.from_values(moved))
    m = nb @ np.linalg.inv(na)
    used = a[:, 0, 3] >= 0  # every row the pass filled (hidden hairs are computed too)
    pa = a[used, :, :3]
    expected = pa @ m[:3, :3].T + m[:3, 3]
    assert np.abs(b[used, :, :3] - expected).max() < 1e-5
    assert np.abs(b[used, :, :3] - pa).max() > 0.3


def test_a_pure_blend_shape_keeps_each_guide_offset_in_its_root_frame(
    renderer: Renderer, mike_data: np.ndarray
) -> None:
    values = {"jawOpen": 1.0, "cheekPuff": 1.0, "smile": 1.0, "beard": True}
    points = _frame(renderer, values)["strands_mike"]
    head = build_head((48, 40))
    guides = mike_data[:, 0, 3] == 0
    verts = (mike_data[guides, 0, :3] + 0.5).astype(np.int64)
    bary = mike_data[guides, 1, :3]
    p, n, t = deform(head, Pose.from_values(values))
    frames = surface_frames(head, n, t, verts, bary)
    roots = np.einsum("kj,kjc->kc", bary, p[verts])
    gpu = points[guides, :, :3]
    offsets = np.einsum("gcr,gpc->gpr", frames, gpu - roots[:, None, :])
    assert np.abs(offsets - mike_data[guides, HEADER_TEXELS:, :3]).max() < 1e-5
    rest = _frame(renderer, {"beard": True})["strands_mike"][guides, :, :3]
    assert np.abs(gpu - rest).max() > 0.05  # the beard moved with the skin


def _copy(tmp: Path, luna_strands: int = 8192) -> Path:
    """A copy of the effect; fewer Luna strands (mesh, data and points target together) for cheap tests."""
    folder = tmp / "hair"
    shutil.copytree(EFFECT, folder)
    if luna_strands != 8192:
        yaml = (folder / "effect.yaml").read_text()
        for old in ("strands: 8192", "size: [17, 8192]"):
            assert yaml.count(old) >= 1, old
            yaml = yaml.replace(old, old.replace("8192", str(luna_strands)))
        (folder / "effect.yaml").write_text(yaml)
    return folder


def _cell_counts(points: np.ndarray, data: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    interp = data[:, 0, 3] == 1
    cells = data[interp, 3, 2].astype(np.int64)
    shown = points[interp, 0, 3] > 0.5
    return np.bincount(cells, weights=shown), cells


def test_hair_count_per_cell_follows_density_times_area(gl_ctx: Any, tmp_path: Path, mike_data: np.ndarray) -> None:
    folder = _copy(tmp_path)
    u, v = np.meshgrid((np.arange(128) + 0.5) / 128, (np.arange(128) + 0.5) / 128)
    density = np.round(np.clip(0.5 + 0.5 * np.sin(u * 37.0) * np.cos(v * 23.0), 0, 1) * 255) / 255
    save_png(folder / "maps" / "mike_density.png", np.repeat(density[..., None], 3, -1))
    save_png(folder / "maps" / "mike_cut.png", np.ones((8, 8, 3)))
    r = Renderer(gl_ctx, load_effect(folder), (64, 64), keep=("strands_mike",))
    try:
        scale = 2500.0
        points = _frame(r, {"beard": True, "densityScale": scale}, ("strands_mike",))["strands_mike"]
    finally:
        r.release()
    counts, cells = _cell_counts(points, mike_data)
    interp = mike_data[:, 0, 3] == 1
    centre = mike_data[interp, 3, :2]
    area = mike_data[interp, 2, 3]
    col = np.clip((centre[:, 0] * 128).astype(np.int64), 0, 127)
    row = np.clip((centre[:, 1] * 128).astype(np.int64), 0, 127)
    wanted = np.round(density[row, col] * scale * area)
    slots = np.bincount(cells)
    per_cell = np.zeros(len(slots))
    per_cell[cells] = wanted
    expected = np.minimum(per_cell, slots)
    assert np.abs(counts - expected).max() <= 1
    assert (expected < slots).sum() > 0 and expected.sum() > 500  # not all full, not all empty


def test_cut_zero_hides_every_interpolated_hair(gl_ctx: Any, tmp_path: Path) -> None:
    folder = _copy(tmp_path)
    save_png(folder / "maps" / "luna_cut.png", np.zeros((8, 8, 3)))
    r = Renderer(gl_ctx, load_effect(folder), (96, 96), keep=("strands_luna",))
    try:
        hidden = _frame(r, {"showGuides": False}, ("strands_luna",))["strands_luna"]
        picture = r.output_image().copy()
        _frame(r, {"showGuides": False, "showInterpolated": False}, ())
        bald = r.output_image().copy()
        _frame(r, {"showGuides": False, "densityScale": 4000.0}, ())
        still = r.output_image().copy()
    finally:
        r.release()
    assert hidden[:, :, 3].max() == 0.0
    assert hidden[hidden[:, 0, 3] >= 0][:, :, :3].std() > 0.1  # the hidden hairs were still computed
    assert np.array_equal(picture, bald) and np.array_equal(still, bald)


def test_the_shipped_hair_is_visible(renderer: Renderer) -> None:
    caps = _frame(renderer, {})
    shown = caps["strands_luna"][:, 0, 3] > 0.5
    assert shown.sum() > 2000
    img = renderer.output_image()
    _frame(renderer, {"showGuides": False, "showInterpolated": False}, ())
    assert np.abs(renderer.output_image().astype(np.int64) - img.astype(np.int64)).max() > 50


# Parameters whose effect needs another one set first (and the frame time for the animation).
CONTEXT: dict[str, dict[str, object]] = {
    "animSpeed": {"animate": True},
    "marschnerGain": {"hairModel": 1},
    "hairKd": {}, "hairKs": {}, "hairShine": {},
}  # fmt: skip


def _moved(p: Any) -> object:
    """A value well away from the parameter's default."""
    if p.type == "bool":
        return not p.default
    if p.choices:
        return (int(p.default) + 1) % len(p.choices)
    if p.type in ("vec3", "vec4"):
        return tuple(0.9 - 0.8 * float(c) if p.widget == "color" else float(c) + 0.35 for c in p.default)
    lo, hi = float(p.minimum), float(p.maximum)
    d = float(p.default)
    target = lo + 0.8 * (hi - lo) if d < lo + 0.5 * (hi - lo) else lo + 0.2 * (hi - lo)
    return int(round(target)) if p.type == "int" else target


def test_every_parameter_moves_the_image(gl_ctx: Any, tmp_path: Path) -> None:
    from fxlab.runtime.frame import FrameInputs

    folder = _copy(tmp_path, luna_strands=2048)  # a quarter of Luna's strands keeps the test cheap
    r = Renderer(gl_ctx, load_effect(folder), (80, 80))
    inputs = FrameInputs(time=1.3)
    baselines: dict[str, np.ndarray] = {}
    still: list[str] = []
    try:
        for p in r.effect.params:
            if p.widget in ("texture", "none"):
                continue
            base = dict(CONTEXT.get(p.name, {}))
            key = repr(sorted(base.items()))
            if key not in baselines:
                r.render(base, inputs)
                baselines[key] = r.output_image().copy()
            r.render({**base, p.name: coerce_value(p, _moved(p))}, inputs)
            if np.array_equal(r.output_image(), baselines[key]):
                still.append(p.name)
    finally:
        r.release()
    assert not still, f"parameters that do not change the image: {still}"


def test_an_edited_style_or_scalp_map_reloads_and_a_broken_style_keeps_the_last_good_hair(
    gl_ctx: Any, tmp_path: Path
) -> None:
    from fxlab.live.deps import Role, effect_dependencies
    from fxlab.live.policy import plan_reload
    from fxlab.live.watcher import FileChange

    folder = _copy(tmp_path, luna_strands=1024)
    style = folder / "styles" / "luna.hair"
    deps = effect_dependencies(load_effect(folder))
    for path in (style, folder / "maps" / "luna_density.png", folder / "maps" / "luna_cut.png"):
        assert Role.TEXTURE in deps.roles_of(path.resolve())
    assert plan_reload([FileChange(style.resolve(), "d", 1.0)], deps).textures == [style.resolve()]
    r = Renderer(gl_ctx, load_effect(folder), (64, 64), keep=("strands_luna",))
    try:
        before = _frame(r, {}, ("strands_luna",))["strands_luna"]
        lines = style.read_text().splitlines()
        first = next(i for i, line in enumerate(lines) if line and not line.startswith("#"))
        words = lines[first].split()
        words[-2] = f"{float(words[-2]) - 0.3:.5f}"  # drop the first strand's tip by 0.3
        lines[first] = " ".join(words)
        style.write_text("\n".join(lines) + "\n")
        assert r.reload(load_effect(folder)) == []
        after = _frame(r, {}, ("strands_luna",))["strands_luna"]
        assert after[0, -1, 1] == pytest.approx(before[0, -1, 1] - 0.3, abs=0.02)
        lines[first] = lines[first] + " 1.0"  # 3k + 1 points no more
        style.write_text("\n".join(lines) + "\n")
        errors = r.reload(load_effect(folder))
        assert any(f"luna.hair:{first + 1}:" in e for e in errors), errors
        kept = _frame(r, {}, ("strands_luna",))["strands_luna"]
        assert np.array_equal(kept, after)
    finally:
        r.release()


def _opaque(folder: Path) -> Path:
    """The effect as it was before MSAA: single-sample targets, opaque ribbons."""
    yaml = (folder / "effect.yaml").read_text()
    for old in ("  output:       {samples: 4}\n", "{kind: depth, samples: 4}", "    alpha_to_coverage: true"):
        assert old in yaml, old
    yaml = yaml.replace("  output:       {samples: 4}\n", "").replace("{kind: depth, samples: 4}", "{kind: depth}")
    yaml = yaml.replace("    alpha_to_coverage: true", "    alpha_to_coverage: false")
    (folder / "effect.yaml").write_text(yaml)
    return folder


def test_msaa_and_alpha_to_coverage_make_the_strands_soft(gl_ctx: Any, tmp_path: Path) -> None:
    """4x MSAA with coverage alpha brings a 1x hair render closer to a 4x4 supersampled one than opaque ribbons."""
    from fxlab.graph.compile import compile_plan
    from fxlab.runtime.render import render_effect
    from fxlab.runtime.supersample import downsample

    soft = load_effect(_copy(tmp_path / "soft", luna_strands=4096))
    opaque = load_effect(_opaque(_copy(tmp_path / "opaque", luna_strands=4096)))
    hair = compile_plan(soft.spec).planned("hair_luna")
    assert hair is not None and hair.samples == 4 and hair.spec.alpha_to_coverage
    size = (96, 96)

    def linear(img: np.ndarray) -> np.ndarray:
        c = img[..., :3].astype(np.float64) / 255.0
        return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)

    reference = linear(downsample(render_effect(opaque, size=(384, 384), ctx=gl_ctx).image, 4))
    images = {name: render_effect(e, size=size, ctx=gl_ctx).image for name, e in (("opaque", opaque), ("msaa", soft))}
    errors = {name: float(np.abs(linear(img) - reference).mean()) for name, img in images.items()}
    print("hair: mean error vs 4x4 supersampled opaque ribbons:", errors)
    assert errors["msaa"] < 0.85 * errors["opaque"], errors
    assert images["msaa"][..., 3].min() == 255  # coverage alpha only picks samples: the picture stays opaque
