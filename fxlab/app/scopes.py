"""Scopes over an image the viewer shows: histograms, the waveform and the RGB parade, linear depth.

Pure numpy, so the numbers a designer reads in the window are checked without a window. 8-bit
images are taken as 0..1 codes; float images over their finite range (HDR values above 1
included), so a clipping highlight shows as a spike at the right end.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fxlab.scene.camera import linear_depth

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


WAVEFORM_BINS = 64
_TRACE = {"luminance": (0.85, 0.85, 0.85), "red": (1.0, 0.3, 0.25), "green": (0.3, 1.0, 0.35),
          "blue": (0.35, 0.5, 1.0), "alpha": (0.85, 0.85, 0.85)}


@dataclass(frozen=True)
class Waveform:
    """Counts [bins][columns]: how many pixels of each image column fall in each value bin (0..1, bin 0 at
    the bottom); values outside 0..1 land in the end bins, where clipping shows as a line."""

    counts: np.ndarray
    channel: str

    @property
    def columns(self) -> int:
        return int(self.counts.shape[1])


def waveform(image: np.ndarray, channel: str = "luminance", bins: int = WAVEFORM_BINS,
             columns: int | None = None) -> Waveform:
    """The waveform of a picture in GL order ([h][w][c], uint8 codes or floats 0..1).

    Image columns are grouped into `columns` equal spans (default: one per image column), so
    a wide image gives a scope of a fixed width; non-finite values are left out.
    """
    values = channel_values(image, channel)  # [h][w]
    h, w = values.shape
    cols = w if columns is None else max(1, min(int(columns), w))
    column_of = np.minimum((np.arange(w) * cols) // w, cols - 1)
    col = np.broadcast_to(column_of[None, :], (h, w)).reshape(-1)
    flat = values.reshape(-1)
    keep = np.isfinite(flat)
    level = np.clip((flat[keep] * bins).astype(np.int64), 0, bins - 1)
    counts = np.zeros((bins, cols), np.int64)
    np.add.at(counts, (level, col[keep]), 1)
    return Waveform(counts, channel)


def parade(image: np.ndarray, bins: int = WAVEFORM_BINS, columns: int | None = None) -> list[Waveform]:
    """The RGB parade: the red, green and blue waveforms, shown side by side."""
    return [waveform(image, c, bins, columns) for c in ("red", "green", "blue")]


def scope_picture(scopes: list[Waveform]) -> np.ndarray:
    """An RGBA8 picture (GL order, row 0 at the bottom) of waveforms side by side, brightness by log count."""
    panels = []
    for wf in scopes:
        c = wf.counts.astype(np.float64)
        peak = max(float(c.max()), 1.0)
        level = np.where(c > 0, 0.25 + 0.75 * np.log1p(c) / np.log1p(peak), 0.0)
        rgb = level[..., None] * np.array(_TRACE.get(wf.channel, (0.85, 0.85, 0.85)))
        alpha = np.where(c > 0, 1.0, 0.0)[..., None]
        panels.append(np.concatenate([rgb, np.maximum(alpha, 0.0)], axis=-1))
        panels.append(np.zeros((c.shape[0], 2, 4)))  # a gap between parade panels
    picture = np.concatenate(panels[:-1], axis=1)
    return np.asarray(np.rint(picture * 255.0), dtype=np.uint8)


def channel_histograms(image: np.ndarray, bins: int = 64) -> dict[str, Histogram]:
    """Per-channel histograms (red, green, blue) over one shared range, so they overlay."""
    out = {c: histogram(image, bins, c) for c in ("red", "green", "blue")}
    lo, hi = min(h.lo for h in out.values()), max(h.hi for h in out.values())
    if any((h.lo, h.hi) != (lo, hi) for h in out.values()):
        out = {c: _histogram_over(image, bins, c, lo, hi) for c in out}
    return out


def _histogram_over(image: np.ndarray, bins: int, channel: str, lo: float, hi: float) -> Histogram:
    values = channel_values(image, channel).reshape(-1)
    counts, _ = np.histogram(values[np.isfinite(values)], bins=bins, range=(lo, hi))
    return Histogram(tuple(int(n) for n in counts), lo, hi, channel)


def linearise_depth(depth: np.ndarray, near: float, far: float, perspective: bool = True) -> np.ndarray:
    """Eye distances of the drawn texels of a depth image; the clear value (1.0) becomes NaN."""
    d = np.asarray(depth, dtype=np.float64)
    return np.where(d < 1.0, linear_depth(d, near, far, perspective), np.nan)
