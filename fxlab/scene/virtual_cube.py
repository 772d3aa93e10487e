"""The virtual cube map's geometry in float64 numpy (TECHNIQUES §7), the reference its GPU side is tested against.

A virtual cube is a 3x2 depth atlas of six square faces (+X, -X, +Y on the bottom row, -Y,
+Z, -Z on the top, in GL texture coordinates) rendered with a field of view a little over 90°,
and looked up through an indirection cube mapping a direction to atlas (u, v). The functions
here are that mapping, the depth every face stores for a point, and the atlas texels a
depth read-back holds, so that tests and tools never re-derive them.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fxlab.scene.camera import cube_faces_for_directions

F64 = NDArray[np.float64]

FACE_SIZE = 1024  # [talk]
ATLAS_SIZE = (3 * FACE_SIZE, 2 * FACE_SIZE)  # 3072 x 2048 [talk]
TALK_FACTOR = 0.989  # [talk] FOV factor against the large squares


def guard_band_fov(factor: float = TALK_FACTOR) -> float:
    """Degrees of field of view whose central `factor` is exactly 90°: tan(fov/2) = 1/k."""
    return math.degrees(2.0 * math.atan(1.0 / factor))


def face_tile(face: ArrayLike) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """(column, row) of each face's tile in the atlas: column f mod 3, row f div 3."""
    f = np.asarray(face, dtype=np.int64)
    return f % 3, f // 3


def atlas_uv(directions: ArrayLike, factor: float = TALK_FACTOR) -> F64:
    """(..., 2) atlas (u, v) of (..., 3) directions: the talk's indirection value, exactly.

    u = (col·N + N(0.5 + 0.5·k·a)) / 3N, v = (row·N + N(0.5 + 0.5·k·b)) / 2N with a = sc/|ma|,
    b = tc/|ma| from the GL face-selection table (a = 2s - 1, b = 2t - 1).
    """
    face, s, t = cube_faces_for_directions(directions)
    col, row = face_tile(face)
    a, b = 2.0 * s - 1.0, 2.0 * t - 1.0
    u = (col + 0.5 + 0.5 * factor * a) / 3.0
    v = (row + 0.5 + 0.5 * factor * b) / 2.0
    return np.stack([u, v], axis=-1)


def depth_ref(vectors: ArrayLike, near: float, far: float) -> F64:
    """d_ref = α + β / max(|L|): the window depth a face with `near`/`far` stores at L.

    α = 0.5(f + n)/(f - n) + 0.5, β = -f·n/(f - n); the same for the atlas faces (any FOV) and
    a real depth cube, since the field of view scales only x and y.
    """
    L = np.asarray(vectors, dtype=np.float64)
    ma = np.max(np.abs(L), axis=-1)
    alpha = 0.5 * (far + near) / (far - near) + 0.5
    beta = -far * near / (far - near)
    return np.asarray(alpha + beta / ma)


def face_distance(depth: ArrayLike, near: float, far: float) -> F64:
    """The inverse of depth_ref: distance along the face axis for a stored window depth."""
    d = np.asarray(depth, dtype=np.float64)
    alpha = 0.5 * (far + near) / (far - near) + 0.5
    beta = -far * near / (far - near)
    return np.asarray(beta / (d - alpha))


def atlas_texel(uv: ArrayLike, size: tuple[int, int] = ATLAS_SIZE) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """(row, column) of the texel a NEAREST fetch at atlas (u, v) reads, clamped to the atlas."""
    a = np.asarray(uv, dtype=np.float64)
    col = np.clip(np.floor(a[..., 0] * size[0]), 0, size[0] - 1).astype(np.int64)
    row = np.clip(np.floor(a[..., 1] * size[1]), 0, size[1] - 1).astype(np.int64)
    return row, col


def face_view(atlas: ArrayLike, face: int, face_size: int = FACE_SIZE) -> F64:
    """One face's tile (guard band included) of an atlas read back as [rows][columns]."""
    col, row = face % 3, face // 3
    a = np.asarray(atlas, dtype=np.float64)
    return a[row * face_size:(row + 1) * face_size, col * face_size:(col + 1) * face_size]
