"""Hairstyle files, Bezier chains, guides in surface space and scalp cells (fxlab.scene.hair*), no GL."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
from scipy.interpolate import BPoly

from fxlab.scene.hair import build_hair_set, pack_hair, r2_sequence, ribbon_mesh_arrays, scalp_cells, uv_roots
from fxlab.scene.hair_style import HairStyleError, bezier_chain, format_style, load_style, parse_style, tessellate
from fxlab.scene.head import build_head, head_surface, surface_frames
from fxlab.scene.mesh import SceneError
from fxlab.scene.primitives import generate
from fxlab.scene.textures import generate_texture
from tests.helpers import REPO

STYLES = REPO / "effects" / "hair" / "styles"


def _chain(k: int, seed: int = 0) -> np.ndarray:
    return np.random.default_rng(seed).normal(size=(3 * k + 1, 3))


@pytest.mark.parametrize("k", [1, 2, 5])
def test_bezier_chain_matches_scipy_bpoly_and_hits_its_curve_points_exactly(k: int) -> None:
    c = _chain(k, k)
    s = np.linspace(0.0, k, 301)
    # BPoly: coefficients [degree + 1][intervals][dims], breakpoints 0..k.
    ref = BPoly(np.stack([c[3 * np.arange(k) + i] for i in range(4)]), np.arange(k + 1.0))(s)
    assert np.abs(bezier_chain(c, s) - ref).max() < 1e-6
    joints = bezier_chain(c, np.arange(k + 1.0))
    assert np.array_equal(joints, c[::3])  # exact, not to rounding
    pts = tessellate(c, 16)
    assert pts.shape == (17, 3) and np.array_equal(pts[0], c[0]) and np.array_equal(pts[-1], c[-1])


def test_a_style_round_trips_through_its_text_format() -> None:
    strands = [np.round(_chain(1), 5), np.round(_chain(2, 1), 5)]
    back = parse_style(format_style(strands, "two strands"))
    assert len(back) == 2 and all(np.allclose(a, b, atol=1e-12) for a, b in zip(strands, back, strict=True))


@pytest.mark.parametrize(
    ("text", "line", "words"),
    [
        ("# ok\n0 0 0 1 1 1 2 2 2 3 3 3\n0 0 0 1 x 1 2 2 2 3 3 3\n", 3, "'x' is not a number"),
        ("0 0 0 1 1 1 2 2 2 3 3\n", 1, "do not make x y z points"),
        ("\n\n0 0 0 1 1 1 2 2 2 3 3 3 4 4 4\n", 3, "3k + 1 points"),
        ("0 0 0 1 1 1 2 2 nan 3 3 3\n", 1, "not a finite number"),
    ],
)
def test_a_malformed_control_point_file_names_its_line(text: str, line: int, words: str) -> None:
    with pytest.raises(HairStyleError, match=rf"^luna\.hair:{line}: .*{re.escape(words)}"):
        parse_style(text, "luna.hair")


def test_an_empty_or_unreadable_style_is_refused(tmp_path: Path) -> None:
    with pytest.raises(HairStyleError, match="no strands"):
        parse_style("# nothing\n\n", "x.hair")
    with pytest.raises(HairStyleError, match="cannot read"):
        load_style(tmp_path / "missing.hair")


def test_guides_are_stored_in_the_rest_frame_of_their_root() -> None:
    head = build_head((48, 40))
    strands = load_style(STYLES / "luna.hair")
    hs = build_hair_set(head, strands, segments=16, total=8192, region=(0, 1, 0.5, 1), cell=2)
    pos = head.mesh.positions.astype(np.float64)
    frames = surface_frames(
        head, head.mesh.normals.astype(np.float64), head.mesh.tangents[:, :3].astype(np.float64),
        hs.guide_roots.vertices, hs.guide_roots.bary,
    )  # fmt: skip
    assert np.allclose(np.einsum("gcr,gcs->grs", frames, frames), np.eye(3), atol=1e-9)  # orthonormal
    roots = hs.guide_roots.positions(pos)
    rebuilt = roots[:, None, :] + np.einsum("gcr,gpr->gpc", frames, hs.offsets)
    assert np.abs(rebuilt - hs.guide_points).max() < 1e-12
    # Roots land on the scalp: within a few millimetres of where the style put them.
    assert np.linalg.norm(roots - hs.guide_points[:, 0], axis=1).max() < 0.02
    assert np.abs(hs.offsets[:, 0, :2]).max() < 0.02  # the root offset is along the normal only


def test_uv_roots_land_at_their_uv_on_the_mesh() -> None:
    head = build_head((48, 40))
    uv = np.random.default_rng(3).uniform(0.02, 0.98, size=(500, 2))
    roots = uv_roots(head, uv)
    assert np.all(roots.bary >= -1e-12) and np.allclose(roots.bary.sum(1), 1)
    assert np.abs(roots.positions(head.mesh.uvs.astype(np.float64)) - uv).max() < 1e-6
    # On the faceted mesh, close to the smooth surface it samples.
    on_mesh = roots.positions(head.mesh.positions.astype(np.float64))
    assert np.abs(on_mesh - head_surface(uv[:, 0], uv[:, 1])).max() < 0.02


def test_scalp_cells_tile_the_head_and_their_areas_add_up() -> None:
    head = build_head((48, 40))
    cells = scalp_cells(head, (0, 1, 0, 1), 2)
    assert len(cells.areas) == 24 * 20
    p = head.mesh.positions.astype(np.float64)
    t = head.mesh.indices.astype(np.int64)
    total = 0.5 * np.linalg.norm(np.cross(p[t[:, 1]] - p[t[:, 0]], p[t[:, 2]] - p[t[:, 0]]), axis=1).sum()
    assert cells.areas.sum() == pytest.approx(total, rel=1e-12)
    with pytest.raises(ValueError, match="leaves the head"):
        scalp_cells(head, (0.9, 1.0, 0.0, 1.0), 8)


def test_interpolated_slots_fill_their_cells_and_follow_the_nearest_guide() -> None:
    head = build_head((48, 40))
    strands = load_style(STYLES / "mike.hair")
    hs = build_hair_set(head, strands, segments=8, total=4096, region=(0.25, 0.75, 0.075, 0.35), cell=2)
    per_cell = (4096 - len(strands)) // len(hs.cells.areas)
    assert len(hs.hair_guide) == per_cell * len(hs.cells.areas)
    inside = (hs.hair_uv >= hs.cells.origins[hs.hair_cell]) & (
        hs.hair_uv <= hs.cells.origins[hs.hair_cell] + np.asarray(hs.cells.size)
    )
    assert inside.all()
    pos = head.mesh.positions.astype(np.float64)
    hp, gp = hs.hair_roots.positions(pos), hs.guide_roots.positions(pos)
    d = np.linalg.norm(hp[:, None] - gp[None], axis=2)
    assert np.array_equal(np.argmin(d, axis=1), hs.hair_guide)
    packed = pack_hair(head, hs, 4096)
    assert packed.shape == (4096, 4 + 9, 4)
    assert np.array_equal(packed[:, 0, 3][: len(strands)], np.zeros(len(strands)))
    assert (packed[len(strands) + len(hs.hair_guide) :, 0, 3] == -1).all()
    assert np.array_equal(packed[len(strands) :][: len(hs.hair_guide), 0, :3], hs.hair_roots.vertices)


def test_r2_prefixes_are_well_spread() -> None:
    pts = r2_sequence(64)
    for n in (4, 16, 64):
        d = np.linalg.norm(pts[:n, None] - pts[None, :n], axis=2) + np.eye(n) * 9
        assert d.min() > 0.3 / np.sqrt(n)


def test_ribbons_are_two_triangles_per_segment_with_strand_point_side_vertices() -> None:
    verts, tris = ribbon_mesh_arrays(3, 4)
    assert verts.shape == (3 * 5 * 2, 3) and tris.shape == (3 * 4 * 2, 3)
    assert np.array_equal(verts[2 * 5 * 2 + 3 * 2 + 1], [2, 3, 1])
    strand_of = verts[tris][:, :, 0]
    assert (strand_of == strand_of[:, :1]).all()  # no triangle spans two strands
    mesh = generate("hair_ribbons", {"strands": 3, "segments": 4})
    assert mesh.vertex_count == 30 and mesh.triangle_count == 24


def test_generators_check_their_arguments(tmp_path: Path) -> None:
    with pytest.raises(SceneError, match="style"):
        generate_texture("hair_strands", {}, tmp_path)
    (tmp_path / "bad.hair").write_text("0 0 0 1 1 1\n")
    with pytest.raises(SceneError, match=r"bad\.hair:1:"):
        generate_texture("hair_strands", {"style": "bad.hair"}, tmp_path)
    with pytest.raises(SceneError, match="detail"):
        generate("head", {"detail": [4, 4]})
    rig = generate_texture("head_rig", {})
    assert rig.shape == (12 * 8, 256, 4)
