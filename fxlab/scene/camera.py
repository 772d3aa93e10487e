"""View and projection matrices in GL conventions, the orbit camera, and cube-map face geometry.

Conventions (the same as gluLookAt / gluPerspective / glOrtho):
- column vectors, ``clip = P @ V @ M @ p``; matrices are float64 numpy 4x4 indexed [row][col];
- eye space looks down -Z with +Y up and +X right; clip depth maps near -> -1, far -> +1.

numpy is row-major, GL wants column-major: upload with ``gl_bytes(m)`` (float32 column-major
bytes, i.e. the transpose's memory) or ``gl_tuple(m)`` for moderngl ``uniform.value``; never
pass ``m.tobytes()`` directly (that is the transpose).

Cube faces follow GL: index i is ``GL_TEXTURE_CUBE_MAP_POSITIVE_X + i`` in the order +X, -X,
+Y, -Y, +Z, -Z. ``cube_face_views`` uses the forward/up table measured on llvmpipe
(TECHNIQUES §0.1) and ``cube_face_for_direction`` the GL face-selection table, so a face
rendered with ``cube_face_projection @ cube_face_views(o)[f]`` lands at exactly the (s, t)
that texture lookups use; in read-back arrays row = t*N, column = s*N.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fxlab.scene.mesh import SceneError
from fxlab.scene.transforms import rotation_between

F64 = NDArray[np.float64]

CUBE_FACE_NAMES = ("+X", "-X", "+Y", "-Y", "+Z", "-Z")
# forward, up per face (TECHNIQUES §0.1, measured: worst error 0.13 degrees at 96^2).
CUBE_FACE_FORWARD_UP: tuple[tuple[tuple[float, float, float], tuple[float, float, float]], ...] = (
    ((1.0, 0.0, 0.0), (0.0, -1.0, 0.0)),
    ((-1.0, 0.0, 0.0), (0.0, -1.0, 0.0)),
    ((0.0, 1.0, 0.0), (0.0, 0.0, 1.0)),
    ((0.0, -1.0, 0.0), (0.0, 0.0, -1.0)),
    ((0.0, 0.0, 1.0), (0.0, -1.0, 0.0)),
    ((0.0, 0.0, -1.0), (0.0, -1.0, 0.0)),
)
# GL face selection: (axis, sign) of the major axis and (component, sign) for sc and tc.
_FACE_SC_TC: tuple[tuple[tuple[int, float], tuple[int, float]], ...] = (
    ((2, -1.0), (1, -1.0)),  # +X: sc = -z, tc = -y
    ((2, +1.0), (1, -1.0)),  # -X: sc = +z, tc = -y
    ((0, +1.0), (2, +1.0)),  # +Y: sc = +x, tc = +z
    ((0, +1.0), (2, -1.0)),  # -Y: sc = +x, tc = -z
    ((0, +1.0), (1, -1.0)),  # +Z: sc = +x, tc = -y
    ((0, -1.0), (1, -1.0)),  # -Z: sc = -x, tc = -y
)


def _vec3(v: ArrayLike, what: str) -> F64:
    a = np.asarray(v, dtype=np.float64).reshape(-1)
    if a.shape != (3,) or not np.all(np.isfinite(a)):
        raise SceneError(f"{what} must be 3 finite numbers, got {v!r}")
    return a


def _t3(v: ArrayLike, what: str) -> tuple[float, float, float]:
    a = _vec3(v, what)
    return (float(a[0]), float(a[1]), float(a[2]))


def look_at(eye: ArrayLike, target: ArrayLike, up: ArrayLike = (0.0, 1.0, 0.0)) -> F64:
    """World -> eye matrix: eye at the origin looking down -Z, up projected to +Y (gluLookAt)."""
    e, t, u = _vec3(eye, "eye"), _vec3(target, "target"), _vec3(up, "up")
    f = t - e
    fl = float(np.linalg.norm(f))
    if fl < 1e-12:
        raise SceneError("look_at: eye and target coincide")
    f /= fl
    s = np.cross(f, u)
    sl = float(np.linalg.norm(s))
    if sl < 1e-9 * max(float(np.linalg.norm(u)), 1e-300):
        raise SceneError("look_at: up is parallel to the view direction")
    s /= sl
    uu = np.cross(s, f)
    m = np.eye(4)
    m[0, :3], m[1, :3], m[2, :3] = s, uu, -f
    m[0, 3], m[1, 3], m[2, 3] = -s @ e, -uu @ e, f @ e
    return m


def perspective(fov_y_deg: float, aspect: float, near: float, far: float) -> F64:
    """gluPerspective: vertical field of view in degrees; depth -near -> -1, -far -> +1."""
    if not 0.0 < fov_y_deg < 180.0:
        raise SceneError(f"perspective: fov must be in (0, 180) degrees, got {fov_y_deg}")
    if aspect <= 0.0:
        raise SceneError(f"perspective: aspect must be > 0, got {aspect}")
    if not 0.0 < near < far:
        raise SceneError(f"perspective: need 0 < near < far, got near={near}, far={far}")
    f = 1.0 / math.tan(math.radians(fov_y_deg) / 2.0)
    m = np.zeros((4, 4))
    m[0, 0] = f / aspect
    m[1, 1] = f
    m[2, 2] = (far + near) / (near - far)
    m[2, 3] = 2.0 * far * near / (near - far)
    m[3, 2] = -1.0
    return m


def orthographic(left: float, right: float, bottom: float, top: float, near: float, far: float) -> F64:
    """glOrtho: the box maps to the clip cube; depth -near -> -1, -far -> +1."""
    if right == left or top == bottom or far == near:
        raise SceneError("orthographic: the view box has zero size")
    m = np.eye(4)
    m[0, 0] = 2.0 / (right - left)
    m[1, 1] = 2.0 / (top - bottom)
    m[2, 2] = -2.0 / (far - near)
    m[0, 3] = -(right + left) / (right - left)
    m[1, 3] = -(top + bottom) / (top - bottom)
    m[2, 3] = -(far + near) / (far - near)
    return m


def linear_depth(depth: ArrayLike, near: float, far: float, perspective: bool = True) -> F64:
    """Eye distance of depth-buffer values 0..1 (GL's default depth range) for the camera planes.

    Perspective depth is hyperbolic, ``near * far / (far - d (far - near))``, which is why a
    raw depth view shows everything near white; orthographic depth is linear.
    """
    d = np.asarray(depth, dtype=np.float64)
    if perspective:
        out: F64 = near * far / (far - d * (far - near))
        return out
    return np.asarray(near + d * (far - near), dtype=np.float64)


def gl_bytes(m: ArrayLike) -> bytes:
    """float32 column-major bytes of a matrix: what glUniformMatrix*fv (transpose=false) expects."""
    return np.asarray(m, dtype=np.float32).tobytes(order="F")


def gl_tuple(m: ArrayLike) -> tuple[float, ...]:
    """Column-major flat tuple: the form moderngl's ``uniform.value`` takes for matN."""
    return tuple(float(x) for x in np.asarray(m, dtype=np.float64).flatten(order="F"))


# --- cube maps -------------------------------------------------------------------------------


def cube_face_views(origin: ArrayLike = (0.0, 0.0, 0.0)) -> list[F64]:
    """Six view matrices from origin, GL face order +X, -X, +Y, -Y, +Z, -Z."""
    o = _vec3(origin, "cube origin")
    return [look_at(o, o + np.asarray(f), up) for f, up in CUBE_FACE_FORWARD_UP]


def cube_face_projection(near: float = 0.05, far: float = 100.0) -> F64:
    """90 degree, aspect 1 projection: each face covers exactly its sixth of the sphere."""
    return perspective(90.0, 1.0, near, far)


def cube_faces_for_directions(
    directions: ArrayLike,
) -> tuple[NDArray[np.int64], F64, F64]:
    """Vectorised GL face selection for (..., 3) directions: (face, s, t), s and t in [0, 1].

    Ties between axes go to X, then Y, then Z (real directions never tie in practice).
    """
    d = np.asarray(directions, dtype=np.float64)
    if d.shape[-1] != 3:
        raise SceneError("cube face selection needs (..., 3) directions")
    a = np.abs(d)
    axis = np.where(
        (a[..., 0] >= a[..., 1]) & (a[..., 0] >= a[..., 2]), 0, np.where(a[..., 1] >= a[..., 2], 1, 2)
    )
    ma_signed = np.take_along_axis(d, axis[..., None], axis=-1)[..., 0]
    face = axis * 2 + (ma_signed < 0)
    ma = np.abs(ma_signed)
    if np.any(ma == 0):
        raise SceneError("cube face selection of a zero direction")
    sc = np.zeros(d.shape[:-1])
    tc = np.zeros(d.shape[:-1])
    for f, ((si, ss), (ti, ts)) in enumerate(_FACE_SC_TC):
        sel = face == f
        sc[sel] = ss * d[..., si][sel]
        tc[sel] = ts * d[..., ti][sel]
    s = (sc / ma + 1.0) / 2.0
    t = (tc / ma + 1.0) / 2.0
    return face.astype(np.int64), s, t


def cube_face_for_direction(direction: ArrayLike) -> tuple[int, float, float]:
    """(face index, s, t) that a cube-map lookup with this direction reads (GL spec table)."""
    d = _vec3(direction, "direction")
    face, s, t = cube_faces_for_directions(d[None, :])
    return int(face[0]), float(s[0]), float(t[0])


def cube_direction(face: int, s: ArrayLike, t: ArrayLike) -> F64:
    """Inverse of face selection: the (unnormalised, major component +-1) direction of (face, s, t)."""
    if not 0 <= face < 6:
        raise SceneError(f"cube face index must be 0..5, got {face}")
    sc = 2.0 * np.asarray(s, dtype=np.float64) - 1.0
    tc = 2.0 * np.asarray(t, dtype=np.float64) - 1.0
    sc, tc = np.broadcast_arrays(sc, tc)
    d = np.zeros((*sc.shape, 3))
    major = face // 2
    d[..., major] = -1.0 if face % 2 else 1.0
    (si, ss), (ti, ts) = _FACE_SC_TC[face]
    d[..., si] = ss * sc
    d[..., ti] = ts * tc
    return d


def cube_texel_directions(size: int) -> F64:
    """[6][size][size][3] unit directions of texel centres (row = t*N, column = s*N)."""
    if size < 1:
        raise SceneError(f"cube size must be >= 1, got {size}")
    c = (np.arange(size) + 0.5) / size
    s, t = np.meshgrid(c, c)  # s varies along columns, t along rows
    dirs = np.stack([cube_direction(f, s, t) for f in range(6)])
    return np.asarray(dirs / np.linalg.norm(dirs, axis=-1, keepdims=True))


# --- orbit camera ----------------------------------------------------------------------------

CameraType = Literal["perspective", "orthographic"]
_CAMERA_FIELDS = ("type", "fov", "extent", "near", "far", "target", "distance", "yaw", "pitch", "up")
PITCH_LIMIT = 89.0


@dataclass
class OrbitCamera:
    """The effect camera: an eye orbiting ``target`` at ``distance``; yaw about ``up``, pitch above horizon.

    yaw = pitch = 0 puts the eye on +Z of the target (for up = +Y); positive yaw turns the eye
    towards +X, positive pitch raises it. Pitch stays within +-89 degrees so the view never
    becomes parallel to ``up``.
    """

    type: CameraType = "perspective"
    fov: float = 45.0
    extent: tuple[float, float, float, float] = (-1.25, 1.25, -1.25, 1.25)
    near: float = 0.1
    far: float = 100.0
    target: tuple[float, float, float] = (0.0, 0.0, 0.0)
    distance: float = 3.0
    yaw: float = 30.0  # defaults match fxlab.graph.spec.CameraSpec
    pitch: float = 15.0
    up: tuple[float, float, float] = field(default=(0.0, 1.0, 0.0))

    def __post_init__(self) -> None:
        if self.type not in ("perspective", "orthographic"):
            raise SceneError(f"camera type must be perspective or orthographic, got {self.type!r}")
        self.type = "orthographic" if self.type == "orthographic" else "perspective"
        self.target = _t3(self.target, "camera target")
        self.up = _t3(self.up, "camera up")
        ext = np.asarray(self.extent, dtype=np.float64).reshape(-1)
        if ext.shape != (4,) or not np.all(np.isfinite(ext)):
            raise SceneError(f"camera extent must be [left, right, bottom, top], got {self.extent!r}")
        self.extent = (float(ext[0]), float(ext[1]), float(ext[2]), float(ext[3]))
        if np.linalg.norm(self.up) < 1e-12:
            raise SceneError("camera up must not be zero")
        if self.distance <= 0:
            raise SceneError(f"camera distance must be > 0, got {self.distance}")
        self.pitch = float(np.clip(self.pitch, -PITCH_LIMIT, PITCH_LIMIT))

    @classmethod
    def from_spec(cls, spec: Any) -> OrbitCamera:
        """From any object (or mapping) with some of the camera keys; missing ones keep defaults."""
        values: dict[str, Any] = {}
        for name in _CAMERA_FIELDS:
            value = spec.get(name) if isinstance(spec, Mapping) else getattr(spec, name, None)
            if value is None:
                continue
            if name in ("extent", "target", "up"):
                value = tuple(float(v) for v in value)
            elif name != "type":
                value = float(value)
            values[name] = value
        return cls(**values)

    def view_state(self) -> dict[str, object]:
        """What a preset saves of the view: orbit angles, distance and target (and fov or extent)."""
        out: dict[str, object] = {"yaw": round(self.yaw, 4), "pitch": round(self.pitch, 4),
                                  "distance": round(self.distance, 6),
                                  "target": [round(float(v), 6) for v in self.target]}
        if self.type == "perspective":
            out["fov"] = round(self.fov, 4)
        else:
            out["extent"] = [round(float(v), 6) for v in self.extent]
        return out

    def with_view(self, view: Mapping[str, Any]) -> OrbitCamera:
        """A copy with the keys of a saved view (view_state's) set; the other fields kept."""
        fields = {k: getattr(self, k) for k in _CAMERA_FIELDS}
        for key, value in view.items():
            if key in ("target", "extent"):
                fields[key] = tuple(float(v) for v in value)
            elif key in ("yaw", "pitch", "distance", "fov"):
                fields[key] = float(value)
        return OrbitCamera(**fields)

    def _frame(self) -> F64:
        """Rotation taking the canonical +Y-up frame to this camera's up."""
        return np.asarray(rotation_between((0.0, 1.0, 0.0), self.up)[:3, :3])

    def eye(self) -> F64:
        yaw, pitch = math.radians(self.yaw), math.radians(self.pitch)
        offset = np.array([math.sin(yaw) * math.cos(pitch), math.sin(pitch), math.cos(yaw) * math.cos(pitch)])
        eye: F64 = self._frame() @ offset * self.distance + np.asarray(self.target, dtype=np.float64)
        return eye

    def view(self) -> F64:
        return look_at(self.eye(), self.target, self.up)

    def projection(self, aspect: float, fit_aspect: bool = True) -> F64:
        """Perspective from fov, or orthographic from extent.

        With fit_aspect the orthographic box is widened about its centre (never cropped) so that
        pixels stay square on a viewport of this aspect; a box that already has that aspect is
        used exactly.
        """
        if self.type == "perspective":
            return perspective(self.fov, aspect, self.near, self.far)
        left, right, bottom, top = self.extent
        if fit_aspect:
            if aspect <= 0:
                raise SceneError(f"projection: aspect must be > 0, got {aspect}")
            w, h = right - left, top - bottom
            cx, cy = (left + right) / 2, (bottom + top) / 2
            if w / h < aspect:
                w = h * aspect
            elif w / h > aspect:
                h = w / aspect
            left, right, bottom, top = cx - w / 2, cx + w / 2, cy - h / 2, cy + h / 2
        return orthographic(left, right, bottom, top, self.near, self.far)

    def orbit(self, dx_deg: float, dy_deg: float) -> None:
        """Turn yaw by dx, pitch by dy (degrees), pitch clamped to +-89."""
        self.yaw = (self.yaw + dx_deg) % 360.0
        self.pitch = float(np.clip(self.pitch + dy_deg, -PITCH_LIMIT, PITCH_LIMIT))

    def zoom(self, factor: float) -> None:
        """Scale the distance (factor < 1 moves in); orthographic cameras also scale the extent."""
        if factor <= 0:
            raise SceneError(f"zoom factor must be > 0, got {factor}")
        self.distance = max(self.distance * factor, 1e-6)
        if self.type == "orthographic":
            left, right, bottom, top = self.extent
            cx, cy = (left + right) / 2, (bottom + top) / 2
            self.extent = (
                cx + (left - cx) * factor,
                cx + (right - cx) * factor,
                cy + (bottom - cy) * factor,
                cy + (top - cy) * factor,
            )

    def pan(self, dx: float, dy: float) -> None:
        """Move target and eye by dx along the view's right and dy along its up (world units)."""
        v = self.view()
        right, up = v[0, :3], v[1, :3]
        self.target = _t3(np.asarray(self.target) + dx * right + dy * up, "camera target")
