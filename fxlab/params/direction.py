"""Direction parameters (`@direction`): a unit vec3 edited as angles on a sphere gizmo.

The gizmo turns a drag into azimuth (about +Y, from +Z towards +X) and elevation (above the XZ
plane), so every direction is reachable and the vector stays unit length. It is drawn looking
down -Z with +Y up, as the effect cameras start: the arrow's tip is the direction's (x, y), and
its z says whether it points towards the viewer (front) or away (back).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

RAD_PER_PX = 0.01
MAX_ELEVATION = math.radians(89.9)


def normalise(v: Sequence[float]) -> tuple[float, float, float]:
    x, y, z = (float(c) for c in v[:3])
    n = math.sqrt(x * x + y * y + z * z)
    return (0.0, 0.0, 1.0) if n < 1e-12 else (x / n, y / n, z / n)


def to_angles(v: Sequence[float]) -> tuple[float, float]:
    """(azimuth, elevation) in radians of a direction (any length)."""
    x, y, z = normalise(v)
    return math.atan2(x, z), math.asin(max(-1.0, min(1.0, y)))


def from_angles(azimuth: float, elevation: float) -> tuple[float, float, float]:
    ce = math.cos(elevation)
    return (math.sin(azimuth) * ce, math.sin(elevation), math.cos(azimuth) * ce)


def drag(v: Sequence[float], dx: float, dy: float, rad_per_px: float = RAD_PER_PX) -> tuple[float, float, float]:
    """The direction after a drag of (dx, dy) screen pixels: right turns it towards +X, up raises it."""
    az, el = to_angles(v)
    el = max(-MAX_ELEVATION, min(MAX_ELEVATION, el - dy * rad_per_px))
    return from_angles(az + dx * rad_per_px, el)


def gizmo_tip(v: Sequence[float], radius: float) -> tuple[float, float, bool]:
    """Where the arrow ends on a gizmo of `radius` (screen x right, y down) and whether it faces the viewer."""
    x, y, z = normalise(v)
    return x * radius, -y * radius, z >= 0.0
