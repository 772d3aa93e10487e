"""Triangle meshes as plain numpy arrays, plus the error and argument checking shared by generators.

A MeshData is what every mesh of an effect becomes before upload: generated primitives,
loaded OBJ/glTF files and merged scenes alike. Its vertex layout is fixed, so one vertex
shader interface (``a_position a_normal a_uv a_tangent``) fits every mesh:

    interleaved() rows: position xyz, normal xyz, uv, tangent xyz + handedness w (12 float32)

Conventions: front faces are counter-clockwise seen from outside (GL's default), normals
point out, and the bitangent is ``cross(normal, tangent.xyz) * tangent.w``.
"""

from __future__ import annotations

import difflib
import math
import numbers
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

F32 = NDArray[np.float32]
F64 = NDArray[np.float64]
U32 = NDArray[np.uint32]

FLOATS_PER_VERTEX = 12
VERTEX_STRIDE_BYTES = FLOATS_PER_VERTEX * 4
# Attribute name, float count, in the order of interleaved() (fxlab.gl.draw mirrors this).
ATTRIBUTES: tuple[tuple[str, int], ...] = (("a_position", 3), ("a_normal", 3), ("a_uv", 2), ("a_tangent", 4))


class SceneError(ValueError):
    """Bad scene input (generator name or argument, mesh file): the message says what and how to fix it."""


def closest_name(name: str, valid: Iterable[str]) -> str | None:
    """The valid name a typo most likely meant, or None when nothing is close."""
    matches = difflib.get_close_matches(name, list(valid), n=1, cutoff=0.5)
    return matches[0] if matches else None


def unknown_name_message(kind: str, name: str, valid: Iterable[str]) -> str:
    """'unknown <kind> 'x' (did you mean 'y'?); valid: a, b, c' -- one wording for every lookup."""
    names = sorted(valid)
    guess = closest_name(name, names)
    hint = f" (did you mean '{guess}'?)" if guess else ""
    return f"unknown {kind} '{name}'{hint}; valid: {', '.join(names)}"


def _normalize_rows(v: NDArray[np.floating], fallback: Sequence[float] = (0.0, 0.0, 1.0)) -> F64:
    v = np.asarray(v, dtype=np.float64)
    length = np.linalg.norm(v, axis=-1, keepdims=True)
    ok = length[..., 0] > 1e-20
    out = np.empty_like(v)
    out[ok] = v[ok] / length[ok]
    out[~ok] = np.asarray(fallback, dtype=np.float64)
    return out


@dataclass(eq=False, init=False)
class MeshData:
    """An indexed triangle mesh with the four vertex attributes every fxlab mesh carries.

    The constructor takes any array-likes, coerces them to the dtypes below and checks shapes
    and index range, so a MeshData that exists can always be uploaded.
    """

    positions: F32  # (N, 3)
    normals: F32  # (N, 3), unit length
    uvs: F32  # (N, 2)
    tangents: F32  # (N, 4): xyz unit, orthogonal to the normal; w = +1 or -1
    indices: U32  # (M, 3), counter-clockwise front faces

    def __init__(
        self,
        positions: ArrayLike,
        normals: ArrayLike,
        uvs: ArrayLike,
        tangents: ArrayLike,
        indices: ArrayLike,
    ) -> None:
        self.positions = np.ascontiguousarray(positions, dtype=np.float32).reshape(-1, 3)
        n = self.positions.shape[0]
        self.normals = np.ascontiguousarray(normals, dtype=np.float32).reshape(-1, 3)
        self.uvs = np.ascontiguousarray(uvs, dtype=np.float32).reshape(-1, 2)
        self.tangents = np.ascontiguousarray(tangents, dtype=np.float32).reshape(-1, 4)
        idx = np.asarray(indices)
        if idx.size and np.issubdtype(idx.dtype, np.signedinteger) and idx.min() < 0:
            raise SceneError("mesh indices must be non-negative")
        self.indices = np.ascontiguousarray(idx, dtype=np.uint32).reshape(-1, 3)
        for name, arr in (("normals", self.normals), ("uvs", self.uvs), ("tangents", self.tangents)):
            if arr.shape[0] != n:
                raise SceneError(f"mesh has {n} positions but {arr.shape[0]} {name}")
        if self.indices.size and int(self.indices.max()) >= n:
            raise SceneError(f"mesh index {int(self.indices.max())} is out of range for {n} vertices")

    @classmethod
    def empty(cls) -> MeshData:
        """A mesh with no vertices: the identity of merged()."""
        return cls(
            np.zeros((0, 3), np.float32),
            np.zeros((0, 3), np.float32),
            np.zeros((0, 2), np.float32),
            np.zeros((0, 4), np.float32),
            np.zeros((0, 3), np.uint32),
        )

    @classmethod
    def from_arrays(
        cls,
        positions: ArrayLike,
        indices: ArrayLike,
        normals: ArrayLike | None = None,
        uvs: ArrayLike | None = None,
    ) -> MeshData:
        """Build a complete mesh from what a file or generator has: normals and tangents are derived.

        Missing normals become area-weighted vertex normals; missing uvs are zero (tangents then
        fall back to an arbitrary frame around the normal).
        """
        from fxlab.scene.tangents import compute_tangents, vertex_normals

        pos = np.asarray(positions, dtype=np.float64).reshape(-1, 3)
        idx = np.asarray(indices, dtype=np.int64).reshape(-1, 3)
        nrm = vertex_normals(pos, idx) if normals is None else np.asarray(normals, np.float64).reshape(-1, 3)
        nrm = _normalize_rows(nrm)
        uv = np.zeros((pos.shape[0], 2)) if uvs is None else np.asarray(uvs, np.float64).reshape(-1, 2)
        tan = compute_tangents(pos, nrm, uv, idx)
        return cls(pos.astype(np.float32), nrm.astype(np.float32), uv.astype(np.float32), tan, idx)

    @property
    def vertex_count(self) -> int:
        return int(self.positions.shape[0])

    @property
    def triangle_count(self) -> int:
        return int(self.indices.shape[0])

    def interleaved(self) -> F32:
        """(N, 12) float32 rows: position, normal, uv, tangent -- the vertex buffer as uploaded."""
        return np.ascontiguousarray(np.hstack([self.positions, self.normals, self.uvs, self.tangents]))

    def face_normals(self) -> F64:
        """Unit geometric normals from the index order (CCW front), one per triangle."""
        p = self.positions.astype(np.float64)
        i = self.indices.astype(np.int64)
        n = np.cross(p[i[:, 1]] - p[i[:, 0]], p[i[:, 2]] - p[i[:, 0]])
        return _normalize_rows(n)

    def bounds(self) -> tuple[F64, F64]:
        """(min corner, max corner) of the positions; zeros for an empty mesh."""
        if self.vertex_count == 0:
            return np.zeros(3), np.zeros(3)
        p = self.positions.astype(np.float64)
        return p.min(axis=0), p.max(axis=0)

    def transformed(self, matrix: ArrayLike) -> MeshData:
        """The mesh under a 4x4 model matrix (column vectors: p' = M p).

        Normals go through the inverse transpose so they stay perpendicular under non-uniform
        scale; tangents go through M (they are surface directions). A mirroring matrix
        (negative determinant) would turn front faces into back faces and flip the tangent frame's
        handedness, so the winding is reversed and w negated to keep both right.
        """
        m = np.asarray(matrix, dtype=np.float64).reshape(4, 4)
        lin = m[:3, :3]
        det = float(np.linalg.det(lin))
        if abs(det) < 1e-300:
            raise SceneError("cannot transform a mesh by a singular matrix")
        p = self.positions.astype(np.float64)
        ph = p @ m[:3, :3].T + m[:3, 3]
        w = p @ m[3, :3] + m[3, 3]
        if not np.allclose(w, 1.0):
            ph = ph / w[:, None]
        nrm = _normalize_rows(self.normals.astype(np.float64) @ np.linalg.inv(lin))  # (M^-T n)^T = n^T M^-1
        tan_xyz = _normalize_rows(self.tangents[:, :3].astype(np.float64) @ lin.T, (1.0, 0.0, 0.0))
        hand = self.tangents[:, 3:4].astype(np.float64)
        idx = self.indices
        if det < 0:
            hand = -hand
            idx = idx[:, ::-1]
        tan = np.hstack([tan_xyz, hand])
        return MeshData(ph, nrm, self.uvs.copy(), tan, idx.copy())

    def merged(self, others: Iterable[MeshData]) -> MeshData:
        """This mesh followed by others in one vertex and index buffer (indices offset)."""
        return merge_meshes([self, *others])

    def flipped(self) -> MeshData:
        """Inside out: reversed winding, negated normals (tangent frames keep their handedness rule)."""
        tan = self.tangents.copy()
        tan[:, 3] = -tan[:, 3]
        return MeshData(
            self.positions.copy(), -self.normals, self.uvs.copy(), tan, self.indices[:, ::-1].copy()
        )


def merge_meshes(meshes: Sequence[MeshData]) -> MeshData:
    """All meshes in one; an empty sequence gives an empty mesh."""
    if not meshes:
        return MeshData.empty()
    offsets = np.cumsum([0] + [m.vertex_count for m in meshes[:-1]])
    return MeshData(
        np.vstack([m.positions for m in meshes]),
        np.vstack([m.normals for m in meshes]),
        np.vstack([m.uvs for m in meshes]),
        np.vstack([m.tangents for m in meshes]),
        np.vstack([m.indices.astype(np.int64) + int(o) for m, o in zip(meshes, offsets, strict=True)]),
    )


class ArgReader:
    """Typed, checked access to one generator's ``args`` mapping.

    Each getter records the key as valid; finish() then rejects any key nobody asked for,
    naming the closest valid one. So a generator's argument list is exactly what it reads,
    with no second list to keep in sync.
    """

    def __init__(self, what: str, args: Mapping[str, object] | None, ignore: Iterable[str] = ()) -> None:
        self.what = what
        if args is not None and not isinstance(args, Mapping):
            raise SceneError(f"{what}: args must be a mapping, not {type(args).__name__}")
        self.args: Mapping[str, object] = args or {}
        for key in self.args:
            if not isinstance(key, str):
                raise SceneError(f"{what}: argument names must be strings, got {key!r}")
        self.valid: list[str] = []
        self.ignore = set(ignore)

    def error(self, key: str, message: str) -> SceneError:
        return SceneError(f"{self.what}: argument '{key}' {message}")

    def _get(self, key: str) -> object | None:
        if key not in self.valid:
            self.valid.append(key)
        return self.args.get(key)

    def has(self, key: str) -> bool:
        if key not in self.valid:
            self.valid.append(key)
        return key in self.args and self.args[key] is not None

    def raw(self, key: str, default: object = None) -> object:
        value = self._get(key)
        return default if value is None else value

    def _number(self, key: str, value: object) -> float:
        if isinstance(value, bool) or not isinstance(value, numbers.Real):
            raise self.error(key, f"must be a number, got {value!r}")
        f = float(value)
        if not math.isfinite(f):
            raise self.error(key, f"must be finite, got {value!r}")
        return f

    def _check_range(
        self, key: str, value: float, lo: float | None, hi: float | None, positive: bool
    ) -> None:
        if positive and value <= 0:
            raise self.error(key, f"must be > 0, got {value:g}")
        if lo is not None and value < lo:
            raise self.error(key, f"must be >= {lo:g}, got {value:g}")
        if hi is not None and value > hi:
            raise self.error(key, f"must be <= {hi:g}, got {value:g}")

    def number(
        self,
        key: str,
        default: float,
        *,
        lo: float | None = None,
        hi: float | None = None,
        positive: bool = False,
    ) -> float:
        value = self._get(key)
        f = default if value is None else self._number(key, value)
        self._check_range(key, f, lo, hi, positive)
        return f

    def integer(self, key: str, default: int, *, lo: int | None = None, hi: int | None = None) -> int:
        value = self._get(key)
        if value is None:
            return default
        f = self._number(key, value)
        if f != int(f):
            raise self.error(key, f"must be an integer, got {value!r}")
        self._check_range(key, f, lo, hi, False)
        return int(f)

    def flag(self, key: str, default: bool) -> bool:
        value = self._get(key)
        if value is None:
            return default
        if not isinstance(value, bool | np.bool_):
            raise self.error(key, f"must be true or false, got {value!r}")
        return bool(value)

    def choice(self, key: str, default: str, choices: Sequence[str]) -> str:
        value = self._get(key)
        if value is None:
            return default
        if not isinstance(value, str) or value not in choices:
            guess = closest_name(str(value), choices)
            hint = f" (did you mean '{guess}'?)" if guess else ""
            raise self.error(key, f"must be one of {', '.join(choices)}, got {value!r}{hint}")
        return value

    def vec(
        self,
        key: str,
        default: Sequence[float],
        n: int | Sequence[int],
        *,
        scalar: bool = False,
        positive: bool = False,
        lo: float | None = None,
        hi: float | None = None,
    ) -> tuple[float, ...]:
        """A list of n numbers (n may be a set of allowed lengths); scalar=True also takes one number."""
        value = self._get(key)
        lengths = (n,) if isinstance(n, int) else tuple(n)
        if value is None:
            out = tuple(float(x) for x in default)
        elif scalar and isinstance(value, numbers.Real) and not isinstance(value, bool):
            out = (self._number(key, value),) * lengths[0]
        else:
            if isinstance(value, str | bytes) or not isinstance(value, Sequence | np.ndarray):
                raise self.error(
                    key, f"must be a list of {' or '.join(map(str, lengths))} numbers, got {value!r}"
                )
            items = list(value)
            if len(items) not in lengths:
                raise self.error(key, f"must have {' or '.join(map(str, lengths))} numbers, got {len(items)}")
            out = tuple(self._number(key, x) for x in items)
        for x in out:
            self._check_range(key, x, lo, hi, positive)
        return out

    def ints(
        self,
        key: str,
        default: Sequence[int],
        n: int,
        *,
        scalar: bool = False,
        lo: int | None = None,
    ) -> tuple[int, ...]:
        floats = self.vec(key, [float(d) for d in default], n, scalar=scalar)
        for f in floats:
            if f != int(f):
                raise self.error(key, f"must hold integers, got {f:g}")
            self._check_range(key, f, lo, None, False)
        return tuple(int(f) for f in floats)

    def finish(self) -> None:
        """Reject keys that no getter asked for, naming the closest valid one."""
        for key in self.args:
            if key in self.valid or key in self.ignore:
                continue
            guess = closest_name(key, self.valid)
            hint = f" (did you mean '{guess}'?)" if guess else ""
            valid = ", ".join(self.valid) if self.valid else "none"
            raise SceneError(f"{self.what}: unknown argument '{key}'{hint}; valid arguments: {valid}")
