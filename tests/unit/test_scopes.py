"""The viewer's histogram on images with known values."""

from __future__ import annotations

import numpy as np
import pytest

from fxlab.app.scopes import histogram


def test_an_8_bit_image_bins_its_codes_over_0_to_1() -> None:
    image = np.zeros((4, 8, 4), np.uint8)
    image[:, :4, :3] = 255  # half white, half black
    h = histogram(image, bins=4)
    assert h.counts == (16, 0, 0, 16) and (h.lo, h.hi) == (0.0, 1.0)
    image[:, :, 0] = 128  # red only moves its own channel
    assert histogram(image, bins=2, channel="red").counts == (0, 32)
    assert histogram(image, bins=2, channel="alpha").counts == (32, 0)  # alpha 0 in this image


def test_hdr_values_extend_the_range_and_non_finite_ones_are_left_out() -> None:
    data = np.zeros((2, 2, 3), np.float32)
    data[0, 0] = 4.0  # a highlight at 4
    data[1, 1] = np.nan
    h = histogram(data, bins=4)
    assert (h.lo, h.hi) == (0.0, 4.0) and h.counts == (2, 0, 0, 1)
    with pytest.raises(ValueError, match="channel must be one of"):
        histogram(data, channel="hue")


def test_the_waveform_counts_each_column_by_level() -> None:
    from fxlab.app.scopes import parade, scope_picture, waveform

    image = np.zeros((4, 6, 3), np.uint8)
    image[:, :3] = 255  # left half white
    image[0, 4] = (255, 0, 0)  # one red texel in column 4
    wf = waveform(image, bins=4)
    assert wf.counts.shape == (4, 6)
    assert wf.counts[3, :3].tolist() == [4, 4, 4] and wf.counts[0, 3].tolist() == 4  # white top, black bottom
    red_lum = int(0.2126 * 4)  # Rec. 709 luminance of pure red falls in bin 0 of 4
    assert wf.counts[red_lum, 4] == 4
    r, g, b = parade(image, bins=4)
    assert r.counts[3, 4] == 1 and g.counts[3, 4] == 0 and b.counts[0, 4] == 4
    grouped = waveform(image, bins=4, columns=2)  # columns 0-2 and 3-5
    assert grouped.counts[:, 0].tolist() == [0, 0, 0, 12] and grouped.counts.sum() == 24
    hdr = np.full((2, 2, 3), 3.0, np.float32)
    hdr[0, 0] = np.nan
    assert waveform(hdr, bins=4).counts[3].sum() == 3  # above 1 clips into the top bin; NaN left out
    picture = scope_picture([r, g, b])
    assert picture.shape == (4, 3 * 6 + 2 * 2, 4) and picture.dtype == np.uint8
    assert picture[3, 4, 0] > 0 and picture[3, 4, 1] < picture[3, 4, 0]  # red trace where red is


def test_channel_histograms_share_a_range_and_depth_leaves_the_clear_value_out() -> None:
    from fxlab.app.scopes import channel_histograms, linearise_depth

    data = np.zeros((1, 2, 3), np.float32)
    data[0, 0] = (4.0, 0.5, 0.25)
    hs = channel_histograms(data, bins=4)
    assert {(h.lo, h.hi) for h in hs.values()} == {(0.0, 4.0)}
    assert hs["red"].counts == (1, 0, 0, 1) and hs["green"].counts == (2, 0, 0, 0)
    z = linearise_depth(np.array([0.0, 0.5, 1.0]), 0.1, 100.0)
    assert z[0] == 0.1 and abs(z[1] - 0.1 * 100 / (100 - 0.5 * 99.9)) < 1e-12 and np.isnan(z[2])
