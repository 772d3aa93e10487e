"""Colour parameters as a designer reads them: linear values, their sRGB code, HDR intensity.

Shaders take colours linear. A colour marked `@hdr` is one value, linear colour x intensity
(a light of colour (1, 0.5, 0.25) at intensity 4 is stored as (4, 2, 1)); the workbench shows it
as a picker for the colour and a slider for the intensity. The split is: intensity is the
largest component when that is above 1, else 1, so ordinary colours stay as they are.
"""

from __future__ import annotations

from collections.abc import Sequence

from fxlab.viewtransform import encode_srgb


def hdr_split(value: Sequence[float]) -> tuple[tuple[float, ...], float]:
    """(colour with components 0..1, intensity >= 1) whose product is the RGB of `value`; alpha kept."""
    rgb = [float(v) for v in value[:3]]
    intensity = max(1.0, *rgb)
    colour = tuple(c / intensity for c in rgb) + tuple(float(v) for v in value[3:])
    return colour, intensity


def hdr_join(colour: Sequence[float], intensity: float) -> tuple[float, ...]:
    """The stored value: RGB of `colour` times `intensity` (alpha, if any, as it is)."""
    return tuple(float(c) * float(intensity) for c in colour[:3]) + tuple(float(v) for v in colour[3:])


def srgb_hex(linear: Sequence[float]) -> str:
    """The 8-bit sRGB code of a linear colour (clipped to 0..1) as #RRGGBB: what a paint program shows."""
    codes = [round(float(v) * 255.0) for v in encode_srgb([float(c) for c in linear[:3]])]
    return "#" + "".join(f"{c:02X}" for c in codes)
