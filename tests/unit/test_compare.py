"""The staged image comparison and its report images, on synthetic images (no GL)."""

from __future__ import annotations

import numpy as np
import pytest

from fxlab.testing.compare import SnapshotSettingsError, Tolerance, as_rgba8, compare_images
from fxlab.testing.report import heat_map, magnified_diff


def _image(seed: int = 0, size: int = 256) -> np.ndarray:
    rng = np.random.default_rng(seed)
    img = rng.integers(40, 216, size=(size, size, 4), dtype=np.uint8)
    img[..., 3] = 255
    return img


def _where(key: str | None) -> str:
    return f"effect.yaml:7 ({key})"


def test_exact_match_passes_at_the_first_stage() -> None:
    a = _image()
    c = compare_images(a, a.copy())
    assert c.passed and c.exact and c.stage == "exact" and not c.reasons


def test_one_level_noise_everywhere_passes_the_gates() -> None:
    a = _image()
    rng = np.random.default_rng(1)
    b = np.clip(a.astype(int) + rng.integers(-1, 2, size=a.shape), 0, 255).astype(np.uint8)
    c = compare_images(b, a)
    assert c.passed and c.stage == "tolerance"
    assert c.metrics["max_diff"] == 1 and c.metrics["rms"] < 1.0


def test_a_wrong_8x8_block_fails_although_the_mean_hardly_moves() -> None:
    a = _image()
    b = a.copy()
    b[100:108, 30:38, :3] = 255 - b[100:108, 30:38, :3]
    mean_shift = abs(float(b.mean()) - float(a.mean())) / float(a.mean())
    assert mean_shift < 0.001  # a mean-only gate would pass this
    c = compare_images(b, a)
    assert not c.passed and c.stage == "gates"
    assert any("of pixels differ" in r for r in c.reasons)
    # the box is reported in PNG coordinates: rows 100..107 from the bottom are 148..155 from the top
    assert c.metrics["bbox"] == [30, 256 - 108, 37, 256 - 101]
    assert c.metrics["differing_pixels"] == 64


def test_one_pixel_far_off_fails_only_the_cap() -> None:
    a = _image()
    b = a.copy()
    b[5, 9, 1] = np.uint8((int(a[5, 9, 1]) + 40) % 256)
    c = compare_images(b, a)
    assert not c.passed
    assert len(c.reasons) == 1 and "cap 32" in c.reasons[0]
    assert c.metrics["worst"] == [9, 255 - 5]


def test_a_uniform_shift_within_the_channel_tolerance_fails_on_rms() -> None:
    a = _image()
    b = a.copy()
    b[..., :3] += 2  # every colour channel two levels up (alpha stays opaque)
    c = compare_images(b, a)
    assert c.metrics["share_within"] == 1.0 and c.metrics["max_diff"] == 2
    assert not c.passed and len(c.reasons) == 1 and c.reasons[0].startswith("RMS difference 1.732")


def test_share_gate_boundary_is_exact() -> None:
    a = np.full((100, 100, 4), 100, dtype=np.uint8)
    tol = Tolerance(channel=2, share=0.999, max=255, rms=100.0)
    b = a.copy()
    b.reshape(-1, 4)[:10, 0] = 110  # 10 of 10000 pixels over: exactly 99.9% within
    assert compare_images(b, a, tol).passed
    b.reshape(-1, 4)[:11, 0] = 110
    assert not compare_images(b, a, tol).passed


def test_alpha_differences_count() -> None:
    a = _image()
    b = a.copy()
    b[:40, :40, 3] = 0
    assert not compare_images(b, a).passed


def test_size_mismatch_is_its_own_stage() -> None:
    c = compare_images(_image(size=64), _image(size=32))
    assert not c.passed and c.stage == "size" and "64x64" in c.reasons[0] and "32x32" in c.reasons[0]


def test_tolerance_overrides_and_their_errors() -> None:
    tol = Tolerance().updated({"channel": 4, "rms": 1.5}, _where)
    assert (tol.channel, tol.share, tol.max, tol.rms) == (4, 0.9995, 32, 1.5)
    with pytest.raises(SnapshotSettingsError, match=r"effect.yaml:7 \(chanel\): unknown tolerance key 'chanel'; "
                                                   r"did you mean 'channel'\?"):
        Tolerance().updated({"chanel": 3}, _where)
    for bad in ({"share": 99.95}, {"channel": 2.5}, {"max": -1}, {"rms": "1"}, {"channel": True}):
        with pytest.raises(SnapshotSettingsError, match="tolerance"):
            Tolerance().updated(bad, _where)
    with pytest.raises(SnapshotSettingsError, match="must be a mapping"):
        Tolerance().updated([1, 2], _where)


def test_as_rgba8_normalises_channels_and_floats() -> None:
    grey = np.array([[[0.5]]], dtype=np.float32)
    assert as_rgba8(grey).tolist() == [[[128, 128, 128, 255]]]
    rg = np.array([[[10, 20]]], dtype=np.uint8)
    assert as_rgba8(rg).tolist() == [[[10, 20, 0, 255]]]
    rgba = np.array([[[1.0, 0.0, 0.25, 0.5]]], dtype=np.float32)
    assert as_rgba8(rgba).tolist() == [[[255, 0, 64, 128]]]


def test_diff_and_heat_map_light_up_exactly_where_pixels_differ() -> None:
    a = _image(size=64)
    b = a.copy()
    b[10:14, 20:30, 0] += 1  # within the channel tolerance: blue in the heat map
    blue = a[40:44, 5:9, 2].astype(int)
    b[40:44, 5:9, 2] = np.where(blue < 128, blue + 100, blue - 100)  # 100 levels, beyond the cap: magenta
    diff, gain = magnified_diff(b, a)
    assert gain == 2  # 255 // 100
    changed = np.any(a != b, axis=2)
    assert np.array_equal(np.any(diff[..., :3] > 0, axis=2), changed)
    one = magnified_diff(b[:30], a[:30])  # only the one-level change: magnified to full white
    assert one[1] == 255 and int(one[0][..., 0].max()) == 255
    heat = heat_map(b, a, channel=2, cap=32)
    assert (heat[10:14, 20:30, :3] == (40, 110, 255)).all()
    assert (heat[40:44, 5:9, :3] == (255, 0, 255)).all()
    untouched = ~changed
    grey = heat[untouched][:, :3]
    assert (grey[:, 0] == grey[:, 1]).all() and int(grey.max()) <= 77  # dimmed golden elsewhere
