"""The view transform: how linear (HDR) values become a picture on screen and in a PNG.

One definition for the window, screenshots and `fxlab render`, so what a designer signs off
in the viewport is the PNG that is written: exposure in stops, a tone map, then the sRGB
encoding. The numpy functions here are the reference; `GLSL` is the same maths for the
viewport's preview shader, and tests hold the two together.

Tone maps (x is the exposed linear value, negative values count as 0):

* ``clamp``: min(x, 1), no tone map (values above 1 clip).
* ``reinhard``: x / (1 + x) (never clips).
* ``filmic``: John Hable's Uncharted 2 curve, ``h(2x) / h(W)`` with W = 11.2 and the
  published constants A..F (clips at x = W/2 = 5.6).
* ``aces``: Krzysztof Narkowicz's ACES filmic fit, ``x(2.51x + 0.03) / (x(2.43x + 0.59) + 0.14)``,
  clamped to 0..1 (as published, without the optional 0.6 pre-scale).

False colour marks what the picture loses: red where a channel clips (tone-mapped value >= 1),
blue where every channel is crushed to black (<= 0), and grey (the picture's luminance)
elsewhere.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["GLSL", "TONEMAPS", "View", "apply_view", "encode_srgb", "false_colour", "tonemap"]

TONEMAPS = ("clamp", "reinhard", "filmic", "aces")
HABLE = (0.15, 0.50, 0.10, 0.20, 0.02, 0.30)  # A B C D E F from Hable's "Filmic Tonemapping Operators"
HABLE_WHITE = 11.2
HABLE_BIAS = 2.0
ACES = (2.51, 0.03, 2.43, 0.59, 0.14)
CLIPPED = (1.0, 0.0, 0.0)
CRUSHED = (0.0, 0.0, 1.0)
_REC709 = np.array([0.2126, 0.7152, 0.0722])

F64 = NDArray[np.float64]


@dataclass
class View:
    """The view settings of a float output: exposure (stops), tone map, false colour."""

    exposure: float = 0.0
    tonemap: str = "clamp"
    false_colour: bool = False

    def __post_init__(self) -> None:
        if self.tonemap not in TONEMAPS:
            raise ValueError(f"tone map must be one of {', '.join(TONEMAPS)}, not {self.tonemap!r}")

    @property
    def tonemap_index(self) -> int:
        return TONEMAPS.index(self.tonemap)


def _hable(x: F64) -> F64:
    a, b, c, d, e, f = HABLE
    out: F64 = (x * (a * x + c * b) + d * e) / (x * (a * x + b) + d * f) - e / f
    return out


def tonemap(x: NDArray[np.floating], name: str) -> F64:
    """The tone-mapped value in 0..1 of exposed linear values (any shape)."""
    v = np.maximum(np.nan_to_num(np.asarray(x, dtype=np.float64), nan=0.0, posinf=1e30, neginf=0.0), 0.0)
    if name == "clamp":
        out = v
    elif name == "reinhard":
        out = v / (1.0 + v)
    elif name == "filmic":
        out = _hable(v * HABLE_BIAS) / _hable(np.array(HABLE_WHITE))
    elif name == "aces":
        a, b, c, d, e = ACES
        out = (v * (a * v + b)) / (v * (c * v + d) + e)
    else:
        raise ValueError(f"tone map must be one of {', '.join(TONEMAPS)}, not {name!r}")
    return np.clip(out, 0.0, 1.0)


def encode_srgb(c: ArrayLike) -> F64:
    """The sRGB transfer function (IEC 61966-2-1) of 0..1 linear values."""
    v = np.clip(np.asarray(c, dtype=np.float64), 0.0, 1.0)
    return np.where(v <= 0.0031308, v * 12.92, 1.055 * np.power(v, 1.0 / 2.4) - 0.055)


def false_colour(mapped: F64) -> F64:
    """Clipping marks over tone-mapped (not yet encoded) RGB [..., 3]: red, blue or grey."""
    rgb = mapped[..., :3]
    grey = encode_srgb(rgb @ _REC709)[..., None] * np.ones(3)
    clipped = np.asarray((rgb >= 1.0).any(axis=-1))[..., None]
    crushed = np.asarray((rgb <= 0.0).all(axis=-1))[..., None]
    return np.where(crushed, np.array(CRUSHED), np.where(clipped, np.array(CLIPPED), grey))


def apply_view(image: NDArray[np.floating], view: View) -> F64:
    """Display values 0..1 (sRGB-encoded) of a linear image [h][w][c]; alpha is clamped, not mapped."""
    data = np.asarray(image, dtype=np.float64)
    if data.ndim == 2:
        data = data[..., None]
    c = data.shape[-1]
    rgb = data[..., : min(c, 3)] * 2.0 ** view.exposure
    if c < 3:
        rgb = np.repeat(rgb[..., :1], 3, axis=-1)
    mapped = tonemap(rgb, view.tonemap)
    shown = false_colour(mapped) if view.false_colour else encode_srgb(mapped)
    if c == 4:
        alpha = np.clip(np.nan_to_num(data[..., 3:]), 0.0, 1.0)
        return np.concatenate([shown, alpha], axis=-1)
    return shown


GLSL = f"""
// the view transform of fxlab.viewtransform (exposure is applied by the caller)
vec3 fx_hable(vec3 x) {{
    const float A = {HABLE[0]}, B = {HABLE[1]}, C = {HABLE[2]}, D = {HABLE[3]}, E = {HABLE[4]}, F = {HABLE[5]};
    return (x * (A * x + C * B) + D * E) / (x * (A * x + B) + D * F) - E / F;
}}
vec3 fx_tonemap(vec3 x, int op) {{
    x = max(x, vec3(0.0));
    if (op == 1) x = x / (1.0 + x);
    else if (op == 2) x = fx_hable(x * {HABLE_BIAS}) / fx_hable(vec3({HABLE_WHITE}));
    else if (op == 3) x = (x * ({ACES[0]} * x + {ACES[1]})) / (x * ({ACES[2]} * x + {ACES[3]}) + {ACES[4]});
    return clamp(x, 0.0, 1.0);
}}
vec3 fx_srgb(vec3 c) {{
    c = clamp(c, 0.0, 1.0);
    return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}}
vec3 fx_false_colour(vec3 mapped) {{
    if (all(lessThanEqual(mapped, vec3(0.0)))) return vec3{CRUSHED};
    if (any(greaterThanEqual(mapped, vec3(1.0)))) return vec3{CLIPPED};
    return fx_srgb(vec3(dot(mapped, vec3({_REC709[0]}, {_REC709[1]}, {_REC709[2]}))));
}}
"""
