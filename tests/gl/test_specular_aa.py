"""Specular antialiasing in the shipped shaders: highlights widened by the normal's variation in the
pixel (Kaplanyan-Hoffman) stop sparkling, measured spatially and over time on llvmpipe."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from fxlab.effects import load_effect
from fxlab.runtime.frame import FrameInputs
from fxlab.runtime.render import render_effect
from fxlab.runtime.supersample import downsample

pytestmark = pytest.mark.gl

SIZE = 48


def _linear(image: np.ndarray) -> np.ndarray:
    c = image[..., :3].astype(np.float64) / 255.0
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def test_the_suit_metal_layer_is_closer_to_a_16x_reference(gl_ctx: Any) -> None:
    """The bump-mapped metal lobe (exponent 160): spatial sparkle against 16x16 supersampling without the widening."""
    suit = load_effect("suit")
    metal = {"viewMode": 2}  # layer 2 alone: the sharp metal highlights on the normal map
    big = render_effect(suit, {**metal, "specularAA": 0.0}, size=(SIZE * 16, SIZE * 16), ctx=gl_ctx).image
    reference = _linear(downsample(big, 16))
    errors = {}
    for strength in (0.0, 1.0):
        image = render_effect(suit, {**metal, "specularAA": strength}, size=(SIZE, SIZE), ctx=gl_ctx).image
        errors[strength] = float(np.abs(_linear(image) - reference).mean())
    print("suit metal: mean error vs 16x reference, specularAA off/on:", errors)
    assert errors[1.0] <= 0.8 * errors[0.0], errors


def test_a_sharp_highlight_keeps_its_energy_as_the_light_moves(gl_ctx: Any) -> None:
    """Temporal sparkle: a 2000-exponent highlight crossing pixel centres flickers in energy; widened, it holds."""
    lookdev = load_effect("lookdev")
    values = {"viewMode": 3, "spin": True, "specExponent": 2000.0}  # the specular term alone, the key light orbiting
    flicker = {}
    for strength in (0.0, 1.0):
        sums = np.array([_linear(render_effect(lookdev, {**values, "specularAA": strength}, size=(SIZE, SIZE),
                                               inputs=FrameInputs(time=0.013 * k), ctx=gl_ctx).image).sum()
                         for k in range(12)])  # fmt: skip
        assert sums.min() > 0.0
        flicker[strength] = float(sums.std() / sums.mean())
    print("lookdev highlight energy, coefficient of variation over 12 frames, specularAA off/on:", flicker)
    assert flicker[1.0] <= 0.25 * flicker[0.0], flicker
