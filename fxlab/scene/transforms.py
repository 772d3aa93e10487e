"""4x4 affine transforms in GL's column-vector convention (p' = M @ p), float64.

``model_matrix(translate, rotate, scale)`` is what a mesh entry's ``translate``/``rotate``/
``scale`` keys mean: scale first, then rotate, then translate. ``rotate`` is Euler degrees
"XYZ": about X first, then Y, then Z (all about the fixed world axes), i.e.
R = Rz @ Ry @ Rx. To upload any of these to GL use ``fxlab.scene.camera.gl_bytes``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fxlab.scene.mesh import SceneError

F64 = NDArray[np.float64]


def identity() -> F64:
    return np.eye(4)


def translation(offset: ArrayLike) -> F64:
    m = np.eye(4)
    m[:3, 3] = np.asarray(offset, dtype=np.float64).reshape(3)
    return m


def scaling(factor: float | ArrayLike) -> F64:
    """Uniform (a number) or per-axis (3 numbers) scale."""
    s = np.broadcast_to(np.asarray(factor, dtype=np.float64), (3,))
    return np.diag([s[0], s[1], s[2], 1.0])


def rotation_x(degrees: float) -> F64:
    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1]], dtype=np.float64)


def rotation_y(degrees: float) -> F64:
    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    return np.array([[c, 0, s, 0], [0, 1, 0, 0], [-s, 0, c, 0], [0, 0, 0, 1]], dtype=np.float64)


def rotation_z(degrees: float) -> F64:
    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]], dtype=np.float64)


def rotation_euler_xyz(degrees: Sequence[float] | ArrayLike) -> F64:
    """Rotate about X, then Y, then Z (world axes): Rz @ Ry @ Rx."""
    x, y, z = (float(v) for v in np.asarray(degrees, dtype=np.float64).reshape(3))
    return rotation_z(z) @ rotation_y(y) @ rotation_x(x)


def rotation_axis_angle(axis: ArrayLike, degrees: float) -> F64:
    """Right-handed rotation about a unit axis (Rodrigues)."""
    a = np.asarray(axis, dtype=np.float64).reshape(3)
    length = float(np.linalg.norm(a))
    if length < 1e-12:
        raise SceneError("rotation axis must not be zero")
    a = a / length
    th = math.radians(degrees)
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    r = np.eye(3) + math.sin(th) * k + (1 - math.cos(th)) * (k @ k)
    m = np.eye(4)
    m[:3, :3] = r
    return m


def rotation_between(a: ArrayLike, b: ArrayLike) -> F64:
    """The shortest rotation taking direction a to b (180 degrees about a perpendicular if opposite)."""
    u = np.asarray(a, dtype=np.float64).reshape(3)
    v = np.asarray(b, dtype=np.float64).reshape(3)
    nu, nv = float(np.linalg.norm(u)), float(np.linalg.norm(v))
    if nu < 1e-12 or nv < 1e-12:
        raise SceneError("rotation_between needs two non-zero directions")
    u, v = u / nu, v / nv
    axis = np.cross(u, v)
    s = float(np.linalg.norm(axis))
    c = float(np.clip(np.dot(u, v), -1.0, 1.0))
    if s < 1e-12:
        if c > 0:
            return np.eye(4)
        perp = np.cross(u, [1.0, 0.0, 0.0] if abs(u[0]) < 0.9 else [0.0, 1.0, 0.0])
        return rotation_axis_angle(perp, 180.0)
    return rotation_axis_angle(axis, math.degrees(math.atan2(s, c)))


def model_matrix(
    translate: ArrayLike = (0.0, 0.0, 0.0),
    rotate_euler_deg_xyz: ArrayLike = (0.0, 0.0, 0.0),
    scale: float | ArrayLike = 1.0,
) -> F64:
    """T @ R @ S: the u_model of a mesh entry (scale, then rotate XYZ, then translate)."""
    return translation(translate) @ rotation_euler_xyz(rotate_euler_deg_xyz) @ scaling(scale)


def normal_matrix(model: ArrayLike) -> F64:
    """3x3 inverse transpose of the model's linear part: normals stay perpendicular under any scale."""
    m = np.asarray(model, dtype=np.float64).reshape(4, 4)[:3, :3]
    if abs(np.linalg.det(m)) < 1e-300:
        raise SceneError("normal_matrix of a singular matrix")
    return np.asarray(np.linalg.inv(m).T)


def transform_points(matrix: ArrayLike, points: ArrayLike) -> F64:
    """Apply a 4x4 to (..., 3) points, with the perspective divide."""
    m = np.asarray(matrix, dtype=np.float64).reshape(4, 4)
    p = np.asarray(points, dtype=np.float64)
    h = p @ m[:3, :3].T + m[:3, 3]
    w = p @ m[3, :3] + m[3, 3]
    return np.asarray(h / np.asarray(w)[..., None])


def transform_directions(matrix: ArrayLike, directions: ArrayLike) -> F64:
    """Apply the 4x4's linear part to (..., 3) directions (no translation, no normalisation)."""
    m = np.asarray(matrix, dtype=np.float64).reshape(4, 4)
    return np.asarray(np.asarray(directions, dtype=np.float64) @ m[:3, :3].T)
