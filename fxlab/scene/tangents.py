"""Per-vertex normals and tangent frames, so normal maps and tangent-space effects work on any mesh.

Tangents follow Lengyel ("Computing Tangent Space Basis Vectors for an Arbitrary Mesh", 2001):
each triangle contributes the object-space directions of increasing u (sdir) and v (tdir); the
summed sdir is Gram-Schmidt orthogonalised against the vertex normal, and the handedness
w = sign(dot(cross(n, t), tdir)) records whether the uv map is mirrored there, so that
``bitangent = cross(normal, tangent.xyz) * w`` (the convention shaders use).

Vertices that get no usable uv direction (zero or degenerate uvs, e.g. a loaded mesh without
texture coordinates) fall back to a stable frame built from the normal alone, so every tangent
is finite and unit length.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

F32 = NDArray[np.float32]
F64 = NDArray[np.float64]


def vertex_normals(positions: ArrayLike, indices: ArrayLike) -> F64:
    """Area-weighted vertex normals from the CCW index order (unit; +Z where a vertex has no area)."""
    p = np.asarray(positions, dtype=np.float64).reshape(-1, 3)
    idx = np.asarray(indices, dtype=np.int64).reshape(-1, 3)
    acc = np.zeros_like(p)
    if idx.size:
        fn = np.cross(p[idx[:, 1]] - p[idx[:, 0]], p[idx[:, 2]] - p[idx[:, 0]])  # length = 2 * area
        for k in range(3):
            np.add.at(acc, idx[:, k], fn)
    return _unit(acc, np.array([0.0, 0.0, 1.0]))


def _unit(v: F64, fallback: F64) -> F64:
    length = np.linalg.norm(v, axis=1)
    ok = length > 1e-20
    out = np.tile(fallback, (v.shape[0], 1))
    out[ok] = v[ok] / length[ok, None]
    return out


def fallback_tangents(normals: ArrayLike) -> F64:
    """A unit tangent perpendicular to each normal with no uv to go by.

    World +X projected onto the tangent plane (then +Z when the normal is nearly X), a
    choice that varies smoothly over most of a surface.
    """
    n = np.asarray(normals, dtype=np.float64).reshape(-1, 3)
    ref = np.tile([1.0, 0.0, 0.0], (n.shape[0], 1))
    near_x = np.abs(n[:, 0]) > 0.9
    ref[near_x] = [0.0, 0.0, 1.0]
    t = ref - n * np.sum(n * ref, axis=1, keepdims=True)
    return _unit(t, np.array([1.0, 0.0, 0.0]))


def compute_tangents(positions: ArrayLike, normals: ArrayLike, uvs: ArrayLike, indices: ArrayLike) -> F32:
    """(N, 4) float32 tangents: xyz unit and orthogonal to the normal, w = +1 or -1."""
    p = np.asarray(positions, dtype=np.float64).reshape(-1, 3)
    n = np.asarray(normals, dtype=np.float64).reshape(-1, 3)
    uv = np.asarray(uvs, dtype=np.float64).reshape(-1, 2)
    idx = np.asarray(indices, dtype=np.int64).reshape(-1, 3)
    count = p.shape[0]
    sacc = np.zeros((count, 3))
    tacc = np.zeros((count, 3))
    if idx.size:
        p0, p1, p2 = p[idx[:, 0]], p[idx[:, 1]], p[idx[:, 2]]
        w0, w1, w2 = uv[idx[:, 0]], uv[idx[:, 1]], uv[idx[:, 2]]
        e1, e2 = p1 - p0, p2 - p0
        du1, dv1 = w1[:, 0] - w0[:, 0], w1[:, 1] - w0[:, 1]
        du2, dv2 = w2[:, 0] - w0[:, 0], w2[:, 1] - w0[:, 1]
        det = du1 * dv2 - du2 * dv1
        # A triangle whose uvs are (nearly) collinear says nothing about the uv directions.
        uv_area = np.abs(det)
        scale = np.maximum(np.abs(du1) + np.abs(du2), np.abs(dv1) + np.abs(dv2)) ** 2
        good = uv_area > 1e-12 * np.maximum(scale, 1e-30)
        good &= uv_area > 1e-20
        r = np.zeros_like(det)
        r[good] = 1.0 / det[good]
        sdir = (e1 * dv2[:, None] - e2 * dv1[:, None]) * r[:, None]
        tdir = (e2 * du1[:, None] - e1 * du2[:, None]) * r[:, None]
        # Unnormalised sums: sdir scales with edge length / uv length, Lengyel's weighting.
        for k in range(3):
            np.add.at(sacc, idx[good, k], sdir[good])
            np.add.at(tacc, idx[good, k], tdir[good])
    t = sacc - n * np.sum(n * sacc, axis=1, keepdims=True)
    length = np.linalg.norm(t, axis=1)
    ref_len = np.linalg.norm(sacc, axis=1)
    ok = (length > 1e-6 * np.maximum(ref_len, 1e-30)) & (length > 1e-20)
    out = fallback_tangents(n)
    out[ok] = t[ok] / length[ok, None]
    hand = np.where(np.sum(np.cross(n, out) * tacc, axis=1) < 0.0, -1.0, 1.0)
    return np.hstack([out, hand[:, None]]).astype(np.float32)
