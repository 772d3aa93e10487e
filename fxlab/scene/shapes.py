"""The basic closed shapes (sphere, capsule, torus, box, plane) and the grid/lathe machinery they share.

Split out of fxlab.scene.primitives so the parametric-surface code lives on its own; the
composite figures and the furniture build on these. Conventions (CCW front faces seen from
outside, unmirrored uv maps, outward normals) are described in fxlab.scene.primitives.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from fxlab.scene.mesh import MeshData, SceneError
from fxlab.scene.tangents import compute_tangents

F64 = NDArray[np.float64]
Vec3 = tuple[float, float, float]


def _grid_indices(rows: int, cols: int) -> NDArray[np.int64]:
    """Two CCW-in-uv triangles per cell of a (rows+1) x (cols+1) vertex grid (u along cols, v along rows)."""
    j, i = np.meshgrid(np.arange(rows), np.arange(cols), indexing="ij")
    v00 = (j * (cols + 1) + i).ravel()
    v01 = v00 + 1
    v10 = v00 + cols + 1
    v11 = v10 + 1
    return np.concatenate([np.stack([v00, v01, v11], 1), np.stack([v00, v11, v10], 1)])


def _finish(
    positions: F64, normals: F64, uvs: F64, indices: NDArray[np.int64], drop_degenerate: bool = True
) -> MeshData:
    """Drop zero-area triangles (poles, cone tips), derive tangents, pack into MeshData."""
    if drop_degenerate and indices.size:
        p = positions
        area2 = np.linalg.norm(
            np.cross(p[indices[:, 1]] - p[indices[:, 0]], p[indices[:, 2]] - p[indices[:, 0]]), axis=1
        )
        scale = max(float(np.ptp(p, axis=0).max()), 1e-30) if p.size else 1.0
        indices = indices[area2 > 1e-12 * scale * scale]
    tangents = compute_tangents(positions, normals, uvs, indices)
    return MeshData(positions, normals, uvs, tangents, indices)


def _lathe(profile_r: F64, profile_y: F64, normal_r: F64, normal_y: F64, v: F64, slices: int) -> MeshData:
    """Surface of revolution about +Y from a profile ordered bottom to top (v increasing).

    The angle phi = 2*pi*u runs from +X towards -Z (counter-clockwise seen from +Y), which with
    v increasing upwards makes the uv map unmirrored seen from outside.
    """
    u = np.linspace(0.0, 1.0, slices + 1)
    phi = 2.0 * math.pi * u
    cos_p, sin_p = np.cos(phi), -np.sin(phi)
    rows = len(profile_r)
    pos = np.stack(
        [
            profile_r[:, None] * cos_p[None, :],
            np.repeat(profile_y[:, None], slices + 1, 1),
            profile_r[:, None] * sin_p[None, :],
        ],
        axis=-1,
    ).reshape(-1, 3)
    nrm = np.stack(
        [
            normal_r[:, None] * cos_p[None, :],
            np.repeat(normal_y[:, None], slices + 1, 1),
            normal_r[:, None] * sin_p[None, :],
        ],
        axis=-1,
    ).reshape(-1, 3)
    uvs = np.stack([np.tile(u, rows), np.repeat(v, slices + 1)], axis=1).reshape(rows, slices + 1, 2)
    # At a pole all columns meet in one point and each cell keeps one triangle touching it: give
    # that triangle's pole vertex the cell's centre u, so the texture does not twist there.
    if abs(profile_r[0]) < 1e-12:
        uvs[0, :, 0] = np.minimum(u + 0.5 / slices, 1.0)  # bottom cell i uses pole column i
    if abs(profile_r[-1]) < 1e-12:
        uvs[-1, :, 0] = np.maximum(u - 0.5 / slices, 0.0)  # top cell i uses pole column i + 1
    return _finish(pos, nrm, uvs.reshape(-1, 2), _grid_indices(rows - 1, slices))


def _check_segments(name: str, value: int, minimum: int) -> int:
    if value < minimum:
        raise SceneError(f"{name}: needs at least {minimum} segments, got {value}")
    return value


def sphere(radius: float = 1.0, slices: int = 50, stacks: int = 50) -> MeshData:
    """UV sphere centred on the origin; u around +Y from +X, v = 0 at the south pole, 1 at the north."""
    _check_segments("sphere slices", slices, 3)
    _check_segments("sphere stacks", stacks, 2)
    theta = np.linspace(math.pi, 0.0, stacks + 1)  # polar angle from +Y, south to north
    nr, ny = np.sin(theta), np.cos(theta)
    nr[0] = nr[-1] = 0.0
    v = np.linspace(0.0, 1.0, stacks + 1)
    return _lathe(radius * nr, radius * ny, nr, ny, v, slices)


def capsule(
    radius: float = 0.5, height: float = 2.0, segments: tuple[int, int] = (32, 8), cylinder_rings: int = 1
) -> MeshData:
    """Capsule along Y centred on the origin; height is tip to tip (>= 2 * radius), rings per hemisphere."""
    slices, rings = segments
    _check_segments("capsule slices", slices, 3)
    _check_segments("capsule rings", rings, 1)
    if height < 2 * radius:
        raise SceneError(f"capsule: height {height} is less than 2 * radius {radius}")
    half = height / 2.0 - radius
    a = np.linspace(-math.pi / 2, 0.0, rings + 1)  # bottom cap: latitude -90 .. 0
    b = np.linspace(0.0, math.pi / 2, rings + 1)
    nr_b, ny_b = np.cos(a), np.sin(a)
    nr_t, ny_t = np.cos(b), np.sin(b)
    cyl = np.linspace(-half, half, cylinder_rings + 1)[1:-1]
    nr = np.concatenate([nr_b, np.ones_like(cyl), nr_t]) if half > 0 else np.concatenate([nr_b, nr_t[1:]])
    ny = np.concatenate([ny_b, np.zeros_like(cyl), ny_t]) if half > 0 else np.concatenate([ny_b, ny_t[1:]])
    y = np.concatenate([radius * ny_b - half, cyl, radius * ny_t + half]) if half > 0 else radius * ny
    nr[0] = nr[-1] = 0.0
    r = radius * nr
    # v by arc length along the profile, so texels are evenly sized.
    steps = np.hypot(np.diff(r), np.diff(y))
    v = np.concatenate([[0.0], np.cumsum(steps)])
    v /= v[-1]
    return _lathe(r, y, nr, ny, v, slices)


def torus(major: float = 1.0, minor: float = 0.3, segments: tuple[int, int] = (64, 24)) -> MeshData:
    """Torus around +Y in the XZ plane; u along the ring (from +X towards -Z), v around the tube."""
    seg_u, seg_v = segments
    _check_segments("torus segments", seg_u, 3)
    _check_segments("torus segments", seg_v, 3)
    if minor <= 0 or major <= minor:
        raise SceneError(f"torus: need 0 < minor < major, got major={major}, minor={minor}")
    u = np.linspace(0.0, 1.0, seg_u + 1)
    v = np.linspace(0.0, 1.0, seg_v + 1)
    vv, uu = np.meshgrid(v, u, indexing="ij")
    phi, th = 2 * math.pi * uu, 2 * math.pi * vv
    ring = major + minor * np.cos(th)
    pos = np.stack([ring * np.cos(phi), minor * np.sin(th), -ring * np.sin(phi)], -1).reshape(-1, 3)
    nrm = np.stack([np.cos(th) * np.cos(phi), np.sin(th), -np.cos(th) * np.sin(phi)], -1).reshape(-1, 3)
    uvs = np.stack([uu.ravel(), vv.ravel()], 1)
    return _finish(pos, nrm, uvs, _grid_indices(seg_v, seg_u))


_BOX_FACES: tuple[tuple[Vec3, Vec3, Vec3], ...] = (
    # normal, u axis, v axis with u x v = normal (unmirrored seen from outside)
    ((1, 0, 0), (0, 0, -1), (0, 1, 0)),
    ((-1, 0, 0), (0, 0, 1), (0, 1, 0)),
    ((0, 1, 0), (1, 0, 0), (0, 0, -1)),
    ((0, -1, 0), (1, 0, 0), (0, 0, 1)),
    ((0, 0, 1), (1, 0, 0), (0, 1, 0)),
    ((0, 0, -1), (-1, 0, 0), (0, 1, 0)),
)


def box(size: float | Sequence[float] = (1.0, 1.0, 1.0), inward: bool = False) -> MeshData:
    """Axis-aligned box centred on the origin, 4 vertices per face (flat normals, uv 0..1 per face).

    inward=True turns it into a room: faces and normals point in, uvs unmirrored seen from inside.
    """
    s = np.broadcast_to(np.asarray(size, dtype=np.float64), (3,))
    if np.any(s <= 0):
        raise SceneError(f"box: size must be > 0, got {size!r}")
    half = s / 2.0
    pos, nrm, uvs, idx = [], [], [], []
    corners = ((0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0))
    for k, (n, ua, va) in enumerate(_BOX_FACES):
        nv, uv_, vv = (np.asarray(x, dtype=np.float64) for x in (n, ua, va))
        if inward:
            uv_ = -uv_
        for cu, cv in corners:
            pos.append((nv + (2 * cu - 1) * uv_ + (2 * cv - 1) * vv) * half)
            nrm.append(-nv if inward else nv)
            uvs.append((cu, cv))
        b = 4 * k
        idx += [(b, b + 1, b + 2), (b, b + 2, b + 3)]
    return _finish(np.array(pos), np.array(nrm), np.array(uvs), np.array(idx, dtype=np.int64))


def plane(size: float | Sequence[float] = (1.0, 1.0), segments: tuple[int, int] = (1, 1)) -> MeshData:
    """Plane in XZ centred on the origin, facing +Y; u along +X, v along -Z (unmirrored from above)."""
    sx, sz = np.broadcast_to(np.asarray(size, dtype=np.float64), (2,))
    nx, nz = segments
    _check_segments("plane segments", nx, 1)
    _check_segments("plane segments", nz, 1)
    if sx <= 0 or sz <= 0:
        raise SceneError(f"plane: size must be > 0, got {size!r}")
    u = np.linspace(0.0, 1.0, nx + 1)
    v = np.linspace(0.0, 1.0, nz + 1)
    vv, uu = np.meshgrid(v, u, indexing="ij")
    pos = np.stack([(uu - 0.5) * sx, np.zeros_like(uu), (0.5 - vv) * sz], -1).reshape(-1, 3)
    nrm = np.tile([0.0, 1.0, 0.0], (pos.shape[0], 1))
    uvs = np.stack([uu.ravel(), vv.ravel()], 1)
    return _finish(pos, nrm, uvs, _grid_indices(nz, nx))
