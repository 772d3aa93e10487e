"""Styled hair as text: control points, one strand per line, read into chains of cubic Bezier curves.

A hairstyle file (``.hair``) is plain text a modelling tool can export:

    # comments start with '#'; blank lines are ignored
    # one strand per line: 3k + 1 points (x y z each, head local space), k >= 1 cubic segments;
    # point 0 is the root (it is moved onto the scalp), points 3, 6, ... are on the curve,
    # the others are Bezier handles
    0.00 0.98 0.10   0.00 1.10 0.12   0.00 1.05 -0.20   0.00 0.80 -0.45

A malformed line is an error that names the file and the line. Evaluation follows
B(t) = (1-t)^3 P0 + 3(1-t)^2 t P1 + 3(1-t) t^2 P2 + t^3 P3 per segment; a chain of k segments
runs over s in [0, k].
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

F64 = NDArray[np.float64]
MAX_BYTES = 8 << 20  # a style file larger than this is refused
MAX_STRANDS = 16384


class HairStyleError(ValueError):
    """A hairstyle file that cannot be read: the message names the file and line."""


def parse_style(text: str, name: str = "<style>") -> list[F64]:
    """Control points of every strand, each an array (3k + 1, 3)."""
    strands: list[F64] = []
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        where = f"{name}:{number}"
        values: list[float] = []
        for word in line.split():
            try:
                x = float(word)
            except ValueError:
                raise HairStyleError(f"{where}: '{word}' is not a number") from None
            if not math.isfinite(x):
                raise HairStyleError(f"{where}: '{word}' is not a finite number")
            values.append(x)
        if len(values) % 3:
            raise HairStyleError(f"{where}: {len(values)} numbers do not make x y z points")
        points = len(values) // 3
        if points < 4 or (points - 1) % 3:
            raise HairStyleError(
                f"{where}: a strand needs 3k + 1 points (4, 7, 10, ...) for k cubic segments, got {points}"
            )
        if len(strands) >= MAX_STRANDS:
            raise HairStyleError(f"{where}: more than {MAX_STRANDS} strands")
        strands.append(np.asarray(values, np.float64).reshape(points, 3))
    if not strands:
        raise HairStyleError(f"{name}: no strands (one line of 3k + 1 points x y z per strand)")
    return strands


def load_style(path: Path) -> list[F64]:
    """Read and parse a hairstyle file (errors name the file and line)."""
    try:
        size = path.stat().st_size
        if size > MAX_BYTES:
            raise HairStyleError(f"{path.name}: {size} bytes is more than the {MAX_BYTES} a style may have")
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise HairStyleError(f"{path.name}: cannot read the style file: {exc}") from None
    return parse_style(text, path.name)


def bezier_chain(control: F64, s: F64) -> F64:
    """Points of the cubic chain `control` (3k + 1, 3) at parameters s in [0, k]; s = j gives P_3j exactly."""
    k = (control.shape[0] - 1) // 3
    s = np.clip(np.asarray(s, np.float64), 0.0, float(k))
    seg = np.minimum(np.floor(s).astype(np.int64), k - 1)
    t = (s - seg)[:, None]
    p0, p1, p2, p3 = (control[3 * seg + i] for i in range(4))
    u = 1.0 - t
    out: F64 = u**3 * p0 + 3 * u * u * t * p1 + 3 * u * t * t * p2 + t**3 * p3
    ends = s == np.floor(s)  # curve points exactly, not up to rounding
    out[ends] = control[3 * np.round(s[ends]).astype(np.int64)]
    return out


def tessellate(control: F64, segments: int) -> F64:
    """segments + 1 points evenly spaced in the chain's parameter, root first, tip last."""
    k = (control.shape[0] - 1) // 3
    return bezier_chain(control, np.linspace(0.0, float(k), segments + 1))


def format_style(strands: list[F64], header: str = "") -> str:
    """The text of a style file (what tools/make_hair_styles.py writes)."""
    lines = [f"# {h}" for h in header.splitlines()]
    for c in strands:
        lines.append("   ".join(f"{x:.5f} {y:.5f} {z:.5f}" for x, y, z in c))
    return "\n".join(lines) + "\n"
