"""Scopes over an image the viewer shows: the histogram of its values.

Pure numpy, so the numbers a designer reads in the window are checked without a window. 8-bit
images are taken as 0..1 codes; float images over their finite range (HDR values above 1
included), so a clipping highlight shows as a spike at the right end.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

CHANNELS = ("luminance", "red", "green", "blue", "alpha")
_REC709 = np.array([0.2126, 0.7152, 0.0722])


@dataclass(frozen=True)
class Histogram:
    counts: tuple[int, ...]
    lo: float  # the value at the left edge of the first bin
    hi: float  # the right edge of the last bin
    channel: str


def channel_values(image: np.ndarray, channel: str = "luminance") -> np.ndarray:
    """One value per pixel: a channel, or Rec. 709 luminance of RGB (grey images as they are)."""
    if channel not in CHANNELS:
        raise ValueError(f"channel must be one of {', '.join(CHANNELS)}, not {channel!r}")
    data = image.astype(np.float64) / (255.0 if image.dtype == np.uint8 else 1.0)
    if data.ndim == 2:
        data = data[..., None]
    c = data.shape[-1]
    if channel == "luminance":
        return data[..., :3] @ _REC709 if c >= 3 else data[..., 0]
    index = CHANNELS.index(channel) - 1
    if index >= c:
        return np.ones(data.shape[:-1]) if channel == "alpha" else data[..., 0]
    return data[..., index]


def histogram(image: np.ndarray, bins: int = 64, channel: str = "luminance") -> Histogram:
    """Counts of the finite values in `bins` equal bins; 8-bit images over 0..1, float over min(0, lo)..max(1, hi)."""
    values = channel_values(image, channel).reshape(-1)
    values = values[np.isfinite(values)]
    lo, hi = 0.0, 1.0
    if image.dtype != np.uint8 and values.size:
        lo, hi = min(0.0, float(values.min())), max(1.0, float(values.max()))
    counts, _ = np.histogram(values, bins=bins, range=(lo, hi))
    return Histogram(tuple(int(n) for n in counts), lo, hi, channel)
