"""The viewer's automatic black..white range: depth leaves out the clear value."""

from __future__ import annotations

import numpy as np

from fxlab.gl.present import display_range


def test_depth_range_is_the_drawn_depth_not_the_clear() -> None:
    depth = np.ones((64, 64, 1), np.float32)  # cleared to 1.0 ...
    depth[20:40, 10:50] = np.linspace(0.91, 0.97, 40, dtype=np.float32)[:, None]  # ... and one object drawn
    lo, hi = display_range(depth, depth=True)
    assert np.isclose(lo, 0.91) and np.isclose(hi, 0.97)
    shown = np.clip((depth[20:40, 10:50] - lo) / (hi - lo), 0, 1)
    assert shown.max() - shown.min() > 0.99  # the object spans black..white instead of crushing to black
    assert display_range(depth, depth=False) == (float(np.float32(0.91)), 1.0)  # colour: everything counts


def test_an_empty_depth_and_non_finite_values_still_give_a_range() -> None:
    assert display_range(np.ones((4, 4, 1), np.float32), depth=True) == (1.0, 2.0)  # nothing drawn
    data = np.array([[np.nan, 0.25], [np.inf, 0.75]], np.float32)
    assert display_range(data) == (0.25, 0.75)
