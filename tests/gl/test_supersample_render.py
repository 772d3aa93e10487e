"""Supersampling measured on a real render: the edge error against a 16x reference falls."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from fxlab.runtime.render import render_effect
from fxlab.runtime.supersample import downsample

pytestmark = pytest.mark.gl

SIZE = (48, 48)


def _linear(image: np.ndarray) -> np.ndarray:
    c = image[..., :3].astype(np.float64) / 255.0
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def test_supersampling_halves_the_edge_error_of_the_lookdev_sphere(gl_ctx: Any) -> None:
    reference = downsample(render_effect("lookdev", size=(SIZE[0] * 16, SIZE[1] * 16), ctx=gl_ctx).image, 16)
    ref = _linear(reference)
    edges = np.abs(np.diff(ref.mean(axis=2), axis=0, prepend=0)) + np.abs(np.diff(ref.mean(axis=2), axis=1, prepend=0))
    near_edge = edges > 0.02  # the silhouette (and the terminator), where aliasing lives
    assert 0.02 < near_edge.mean() < 0.5
    errors = {}
    for ss in (1, 2, 4):
        image = render_effect("lookdev", size=SIZE, ctx=gl_ctx, ss=ss).image
        assert image.shape[:2] == (SIZE[1], SIZE[0])
        errors[ss] = float(np.abs(_linear(image) - ref)[near_edge].mean())
    print("edge error vs 16x reference:", errors)
    assert errors[2] <= 0.5 * errors[1], errors
    assert errors[4] <= 0.5 * errors[2], errors
