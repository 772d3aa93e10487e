"""Distance volumes and the numpy tracer against TECHNIQUES §2's oracles (no GL)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from scipy.ndimage import distance_transform_edt, map_coordinates

from fxlab.distmap.build import DistmapError, build_volume, danielsson, exact_distance, solid_voxels
from fxlab.distmap.cache import CACHE_DIR, cached_volume, volume_key
from fxlab.distmap.heightmap import load_heightmap
from fxlab.distmap.resource import distance_input
from fxlab.distmap.trace import direction_at_angle, distance_at, trace_brute, trace_distance, trace_offset
from fxlab.scene.noise_fields import fbm, texel_grid


def sinusoid_noise(n: int, seed: int = 0, noise: float = 0.2) -> np.ndarray:
    u, v = texel_grid(n, n)
    return np.asarray(0.5 + 0.3 * np.sin(2 * np.pi * 2 * u) * np.cos(2 * np.pi * 2 * v)
                      + noise * (fbm(u, v, frequency=8, octaves=3, seed=seed) - 0.5))


def rough(n: int, seed: int) -> np.ndarray:
    """Sinusoid plus white noise per texel: many small corners for the propagation to miss."""
    rng = np.random.default_rng(seed)
    y, x = np.mgrid[0:n, 0:n] / n
    return np.asarray(0.5 + 0.25 * np.sin(2 * np.pi * 3 * x) * np.cos(2 * np.pi * 2 * y) + 0.15 * rng.random((n, n)))


# -- oracle 1: Danielsson propagation against the exact EDT --------------------------------------

@pytest.mark.parametrize("n", [32, 64])
@pytest.mark.parametrize("make", [sinusoid_noise, rough])
def test_danielsson_is_within_0_3_voxel_of_the_exact_edt_and_never_below(n: int, make: object) -> None:
    height = make(n, 3)  # type: ignore[operator]
    solid = solid_voxels(height, 16)
    approx = danielsson(solid)
    exact = distance_transform_edt(~solid)
    diff = approx - exact
    assert diff.min() >= -1e-9, "a propagated vector points at a real solid voxel: never shorter than exact"
    assert diff.max() <= 0.3
    assert (np.abs(diff) < 1e-9).mean() >= 0.998


def test_solid_rule_two_bottom_layers_and_heights() -> None:
    h = np.array([[0.0, 0.5], [1.0, 0.26]])
    solid = solid_voxels(h, 8)
    assert solid[:2].all(), "z <= 1 is always solid"
    assert not solid[2, 0, 0] and solid[3, 0, 1] and not solid[4, 0, 1]  # z < h*D: 0.5*8 = 4
    assert solid[7, 1, 0] and solid[2, 1, 1] and not solid[3, 1, 1]  # 0.26*8 = 2.08


def test_volume_stores_distance_over_depth_clipped_to_one() -> None:
    h = sinusoid_noise(32)
    vol = build_volume(h, 16, exact=True)
    ref = np.minimum(distance_transform_edt(~solid_voxels(h, 16)) / 16, 1.0)
    assert vol.dtype == np.float32 and vol.shape == (16, 32, 32)
    np.testing.assert_allclose(vol, ref, atol=1e-6)
    assert vol.max() <= 1.0 and vol[:2].max() == 0.0


def test_exact_uses_scipy_and_danielsson_agrees_after_clipping() -> None:
    h = rough(32, 5)
    a, b = build_volume(h, 16), build_volume(h, 16, exact=True)
    assert np.all(a >= b - 1e-7) and np.max(a - b) <= 0.3 / 16 + 1e-7
    np.testing.assert_array_equal(exact_distance(solid_voxels(h, 16)), distance_transform_edt(~solid_voxels(h, 16)))


# -- oracle 5: tiling --------------------------------------------------------------------------------

def test_tiled_volume_is_the_centre_of_the_3x3_tiling() -> None:
    h = rough(32, 7)
    tiled = build_volume(h, 16, tile=True, exact=True)
    big = np.minimum(distance_transform_edt(~solid_voxels(np.tile(h, (3, 3)), 16)) / 16, 1.0)
    np.testing.assert_allclose(tiled, big[:, 32:64, 32:64], atol=1e-6)
    approx = build_volume(h, 16, tile=True)
    assert np.all(approx >= tiled - 1e-7) and np.max(approx - tiled) <= 0.3 / 16 + 1e-7


@pytest.mark.parametrize("exact", [False, True])
def test_tiling_is_continuous_across_the_wrap(exact: bool) -> None:
    # A distance field changes by at most one voxel between neighbours; across the wrap only
    # a tiled build keeps that, because the untiled one does not see the other edge's solids.
    n = 48
    u, v = texel_grid(n, n)
    h = 0.2 + 0.7 * np.exp(-(((u - 0.03) ** 2) + (v - 0.5) ** 2) / 0.01)  # a bump at the left edge
    for tile, ok in ((True, True), (False, False)):
        vol = build_volume(h, 16, tile=tile, exact=exact) * 16
        jump_x = np.abs(vol[:, :, 0] - vol[:, :, -1]).max()
        jump_y = np.abs(vol[:, 0, :] - vol[:, -1, :]).max()
        inner = np.abs(np.diff(vol, axis=2)).max()
        assert inner <= 1.0 + 1e-5
        assert (jump_x <= 1.0 + 1e-5 and jump_y <= 1.0 + 1e-5) == ok, (tile, jump_x, jump_y)


def test_bad_heightmaps_and_depths_are_refused_with_a_reason() -> None:
    with pytest.raises(DistmapError, match="2-d array"):
        build_volume(np.zeros((2, 2, 2, 2)), 16)
    with pytest.raises(DistmapError, match="NaN"):
        build_volume(np.full((4, 4), np.nan), 16)
    with pytest.raises(DistmapError, match="depth D"):
        build_volume(np.zeros((4, 4)), 1)
    with pytest.raises(DistmapError, match="voxels"):
        build_volume(np.zeros((4096, 4096)), 64)


def test_progress_reports_every_slab_up_to_the_total() -> None:
    seen: list[tuple[int, int]] = []
    build_volume(sinusoid_noise(16), 8, progress=lambda done, total: seen.append((done, total)))
    total = 2 * (8 - 1) + 2 * (16 - 1) + 2 * (16 - 1)
    assert seen[-1] == (total, total) and len(seen) == total


# -- the numpy tracer ------------------------------------------------------------------------------

def test_distance_fetch_matches_scipy_map_coordinates() -> None:
    rng = np.random.default_rng(2)
    vol = rng.random((8, 16, 12))
    p = rng.random((500, 3))
    p[:, 2] = np.clip(p[:, 2], 0.5 / 8, 1 - 0.5 / 8)
    coords = [p[:, 2] * 8 - 0.5, p[:, 1] * 16 - 0.5, p[:, 0] * 12 - 0.5]
    np.testing.assert_allclose(distance_at(vol, p, repeat=False), map_coordinates(vol, coords, order=1,
                                                                                 mode="nearest"), atol=1e-12)
    np.testing.assert_allclose(distance_at(vol, p, repeat=True), map_coordinates(vol, coords, order=1,
                                                                                mode="grid-wrap"), atol=1e-12)


def _starts(count: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.concatenate([rng.random((count, 2)), np.ones((count, 1))], axis=1)


@pytest.mark.parametrize("theta", [0.0, 15.0, 30.0])
def test_16_iterations_land_within_a_texel_of_the_brute_force_march(theta: float) -> None:
    vol = build_volume(sinusoid_noise(64), 16, tile=True).astype(np.float64)
    starts = _starts(2048, 1)
    offset = trace_offset(vol.shape, np.broadcast_to(direction_at_angle(theta, 37.0, vol.shape), starts.shape))
    hit, _ = trace_distance(vol, starts, offset, 16)
    ref = trace_brute(vol, starts, offset, 1024)
    err = np.linalg.norm((hit[:, :2] - ref[:, :2]) * 64, axis=1)
    assert (err <= 1.0).mean() >= 0.99


def test_grazing_rays_run_out_of_iterations() -> None:
    vol = build_volume(sinusoid_noise(64), 16, tile=True).astype(np.float64)
    starts = _starts(1024, 2)
    offset = trace_offset(vol.shape, np.broadcast_to(direction_at_angle(75.0, 37.0, vol.shape), starts.shape))
    ref = trace_brute(vol, starts, offset, 1024)
    share = []
    for it in (8, 16, 32):
        hit, steps = trace_distance(vol, starts, offset, it)
        share.append((np.linalg.norm((hit[:, :2] - ref[:, :2]) * 64, axis=1) <= 1.0).mean())
        assert steps.max() == it  # some rays still move on the last step
    assert share[0] < share[1] < share[2] and share[1] < 0.95


@pytest.mark.parametrize("theta", [0.0, 20.0, 45.0, 60.0])
def test_flat_plane_converges_to_the_analytic_hit(theta: float) -> None:
    depth, n, level = 16, 32, 0.4
    vol = build_volume(np.full((n, n), level), depth, tile=True).astype(np.float64)
    k = int(np.ceil(level * depth))  # solid layers z < level*D
    w0 = (k - 0.5) / depth  # the zero of the interpolated distance: half a voxel above the last solid
    starts = _starts(256, 3)
    dir_tex = direction_at_angle(theta, 120.0, vol.shape)
    offset = trace_offset(vol.shape, np.broadcast_to(dir_tex, starts.shape))
    hit, _ = trace_distance(vol, starts, offset, 16)
    analytic = starts[:, :2] + offset[:, :2] * ((1.0 - w0) / -offset[:, 2:3])
    assert np.abs(hit[:, :2] - analytic).max() <= 1e-4
    assert np.abs(hit[:, 2] - w0).max() <= 1e-4


# -- heightmap files, the cache and the graph input ---------------------------------------------------

def _write_png16(path: Path, h: np.ndarray) -> None:
    Image.fromarray(np.rint(h[::-1] * 65535).astype(np.uint16)).save(path)


def test_heightmaps_load_from_16_bit_png_8_bit_png_exr_and_npy(tmp_path: Path) -> None:
    h = sinusoid_noise(16)
    _write_png16(tmp_path / "h16.png", h)
    Image.fromarray(np.rint(h[::-1] * 255).astype(np.uint8)).save(tmp_path / "h8.png")
    np.save(tmp_path / "h.npy", h.astype(np.float32))
    np.testing.assert_allclose(load_heightmap(tmp_path / "h16.png"), h, atol=1 / 65535)
    np.testing.assert_allclose(load_heightmap(tmp_path / "h8.png"), h, atol=1 / 255)
    np.testing.assert_allclose(load_heightmap(tmp_path / "h.npy"), h, atol=1e-7)
    import OpenEXR

    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
    top_first = np.ascontiguousarray(h[::-1].astype(np.float32))
    OpenEXR.File(header, {"Y": top_first}).write(str(tmp_path / "h.exr"))
    np.testing.assert_allclose(load_heightmap(tmp_path / "h.exr"), h, atol=1e-7)
    rgb = np.ascontiguousarray(np.stack([top_first, 1 - top_first, top_first * 0], axis=-1))
    OpenEXR.File(header, {"RGB": rgb}).write(str(tmp_path / "rgb.exr"))
    np.testing.assert_allclose(load_heightmap(tmp_path / "rgb.exr"), h, atol=1e-7)  # the red channel
    (tmp_path / "bad.exr").write_bytes(b"x")
    with pytest.raises(DistmapError, match=r"bad\.exr: cannot read it"):
        load_heightmap(tmp_path / "bad.exr")
    (tmp_path / "h.tif").write_bytes(b"x")
    with pytest.raises(DistmapError, match=r"h\.tif.*EXR"):
        load_heightmap(tmp_path / "h.tif")
    with pytest.raises(DistmapError, match="missing.png"):
        load_heightmap(tmp_path / "missing.png")


def test_cache_builds_once_and_rebuilds_when_the_heightmap_changes(tmp_path: Path) -> None:
    _write_png16(tmp_path / "height.png", sinusoid_noise(16, 1))
    args = {"height": "height.png", "depth": 8}
    first = distance_input(args, tmp_path, "repeat")
    entries = sorted((tmp_path / CACHE_DIR).glob("distmap-*.npy"))
    assert first.shape == (8, 16, 16, 1) and len(entries) == 1
    mtime = entries[0].stat().st_mtime_ns
    np.testing.assert_array_equal(distance_input(args, tmp_path, "repeat"), first)
    assert entries[0].stat().st_mtime_ns == mtime, "an unchanged heightmap is read from the cache"
    _write_png16(tmp_path / "height.png", sinusoid_noise(16, 2))  # edited
    second = distance_input(args, tmp_path, "repeat")
    assert len(list((tmp_path / CACHE_DIR).glob("distmap-*.npy"))) == 2
    assert not np.array_equal(first, second)
    np.testing.assert_array_equal(second[..., 0], build_volume(load_heightmap(tmp_path / "height.png"), 8, tile=True))


def test_cache_key_covers_every_parameter_and_a_bad_entry_is_rebuilt(tmp_path: Path) -> None:
    h = sinusoid_noise(8)
    keys = {volume_key(h, 8, False, False), volume_key(h, 16, False, False), volume_key(h, 8, True, False),
            volume_key(h, 8, False, True), volume_key(h + 0.01, 8, False, False)}
    assert len(keys) == 5
    key = volume_key(h, 8, False, False)
    calls: list[int] = []

    def build() -> np.ndarray:
        calls.append(1)
        return build_volume(h, 8)

    _, built = cached_volume(tmp_path, key, (8, 8, 8), build)
    assert built
    (tmp_path / CACHE_DIR / f"distmap-{key}.npy").write_bytes(b"not numpy")
    vol, built = cached_volume(tmp_path, key, (8, 8, 8), build)
    assert built and len(calls) == 2 and vol.shape == (8, 8, 8)


def test_a_list_of_heightmaps_stacks_their_volumes_along_the_depth(tmp_path: Path) -> None:
    np.save(tmp_path / "a.npy", sinusoid_noise(16, 1).astype(np.float32))
    args = {"height": ["a.npy", {"generator": "rock", "args": {"size": 16}}], "depth": 8}
    vol = distance_input(args, tmp_path, "repeat")[..., 0]
    assert vol.shape == (16, 16, 16)
    np.testing.assert_array_equal(vol[:8], build_volume(load_heightmap(tmp_path / "a.npy"), 8, tile=True))
    np.testing.assert_array_equal(vol[8:], distance_input({"height": args["height"][1], "depth": 8}, tmp_path,
                                                          "repeat")[..., 0])  # fmt: skip
    with pytest.raises(ValueError, match="one size"):
        distance_input({"height": ["a.npy", {"generator": "rock", "args": {"size": 32}}]}, tmp_path, "repeat")


def test_stacked_layers_trace_like_single_volumes() -> None:
    a, b = build_volume(sinusoid_noise(32, 1), 8, tile=True), build_volume(rough(32, 2), 8, tile=True)
    stacked = np.concatenate([a, b]).astype(np.float64)
    starts = _starts(256, 4)
    dir_tex = direction_at_angle(40.0, 10.0, a.shape)
    for k, single in enumerate((a, b)):
        ref, _ = trace_distance(single.astype(np.float64), starts,
                                trace_offset(single.shape, np.broadcast_to(dir_tex, starts.shape)), 16)  # fmt: skip
        got, _ = trace_distance(stacked, starts, trace_offset(stacked.shape, np.broadcast_to(dir_tex, starts.shape), 2),
                                16, layer=k, layers=2)  # fmt: skip
        np.testing.assert_allclose(got, ref, atol=1e-9)


def test_graph_input_errors_name_the_argument(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="unknown argument 'dpeth'.*depth"):
        distance_input({"height": {"generator": "bricks"}, "dpeth": 8}, tmp_path, "repeat")
    with pytest.raises(ValueError, match="height"):
        distance_input({"depth": 8}, tmp_path, "repeat")
    with pytest.raises(ValueError, match="unknown argument 'rowz'"):
        distance_input({"height": {"generator": "bricks", "args": {"rowz": 3}}}, tmp_path, "repeat")
