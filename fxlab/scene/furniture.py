"""Room interiors and furniture (room, toolbox, shelf, table) assembled from boxes and capsules.

Split out of fxlab.scene.primitives: these are scene props composed of the basic shapes, each
standing on y = 0, and change for set dressing rather than for geometry reasons.
"""

from __future__ import annotations

from collections.abc import Sequence

from fxlab.scene.figures import Capsule
from fxlab.scene.mesh import MeshData, SceneError, merge_meshes
from fxlab.scene.shapes import box
from fxlab.scene.transforms import translation


def _box_at(size: Sequence[float], centre: Sequence[float]) -> MeshData:
    return box(size).transformed(translation(centre))


def room(size: Sequence[float] = (5.0, 3.0, 5.0), furniture: bool = False) -> MeshData:
    """The inside of a room: an inward-facing box (floor at y = 0, centred on x and z)."""
    w, h, d = (float(v) for v in size)
    parts = [box((w, h, d), inward=True).transformed(translation((0.0, h / 2, 0.0)))]
    if furniture:
        shelf_w = min(1.2, 0.4 * w)
        parts.append(
            shelf(shelf_w, min(1.8, 0.8 * h), 0.35).transformed(translation((-w / 4, 0.0, -d / 2 + 0.18)))
        )
        parts.append(
            table((min(1.4, 0.4 * w), 0.75, min(0.8, 0.3 * d))).transformed(translation((w / 4, 0.0, 0.0)))
        )
    return merge_meshes(parts)


def toolbox(size: Sequence[float] = (0.5, 0.25, 0.22)) -> MeshData:
    """A toolbox standing on y = 0: body, a slightly wider lid, a handle bar on two posts."""
    w, h, d = (float(v) for v in size)
    if min(w, h, d) <= 0:
        raise SceneError(f"toolbox: size must be > 0, got {size!r}")
    body_h = 0.8 * h
    lid_h = h - body_h
    post_h = 0.35 * h
    bar_r = 0.06 * min(h, d)
    parts = [
        _box_at((w, body_h, d), (0.0, body_h / 2, 0.0)),
        _box_at((w * 1.03, lid_h, d * 1.04), (0.0, body_h + lid_h / 2, 0.0)),
        _box_at((0.05 * w, post_h, 0.1 * d), (-0.3 * w, h + post_h / 2, 0.0)),
        _box_at((0.05 * w, post_h, 0.1 * d), (0.3 * w, h + post_h / 2, 0.0)),
        Capsule((-0.3 * w, h + post_h, 0.0), (0.3 * w, h + post_h, 0.0), bar_r).mesh(12, 3),
    ]
    return merge_meshes(parts)


def shelf(width: float = 1.2, height: float = 1.8, depth: float = 0.35, shelves: int = 4) -> MeshData:
    """Open bookshelf on y = 0, back panel at -Z: two sides, top, bottom, `shelves` boards in between."""
    if min(width, height, depth) <= 0 or shelves < 0:
        raise SceneError("shelf: width, height and depth must be > 0 and shelves >= 0")
    t = 0.03
    parts = [
        _box_at((t, height, depth), (-width / 2 + t / 2, height / 2, 0.0)),
        _box_at((t, height, depth), (width / 2 - t / 2, height / 2, 0.0)),
        _box_at((width, t / 2, depth), (0.0, height - t / 4, 0.0)),
        _box_at((width - 2 * t, t / 2, depth), (0.0, 0.05, 0.0)),
        _box_at((width - 2 * t, height - 0.02, t / 3), (0.0, height / 2, -depth / 2 + t / 6)),
    ]
    for k in range(1, shelves + 1):
        y = 0.05 + k * (height - 0.1) / (shelves + 1)
        parts.append(_box_at((width - 2 * t, t / 2, depth - t / 2), (0.0, y, t / 4)))
    return merge_meshes(parts)


def table(size: Sequence[float] = (1.4, 0.75, 0.8)) -> MeshData:
    """Table on y = 0: a top slab on four square legs."""
    w, h, d = (float(v) for v in size)
    if min(w, h, d) <= 0:
        raise SceneError(f"table: size must be > 0, got {size!r}")
    top = 0.04
    leg = 0.06
    parts = [_box_at((w, top, d), (0.0, h - top / 2, 0.0))]
    for sx in (-1, 1):
        for sz in (-1, 1):
            parts.append(
                _box_at((leg, h - top, leg), (sx * (w / 2 - leg), (h - top) / 2, sz * (d / 2 - leg)))
            )
    return merge_meshes(parts)
