"""Comparing a render with its golden image, in stages.

An exact match passes at once. Otherwise three gates must all hold: at least `share` of the
pixels are within `channel` on every channel, no channel of any pixel is off by more than
`max`, and the root-mean-square difference over all channels is at most `rms`. There is no
mean-only gate on purpose: a completely wrong 8x8 block in a 256x256 image moves the mean by
under 0.1%, but it fails the share gate (and usually the cap).

Images are uint8 [h][w][c] arrays in GL order (row 0 at the bottom), as everywhere in fxlab;
coordinates in the metrics are image coordinates as seen in the PNG (origin top-left).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from fxlab.params.values import closest_name

TOLERANCE_KEYS = ("channel", "share", "max", "rms")


class SnapshotSettingsError(Exception):
    """A snapshot setting (effect.yaml or preset `snapshot:`) that cannot be used; names file:line."""


@dataclass(frozen=True)
class Tolerance:
    """The gates after an inexact match; defaults are about twice the drift measured (docs/testing.md)."""

    channel: int = 2  # per-channel difference allowed on `share` of the pixels
    share: float = 0.9995  # fraction of pixels that must be within `channel` on every channel
    max: int = 32  # no channel of any pixel may differ by more than this
    rms: float = 1.0  # root-mean-square difference over all channels, in 0..255 units

    def updated(self, raw: object, where: Callable[[str | None], str]) -> Tolerance:
        """A copy with the keys of a YAML `tolerance:` mapping applied; `where(key)` names file:line."""
        if not isinstance(raw, Mapping):
            raise SnapshotSettingsError(f"{where(None)}: 'tolerance' must be a mapping with keys "
                                        + ", ".join(TOLERANCE_KEYS))
        changes: dict[str, Any] = {}
        problems: list[str] = []  # every bad key is reported, not just the first
        for key, value in raw.items():
            key = str(key)
            if key not in TOLERANCE_KEYS:
                near = closest_name(key, TOLERANCE_KEYS)
                hint = f"did you mean '{near}'?" if near else "valid keys: " + ", ".join(TOLERANCE_KEYS)
                problems.append(f"{where(key)}: unknown tolerance key '{key}'; {hint}")
                continue
            try:
                changes[key] = _tolerance_value(key, value, where)
            except SnapshotSettingsError as exc:
                problems.append(str(exc))
        if problems:
            raise SnapshotSettingsError("\n".join(problems))
        return replace(self, **changes)

    def as_dict(self) -> dict[str, float]:
        return {"channel": self.channel, "share": self.share, "max": self.max, "rms": self.rms}


def real_number(value: object) -> float | None:
    """A finite int or float from YAML (never a bool), or None."""
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        return None
    return float(value)


def _tolerance_value(key: str, value: object, where: Callable[[str | None], str]) -> int | float:
    x = real_number(value)
    if key in ("channel", "max"):
        if x is None or x != int(x) or not 0 <= x <= 255:
            raise SnapshotSettingsError(f"{where(key)}: tolerance '{key}' must be a whole number 0..255, "
                                        f"not {value!r}")
        return int(x)
    if key == "share":
        if x is None or not 0.0 <= x <= 1.0:
            raise SnapshotSettingsError(f"{where(key)}: tolerance 'share' must be a fraction 0..1 "
                                        f"(0.9995 = 99.95% of pixels), not {value!r}")
        return x
    if x is None or x < 0.0:
        raise SnapshotSettingsError(f"{where(key)}: tolerance 'rms' must be a number >= 0, not {value!r}")
    return x


@dataclass(frozen=True)
class Comparison:
    """The verdict on one image: which stage decided, why it failed, and the numbers."""

    passed: bool
    stage: str  # "exact", "tolerance" (passed the gates), "gates" (failed them) or "size"
    reasons: tuple[str, ...] = ()
    metrics: dict[str, Any] = field(default_factory=dict)

    @property
    def exact(self) -> bool:
        return self.stage == "exact"


def as_rgba8(image: np.ndarray) -> np.ndarray:
    """Any render (uint8 or 0..1 float, 1..4 channels) as RGBA uint8, the form goldens are stored in.

    One channel becomes grey, a missing blue is 0 and a missing alpha is opaque; floats are
    quantised with round-to-nearest as GL does for unorm8.
    """
    arr = np.asarray(image)
    if arr.ndim == 2:
        arr = arr[:, :, None]
    if arr.ndim != 3 or not 1 <= arr.shape[2] <= 4:
        raise ValueError(f"expected an image [h][w][1..4], got shape {arr.shape}")
    if arr.dtype != np.uint8:
        arr = np.clip(np.rint(np.nan_to_num(arr.astype(np.float64)) * 255.0), 0, 255).astype(np.uint8)
    h, w, c = arr.shape
    out = np.empty((h, w, 4), dtype=np.uint8)
    out[..., 3] = 255
    if c == 1:
        out[..., :3] = arr
    else:
        out[..., :3] = 0
        out[..., : min(c, 3)] = arr[..., : min(c, 3)]
        if c == 4:
            out[..., 3] = arr[..., 3]
    return out


def difference(actual: np.ndarray, expected: np.ndarray) -> np.ndarray:
    """Absolute per-channel difference as uint8 (same shape as the inputs)."""
    return np.abs(actual.astype(np.int16) - expected.astype(np.int16)).astype(np.uint8)


def compare_images(actual: np.ndarray, expected: np.ndarray, tol: Tolerance | None = None) -> Comparison:
    """Run the stages on two RGBA uint8 images of the same size."""
    tol = tol or Tolerance()
    a, e = np.asarray(actual), np.asarray(expected)
    if a.shape != e.shape:
        got = f"{a.shape[1]}x{a.shape[0]}" if a.ndim >= 2 else str(a.shape)
        want = f"{e.shape[1]}x{e.shape[0]}" if e.ndim >= 2 else str(e.shape)
        chans = "" if a.shape[:2] != e.shape[:2] else f" ({a.shape} vs {e.shape})"
        return Comparison(False, "size", (f"render is {got}, golden is {want}{chans}",),
                          {"size": [int(a.shape[1]), int(a.shape[0])], "golden_size": [int(e.shape[1]),
                                                                                        int(e.shape[0])]})
    h, w = a.shape[:2]
    if np.array_equal(a, e):
        return Comparison(True, "exact", (), _base_metrics(w, h) | {"exact": True})
    diff = difference(a, e)
    per_pixel = diff.max(axis=2) if diff.ndim == 3 else diff
    npix = per_pixel.size
    within = float(np.count_nonzero(per_pixel <= tol.channel)) / npix
    max_diff = int(per_pixel.max())
    rms = float(np.sqrt(np.mean(diff.astype(np.float64) ** 2)))
    metrics = _base_metrics(w, h) | {
        "exact": False,
        "differing_pixels": int(np.count_nonzero(per_pixel)),
        "over_channel_pixels": int(np.count_nonzero(per_pixel > tol.channel)),
        "share_within": within,
        "max_diff": max_diff,
        "rms": rms,
        "mean_diff": float(diff.mean()),  # reported for people, never gated
        "bbox": _bbox(per_pixel > 0),
        "worst": _worst(per_pixel),
    }
    reasons = []
    if within < tol.share:
        reasons.append(f"{100 * (1 - within):.3f}% of pixels differ by more than {tol.channel} "
                       f"(allowed {100 * (1 - tol.share):.3f}%)")
    if max_diff > tol.max:
        x, y = metrics["worst"]
        reasons.append(f"a pixel differs by {max_diff} at ({x}, {y}) (cap {tol.max})")
    if rms > tol.rms:
        reasons.append(f"RMS difference {rms:.3f} (allowed {tol.rms:g})")
    return Comparison(not reasons, "gates" if reasons else "tolerance", tuple(reasons), metrics)


def _base_metrics(w: int, h: int) -> dict[str, Any]:
    return {"size": [w, h]}


def _bbox(mask: np.ndarray) -> list[int] | None:
    """[x0, y0, x1, y1] (inclusive, top-left origin) of the pixels that differ at all."""
    rows = np.flatnonzero(mask.any(axis=1))
    cols = np.flatnonzero(mask.any(axis=0))
    if rows.size == 0:
        return None
    h = mask.shape[0]
    return [int(cols[0]), int(h - 1 - rows[-1]), int(cols[-1]), int(h - 1 - rows[0])]


def _worst(per_pixel: np.ndarray) -> list[int]:
    row, col = np.unravel_index(int(np.argmax(per_pixel)), per_pixel.shape)
    return [int(col), int(per_pixel.shape[0] - 1 - row)]
