"""The view transform of float outputs against its published formulas, value by value."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fxlab.viewtransform import TONEMAPS, View, apply_view, encode_srgb, false_colour, tonemap


def _srgb(v: float) -> float:
    v = min(max(v, 0.0), 1.0)
    return 12.92 * v if v <= 0.0031308 else 1.055 * v ** (1 / 2.4) - 0.055


def _hable(x: float) -> float:
    a, b, c, d, e, f = 0.15, 0.50, 0.10, 0.20, 0.02, 0.30
    return (x * (a * x + c * b) + d * e) / (x * (a * x + b) + d * f) - e / f


@pytest.mark.parametrize("x", [0.0, 0.002, 0.18, 0.5, 1.0, 2.0, 4.0, 16.0])
def test_each_tone_map_follows_its_formula(x: float) -> None:
    expected = {
        "clamp": min(x, 1.0),
        "reinhard": x / (1 + x),
        "filmic": min(_hable(2.0 * x) / _hable(11.2), 1.0),
        "aces": min(x * (2.51 * x + 0.03) / (x * (2.43 * x + 0.59) + 0.14), 1.0),
    }
    for name in TONEMAPS:
        assert float(tonemap(np.array([x]), name)[0]) == pytest.approx(expected[name], abs=1e-12), name


def test_exposure_is_in_stops_then_the_tone_map_then_srgb() -> None:
    image = np.array([[[0.25, 0.5, 3.0, 0.5]]], np.float32)
    out = apply_view(image, View(exposure=1.0, tonemap="reinhard"))
    want = [_srgb(2 * v / (1 + 2 * v)) for v in (0.25, 0.5, 3.0)]
    assert out[0, 0, :3].tolist() == pytest.approx(want, abs=1e-6)
    assert out[0, 0, 3] == pytest.approx(0.5)  # alpha is not tone-mapped
    assert apply_view(np.array([[[-1.0, np.nan, np.inf]]]), View())[0, 0].tolist() == pytest.approx([0, 0, 1])


def test_encode_srgb_is_the_iec_curve() -> None:
    for v in (0.0, 0.001, 0.0031308, 0.01, 0.2, 0.5, 1.0, 3.0):
        assert float(encode_srgb(np.array(v))) == pytest.approx(_srgb(v), abs=1e-9)


def test_false_colour_marks_clipped_red_and_crushed_blue() -> None:
    mapped = np.array([[[1.0, 0.2, 0.2], [0.0, 0.0, 0.0], [0.5, 0.5, 0.5]]])
    out = false_colour(mapped)
    assert out[0, 0].tolist() == [1.0, 0.0, 0.0] and out[0, 1].tolist() == [0.0, 0.0, 1.0]
    assert out[0, 2].tolist() == pytest.approx([_srgb(0.5)] * 3)
    # reinhard never clips; clamp clips at 1, filmic where 2x reaches the white point
    hot = np.array([[[8.0, 8.0, 8.0]]])
    assert apply_view(hot, View(tonemap="reinhard", false_colour=True))[0, 0].tolist() == \
        pytest.approx([_srgb(8 / 9)] * 3)
    assert apply_view(hot, View(tonemap="filmic", false_colour=True))[0, 0].tolist() == [1.0, 0.0, 0.0]
    assert apply_view(np.array([[[5.0, 5.0, 5.0]]]), View(tonemap="filmic", false_colour=True))[0, 0, 1] > 0


def test_an_unknown_tone_map_is_refused() -> None:
    with pytest.raises(ValueError, match="tone map must be one of"):
        View(tonemap="agx")
    assert math.isclose(View(exposure=2.0).exposure, 2.0)


def test_the_cli_offers_the_same_tone_maps() -> None:
    from fxlab.commands.effects import TONEMAPS as CLI_TONEMAPS

    assert CLI_TONEMAPS == TONEMAPS
