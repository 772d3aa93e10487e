"""Heightmap to distance volume: Danielsson vector propagation, vectorised with numpy (TECHNIQUES §2).

A voxel (x, y, z) of a W×H×D volume is solid when z < h(x, y)·D or z ≤ 1 (the two bottom
layers are solid so that every traced ray ends). Each empty voxel stores the distance to the
nearest solid voxel in voxel units divided by D, clipped to 1: the step a ray may take in
texture depth units without entering the surface.

Danielsson (1980) keeps, per voxel, the integer offset to its nearest solid voxel found so
far and improves it by sweeping the volume: a neighbour's offset plus the step to that
neighbour is a candidate, the shorter one is kept. Donnelly and Du Toit's reference code
sweeps z, and inside every z slice y, and inside every row x, one voxel at a time; in Python
that is millions of interpreter steps. Here every sweep runs along one axis over whole slabs
at once (z up and down over H×W slabs, then y over D×W, then x over D×H), each slab taking
candidates from the voxel behind it and that voxel's four side neighbours, so a sweep is a
few numpy operations per slab. Axis sweeps without the side neighbours are off by up to two
voxels (an offset cannot turn a corner inside a sweep); with them, sinusoid + noise maps come
out 99.99% identical to the exact transform, at most 0.1 voxel longer. Like every vector
propagation the result is never below the exact distance (each offset points at a real
solid voxel); `tests/unit/test_distmap.py` holds it within the 0.3 voxel TECHNIQUES allows.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

F32 = NDArray[np.float32]
I32 = NDArray[np.int32]
Progress = Callable[[int, int], None]  # (slabs done, slabs in all)

_FAR = 1 << 13  # offset component of "no solid voxel found yet": its square sum still fits in int32
MIN_DEPTH, MAX_DEPTH = 2, 256
MAX_SIDE = 4096
MAX_VOXELS = 1 << 26  # 64 M voxels: the propagation holds 16 bytes a voxel (1 GiB); refuse before allocating


class DistmapError(ValueError):
    """A heightmap or parameter the builder cannot use; the message says which and why."""


def check_height(height: np.ndarray) -> NDArray[np.float64]:
    """A [h][w] heightmap in 0..1 as float64; a clear error for anything else."""
    arr = np.asarray(height)
    if arr.ndim == 3 and arr.shape[2] >= 1:
        arr = arr[..., 0]
    if arr.ndim != 2 or arr.shape[0] < 1 or arr.shape[1] < 1:
        raise DistmapError(f"a heightmap must be a 2-d array [h][w], got shape {arr.shape}")
    if max(arr.shape) > MAX_SIDE:
        raise DistmapError(f"heightmap {arr.shape[1]}x{arr.shape[0]} is larger than {MAX_SIDE} per side")
    if not np.issubdtype(arr.dtype, np.number) or np.issubdtype(arr.dtype, np.complexfloating):
        raise DistmapError(f"a heightmap must hold real numbers, got {arr.dtype}")
    out = arr.astype(np.float64)
    if not np.all(np.isfinite(out)):
        raise DistmapError("the heightmap holds NaN or infinite values")
    return np.clip(out, 0.0, 1.0)


def check_depth(depth: int, shape: tuple[int, int]) -> None:
    if not isinstance(depth, int | np.integer) or not MIN_DEPTH <= depth <= MAX_DEPTH:
        raise DistmapError(f"depth D must be an integer in {MIN_DEPTH}..{MAX_DEPTH}, got {depth!r}")
    voxels = shape[0] * shape[1] * int(depth)
    if voxels > MAX_VOXELS:
        raise DistmapError(f"a {shape[1]}x{shape[0]}x{depth} volume has {voxels} voxels, more than {MAX_VOXELS}")


def solid_voxels(height: np.ndarray, depth: int) -> NDArray[np.bool_]:
    """[d][h][w] solid mask: z < h·D, and the two bottom layers (z ≤ 1) always."""
    h = check_height(height)
    z = np.arange(depth, dtype=np.float64)[:, None, None]
    solid: NDArray[np.bool_] = (z < h[None] * depth) | (z <= 1)
    return solid


# Neighbours in the previous slab: straight behind, and one voxel aside along either other axis.
_ASIDE = ((0, 0), (1, 0), (-1, 0), (0, 1), (0, -1))


def _sweep(vec: I32, length: I32, axis: int, forward: bool, tick: Callable[[], None]) -> None:
    """Propagate along one axis (0 = z, 1 = y, 2 = x) over whole slabs, one slab at a time.

    Each slab takes candidates from the slab before it: the voxel straight behind and its four
    side neighbours (the other two axes ±1), so offsets can turn corners inside one sweep. The
    stored offset points from a voxel to its solid voxel, so a neighbour's offset plus
    (neighbour - voxel) points from this voxel to the neighbour's solid voxel: a candidate.
    """
    n = vec.shape[1 + axis]
    others = [a for a in range(3) if a != axis]
    slabs = np.moveaxis(vec, 1 + axis, 1)  # views: (3, n, A, B) and (n, A, B)
    lengths = np.moveaxis(length, axis, 0)
    rows, cols = slabs.shape[2], slabs.shape[3]
    padded = np.full((3, rows + 2, cols + 2), _FAR, dtype=np.int32)  # FAR outside the volume
    deltas = []
    for sa, sb in _ASIDE:
        d = np.zeros(3, dtype=np.int32)
        d[others[0]], d[others[1]] = sa, sb
        deltas.append((sa, sb, d))
    step = -1 if forward else 1  # prev - i along the swept axis
    for i in range(1, n) if forward else range(n - 2, -1, -1):
        padded[:, 1:-1, 1:-1] = slabs[:, i + step]
        best, best_len = slabs[:, i], lengths[i]  # views, improved in place
        for sa, sb, d in deltas:
            d[axis] = step
            cand = padded[:, 1 + sa : 1 + sa + rows, 1 + sb : 1 + sb + cols] + d[:, None, None]
            sq = cand * cand
            clen = sq[0] + sq[1] + sq[2]
            better = clen < best_len
            np.copyto(best_len, clen, where=better)
            np.copyto(best, cand, where=better[None])
        tick()


SWEEPS = ((0, True), (0, False), (1, True), (1, False), (2, True), (2, False))


def danielsson(solid: NDArray[np.bool_], progress: Progress | None = None) -> NDArray[np.float64]:
    """Distance in voxels from every voxel to the nearest solid one, by vector propagation.

    Sweeps: z up, z down, y up, y down, x forward, x backward, each taking candidates from the
    previous slab's voxel behind and its four side neighbours. The stored offset is
    (dz, dy, dx) = solid voxel - this voxel; its length is the distance.
    """
    if solid.ndim != 3:
        raise DistmapError(f"the solid mask must be [d][h][w], got shape {solid.shape}")
    vec = np.where(solid[None], 0, _FAR).astype(np.int32)
    vec = np.broadcast_to(vec, (3, *solid.shape)).copy()
    length = (vec[0] * vec[0] + vec[1] * vec[1] + vec[2] * vec[2]).astype(np.int32)
    total = sum(solid.shape[axis] - 1 for axis, _ in SWEEPS)
    done = 0

    def tick() -> None:
        nonlocal done
        done += 1
        if progress is not None:
            progress(done, total)

    for axis, forward in SWEEPS:
        _sweep(vec, length, axis, forward, tick)
    out: NDArray[np.float64] = np.sqrt(length.astype(np.float64))
    return out


def exact_distance(solid: NDArray[np.bool_]) -> NDArray[np.float64]:
    """scipy's exact Euclidean distance transform, the reference for `danielsson`."""
    try:
        from scipy.ndimage import distance_transform_edt
    except ModuleNotFoundError:
        raise DistmapError("--exact needs scipy (pip install scipy)") from None
    out: NDArray[np.float64] = distance_transform_edt(~solid)
    return out


def build_volume(height: np.ndarray, depth: int = 16, *, tile: bool = False, exact: bool = False,
                 progress: Progress | None = None) -> F32:
    """The distance volume [d][h][w] of a heightmap [h][w]: min(distance / D, 1) as float32.

    `tile`: the map tiles (wrap: repeat); distances are computed on the tiled map and the
    centre tile is kept, so that they run on across the wrap. Only distances up to D voxels
    are stored, so the tiling needs to reach D + 1 voxels past the centre tile, not a whole
    tile: the centre of the 3x3 tiling, cut D + 1 voxels wide (same result, a fraction of the
    work). `exact`: scipy's EDT instead of Danielsson propagation.
    """
    h = check_height(height)
    check_depth(depth, h.shape)
    rows, cols = h.shape
    my, mx = min(depth + 1, rows), min(depth + 1, cols)
    src = np.pad(h, ((my, my), (mx, mx)), mode="wrap") if tile else h
    solid = solid_voxels(src, depth)
    dist = exact_distance(solid) if exact else danielsson(solid, progress)
    if tile:
        dist = dist[:, my : my + rows, mx : mx + cols]
    out: F32 = np.minimum(dist / depth, 1.0).astype(np.float32)
    return out
