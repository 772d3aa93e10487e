"""Equirect HDR images to prefiltered cubes (fxlab.scene.equirect) against their oracles."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fxlab.scene.camera import cube_texel_directions
from fxlab.scene.equirect import (
    direction_to_equirect,
    equirect_to_cube,
    equirect_to_direction,
    prefilter,
    texel_solid_angles,
)

H, W = 64, 128


def _bright_texel(row: int, col: int) -> np.ndarray:
    img = np.full((H, W, 3), 0.01)
    img[row, col] = 1000.0
    return img


def _brightest_direction(cube: np.ndarray) -> np.ndarray:
    dirs = cube_texel_directions(cube.shape[1])
    idx = np.unravel_index(np.argmax(cube[..., 0]), cube.shape[:3])
    return np.asarray(dirs[idx])


def _angle(a: np.ndarray, b: np.ndarray) -> float:
    return math.degrees(math.acos(float(np.clip(np.dot(a, b) / np.linalg.norm(a) / np.linalg.norm(b), -1, 1))))


def test_a_constant_equirect_is_a_constant_cube_at_every_mip() -> None:
    chain = prefilter(equirect_to_cube(np.full((H, W, 3), (0.7, 2.0, 5.0)), 32, rotation=37.0, intensity=2.0))
    assert [c.shape[1] for c in chain] == [32, 16, 8, 4, 2, 1]
    for mip in chain:
        np.testing.assert_allclose(mip, np.broadcast_to((1.4, 4.0, 10.0), mip.shape), rtol=1e-9)


def test_the_mapping_round_trips_and_the_centre_looks_down_minus_z() -> None:
    rng = np.random.default_rng(3)
    d = rng.normal(size=(500, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    np.testing.assert_allclose(equirect_to_direction(*direction_to_equirect(d)), d, atol=1e-12)
    np.testing.assert_allclose(equirect_to_direction(np.array(0.5), np.array(0.5)), (0, 0, -1), atol=1e-12)
    np.testing.assert_allclose(equirect_to_direction(np.array(0.75), np.array(0.5)), (1, 0, 0), atol=1e-12)
    np.testing.assert_allclose(texel_solid_angles(8).sum(), 4 * math.pi, rtol=1e-12)


@pytest.mark.parametrize(("row", "col"), [(32, 64), (20, 100), (50, 7)])
def test_a_bright_texel_lands_in_its_direction(row: int, col: int) -> None:
    want = equirect_to_direction(np.array((col + 0.5) / W), np.array((row + 0.5) / H))
    cube = equirect_to_cube(_bright_texel(row, col), 32)
    assert _angle(_brightest_direction(cube), want) < 4.0  # a texel of the 32² cube is 2.8° at most


@pytest.mark.parametrize("rotation", [90.0, -45.0, 180.0])
def test_rotation_turns_the_bright_texel_by_the_angle_about_y(rotation: float) -> None:
    img = _bright_texel(24, 40)
    d0 = _brightest_direction(equirect_to_cube(img, 32))
    d1 = _brightest_direction(equirect_to_cube(img, 32, rotation=rotation))
    a = math.radians(rotation)
    turned = np.array([math.cos(a) * d0[0] + math.sin(a) * d0[2], d0[1], -math.sin(a) * d0[0] + math.cos(a) * d0[2]])
    assert _angle(d1, turned) < 4.0
    assert abs(d1[1] - d0[1]) < 0.05  # about Y: the height stays
    seen_from_above = math.degrees(math.atan2(d1[0], d1[2]) - math.atan2(d0[0], d0[2]))  # from +Z towards +X
    assert abs((seen_from_above - rotation + 180) % 360 - 180) < 4.0


def test_the_prefiltered_mips_keep_the_integral_and_widen_the_lobe() -> None:
    rng = np.random.default_rng(5)
    img = rng.uniform(0.0, 1.0, (H, W, 3))
    img[10:14, 30:34] = 200.0  # a sun
    chain = prefilter(equirect_to_cube(img, 32))
    total = [(m * texel_solid_angles(m.shape[1])[..., None]).sum(axis=(0, 1, 2)) for m in chain]
    for t in total[1:]:
        np.testing.assert_allclose(t, total[0], rtol=0.01)  # measured: within 0.5% at 32², 0.11% at 64²
    peaks = [m[..., 0].max() / m[..., 0].mean() for m in chain]
    assert all(b < a for a, b in zip(peaks, peaks[1:], strict=False))  # rougher mips: a wider, lower sun
