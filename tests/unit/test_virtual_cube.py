"""fxlab.scene.virtual_cube, the numpy reference of the virtual cube map (TECHNIQUES §7), without GL."""

from __future__ import annotations

import math

import numpy as np

from fxlab.scene import virtual_cube as vc
from fxlab.scene.camera import cube_direction, cube_texel_directions


def test_the_guard_band_fov_shows_exactly_the_90_degree_square_at_k() -> None:
    assert math.isclose(vc.guard_band_fov(1.0), 90.0)
    fov = vc.guard_band_fov(0.989)
    assert math.isclose(fov, 90.6337, abs_tol=5e-5)
    assert math.isclose(math.tan(math.radians(fov) / 2.0) * 0.989, 1.0)


def test_face_centres_land_on_tile_centres_and_edges_k_inside_them() -> None:
    for face in range(6):
        col, row = face % 3, face // 3
        centre = vc.atlas_uv(cube_direction(face, 0.5, 0.5))
        np.testing.assert_allclose(centre, [(col + 0.5) / 3.0, (row + 0.5) / 2.0], atol=1e-15)
        corner = vc.atlas_uv(cube_direction(face, 1.0 - 1e-12, 1.0 - 1e-12))
        want = [(col + 0.5 + 0.5 * 0.989) / 3.0, (row + 0.5 + 0.5 * 0.989) / 2.0]
        np.testing.assert_allclose(corner, want, atol=1e-9)


def test_every_direction_stays_inside_its_own_tile() -> None:
    d = cube_texel_directions(32).reshape(-1, 3)
    uv = vc.atlas_uv(d, 0.989)
    row, col = vc.atlas_texel(uv)
    faces = np.repeat(np.arange(6), 32 * 32)
    assert np.array_equal(col // vc.FACE_SIZE, faces % 3)
    assert np.array_equal(row // vc.FACE_SIZE, faces // 3)
    band = vc.FACE_SIZE * (1.0 - 0.989) / 2.0  # lookups never reach the guard band
    inside = np.stack([col % vc.FACE_SIZE, row % vc.FACE_SIZE], axis=-1)
    assert inside.min() >= math.floor(band) and inside.max() <= vc.FACE_SIZE - math.floor(band)


def test_d_ref_and_its_inverse() -> None:
    n, f = 0.05, 20.0
    assert math.isclose(float(vc.depth_ref(np.array([n, 0.0, 0.0]), n, f)), 0.0, abs_tol=1e-12)
    assert math.isclose(float(vc.depth_ref(np.array([0.0, -f, 0.0]), n, f)), 1.0, abs_tol=1e-12)
    L = np.array([[0.3, -2.0, 1.0], [4.0, 0.5, -3.9], [-0.1, 0.2, 0.25]])
    d = vc.depth_ref(L, n, f)
    np.testing.assert_allclose(vc.face_distance(d, n, f), np.abs(L).max(axis=1), rtol=1e-12)
    # the same as the projection: window depth of the point at distance ma on the face axis
    ma = np.abs(L).max(axis=1)
    ndc = ((f + n) / (f - n) * ma - 2.0 * f * n / (f - n)) / ma
    np.testing.assert_allclose(d, 0.5 * ndc + 0.5, rtol=1e-12)


def test_face_view_cuts_one_tile() -> None:
    atlas = np.arange(vc.ATLAS_SIZE[1] * vc.ATLAS_SIZE[0], dtype=np.float64).reshape(vc.ATLAS_SIZE[1], vc.ATLAS_SIZE[0])
    tile = vc.face_view(atlas, 4)  # column 1, row 1
    assert tile.shape == (vc.FACE_SIZE, vc.FACE_SIZE)
    assert tile[0, 0] == atlas[vc.FACE_SIZE, vc.FACE_SIZE]
