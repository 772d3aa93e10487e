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
