"""Level of detail: a generated mesh's `detail` / `segments` chosen from its size on screen.

A mesh whose triangles cover a few pixels costs llvmpipe (and any GPU) far more per covered
pixel than one whose triangles are larger: rasterisation and shading work in small blocks, so
sub-block triangles shade pixels they do not cover. A mesh given `lod_error: E` is first built
as written; its straight edges depart from the smooth surface its normals describe by about
|(n_b - n_a) . (p_b - p_a)| / 8 (the sagitta of an arc: e * theta / 8 across a circle, 0 along
a cylinder's axis). That deviation, projected at the nearest point of the mesh's
bounding sphere by the effect camera at the output size, grows as 1 / k^2 when the generator's
`detail` (and `segments`) are scaled by k < 1, so the mesh is built again at the smallest k
that keeps it under E pixels. The camera and output size are the ones the renderer is built with.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from fxlab.scene.mesh import MeshData

MIN_DETAIL = 8  # the lowest `detail` a level of detail goes to
# Interpolated normals stray from the smooth surface's by an angle that grows as the square of
# the turn between an edge's two vertex normals, at any resolution. On the suit's character the
# 99th-percentile pixel's normal error was 1.96 degrees at a 99th-percentile edge turn of 22
# degrees (detail 28) and 0.9 at 16 (detail 40): a lowered mesh keeps 99% of its edges under
# this turn, which keeps that error near 1.5 degrees.
MAX_TURN_DEG = 19.0
MIN_SEGMENTS = (8, 6)  # and the lowest `segments` (around, along)


def mean_edge(data: MeshData, model: np.ndarray) -> float:
    """Mean triangle edge length of the mesh under its model transform (world units)."""
    p = data.positions.astype(np.float64) @ model[:3, :3].T
    tri = p[data.indices.astype(np.int64)]
    edges = np.linalg.norm(tri - np.roll(tri, 1, axis=1), axis=-1)
    return float(edges.mean()) if edges.size else 0.0


def chord_error(data: MeshData, model: np.ndarray) -> float:
    """The largest |(n_b - n_a) . (p_b - p_a)| / 8 over the mesh's edges (world units): how far
    a straight edge strays from the smooth surface its vertex normals describe (the sagitta
    e^2 k / 8 with k the surface's curvature along the edge, e k = (n_b - n_a) . e_hat)."""
    m = model[:3, :3]
    p = data.positions.astype(np.float64) @ m.T
    n = data.normals.astype(np.float64) @ np.linalg.inv(m)  # normals transform by the inverse transpose
    n /= np.maximum(np.linalg.norm(n, axis=-1, keepdims=True), 1e-12)
    idx = data.indices.astype(np.int64)
    a, b = idx.reshape(-1), np.roll(idx, 1, axis=1).reshape(-1)
    bend = np.abs(np.sum((n[b] - n[a]) * (p[b] - p[a]), axis=-1))
    return float(bend.max() / 8.0) if bend.size else 0.0


def pixels_per_unit(data: MeshData, model: np.ndarray, camera: Any, output_size: tuple[int, int]) -> float:
    """Output pixels per world unit at the nearest point of the mesh's bounding sphere."""
    p = data.positions.astype(np.float64) @ model[:3, :3].T + model[:3, 3]
    lo, hi = p.min(axis=0), p.max(axis=0)
    centre, radius = (lo + hi) / 2.0, float(np.linalg.norm(hi - lo)) / 2.0
    height = float(output_size[1])
    if camera.type == "orthographic":
        extent = camera.extent
        return height / max(float(extent[3] - extent[2]), 1e-9)
    distance = max(float(np.linalg.norm(np.asarray(camera.eye()) - centre)) - radius, float(camera.near))
    return height / (2.0 * distance * math.tan(math.radians(camera.fov) / 2.0))


def lowered_args(args: Mapping[str, object], factor: float) -> dict[str, object]:
    """`detail` and `segments` scaled by factor (< 1), rounded, and kept at or above the minimums."""
    out = dict(args)
    if "detail" in args:
        detail = int(args["detail"])  # type: ignore[call-overload]
        out["detail"] = min(detail, max(MIN_DETAIL, 4 * math.ceil(detail * factor / 4)))
    if "segments" in args:
        seg = args["segments"]
        if isinstance(seg, list | tuple):
            out["segments"] = [min(int(s), max(m, math.ceil(int(s) * factor)))
                               for s, m in zip(seg, MIN_SEGMENTS, strict=False)]  # fmt: skip
        else:
            out["segments"] = min(int(seg), max(MIN_SEGMENTS[0], math.ceil(int(seg) * factor)))  # type: ignore[call-overload]
    return out


def max_turn(data: MeshData) -> float:
    """The angle (degrees) between the vertex normals at the two ends of an edge that 99% of
    the edges stay under (a few edges at poles and tips turn far more, over few pixels)."""
    n = data.normals.astype(np.float64)
    idx = data.indices.astype(np.int64)
    a, b = idx.reshape(-1), np.roll(idx, 1, axis=1).reshape(-1)
    cos = np.clip(np.sum(n[a] * n[b], axis=-1), -1.0, 1.0)
    return float(np.degrees(np.arccos(np.percentile(cos, 1.0)))) if cos.size else 0.0


def lod_args(args: Mapping[str, object], data: MeshData, model: np.ndarray, camera: Any,
             output_size: tuple[int, int], lod_error: float) -> dict[str, object] | None:  # fmt: skip
    """The generator arguments for the level of detail, or None when the mesh as given is kept."""
    error_px = chord_error(data, model) * pixels_per_unit(data, model, camera, output_size)
    if error_px <= 0.0:
        return None
    # the silhouette error scales as 1 / factor^2, the edges' turn as 1 / factor
    factor = max(math.sqrt(error_px / lod_error), max_turn(data) / MAX_TURN_DEG)
    if factor >= 1.0:
        return None
    lowered = lowered_args(args, factor)
    return None if lowered == dict(args) else lowered
