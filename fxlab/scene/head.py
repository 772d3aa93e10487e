"""A procedural head with blend shapes and a two-bone chain (neck, jaw), and its CPU reference deformation.

The head is a deformed sphere on a regular (u, v) grid: u runs around the head (u = 0.5 is the
face, the seam is at the back), v from the neck opening (0) to the crown (1). The grid makes
scalp cells and uv -> triangle lookups exact, which the hair module relies on.

Deformation order is morph first, then skin (TECHNIQUES §8):

    p_m = p_0 + sum_k w_k dP_k          n_m = normalize(n_0 + sum_k w_k dN_k)     (frames are embedded
    p   = sum_b s_b M_b p_m             t_m = t_0 + sum_k w_k dT_k                  in the morph targets)
    n, t rotated by the same blended matrices, then re-orthonormalised.

The GPU does this in ``effects/hair/deform.frag`` from the texture ``rig_texture`` packs;
``deform`` here is the float64 reference the oracle tests compare it with.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from fxlab.scene.mesh import MeshData
from fxlab.scene.tangents import compute_tangents, vertex_normals

F64 = NDArray[np.float64]
F32 = NDArray[np.float32]

MORPHS = ("jaw_open", "cheek_puff", "smile")
RIG_WIDTH = 256  # texels per row of the rig texture (effects/hair: RIG_WIDTH define)
NECK_PIVOT = (0.0, -0.95, -0.05)
JAW_HINGE = (0.0, -0.25, -0.05)  # the jaw rotates about the x axis through this point
RADII = (0.74, 1.0, 0.86)


@dataclass(frozen=True)
class Head:
    """The rest mesh, its morph targets (position, normal, tangent deltas) and the jaw bone weight."""

    mesh: MeshData
    detail: tuple[int, int]  # quads around (u) and up (v)
    morph_pos: F64  # (M, N, 3)
    morph_nrm: F64  # (M, N, 3)
    morph_tan: F64  # (M, N, 3)
    jaw_weight: F64  # (N,); the neck bone has 1 - jaw_weight

    @property
    def vertex_count(self) -> int:
        return self.mesh.vertex_count


@dataclass(frozen=True)
class Pose:
    """Slider values: morph weights, neck rotation (degrees, yaw-pitch-roll), head offset and jaw angle."""

    weights: tuple[float, float, float] = (0.0, 0.0, 0.0)  # in MORPHS order
    neck: tuple[float, float, float] = (0.0, 0.0, 0.0)
    offset: tuple[float, float, float] = (0.0, 0.0, 0.0)
    jaw: float = 0.0

    @classmethod
    def from_values(cls, values: Mapping[str, object]) -> Pose:
        """The pose the effect's uniforms describe (names as in effects/hair/deform.frag)."""

        def f(name: str, default: float = 0.0) -> float:
            return float(values.get(name, default))  # type: ignore[arg-type]

        def v3(name: str) -> tuple[float, float, float]:
            x = values.get(name, (0.0, 0.0, 0.0))
            a = [float(c) for c in x]  # type: ignore[attr-defined]
            return (a[0], a[1], a[2])

        return cls(
            (f("jawOpen"), f("cheekPuff"), f("smile")),
            (f("neckYaw"), f("neckPitch"), f("neckRoll")),
            v3("headOffset"),
            f("jawAngle"),
        )


def _smoothstep(e0: float, e1: float, x: F64) -> F64:
    t = np.clip((x - e0) / (e1 - e0), 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


def head_surface(u: F64, v: F64) -> F64:
    """Rest position of the head at grid coordinates (u, v): a skull, narrower jaw, chin and nose."""
    phi = (1.0 - v) * 0.86 * math.pi  # polar angle from the crown
    lam = 2.0 * math.pi * u
    d = np.stack([-np.sin(phi) * np.sin(lam), np.cos(phi), -np.sin(phi) * np.cos(lam)], axis=-1)
    p = d * np.asarray(RADII)
    y = d[..., 1]
    front = np.clip(d[..., 2], 0.0, 1.0)
    lower = _smoothstep(0.0, -0.8, y)
    p[..., 0] *= 1.0 - 0.22 * lower
    p[..., 2] *= 1.0 + 0.08 * lower * front
    x = d[..., 0]
    nose = 0.13 * np.exp(-((x / 0.12) ** 2) - ((y + 0.05) / 0.16) ** 2) * front
    eyes = -0.07 * np.exp(-(((np.abs(x) - 0.3) / 0.13) ** 2) - ((y - 0.12) / 0.09) ** 2) * front
    brow = 0.035 * np.exp(-(((np.abs(x) - 0.28) / 0.2) ** 2) - ((y - 0.27) / 0.05) ** 2) * front
    lips = 0.03 * np.exp(-((x / 0.2) ** 2) - ((y + 0.47) / 0.06) ** 2) * front
    mouth = -0.025 * np.exp(-((x / 0.17) ** 4) - ((y + 0.475) / 0.012) ** 2) * front
    chin = 0.05 * np.exp(-((x / 0.16) ** 2) - ((y + 0.72) / 0.1) ** 2) * front
    p[..., 2] += nose + eyes + brow + lips + mouth + chin
    return np.asarray(p, np.float64)


def _grid(detail: tuple[int, int]) -> tuple[F64, F64, NDArray[np.int64]]:
    nu, nv = detail
    u, v = np.meshgrid(np.linspace(0.0, 1.0, nu + 1), np.linspace(0.0, 1.0, nv + 1))
    uv = np.stack([u.ravel(), v.ravel()], axis=-1)
    tris = []
    for j in range(nv):
        for i in range(nu):
            a = j * (nu + 1) + i
            b, c, d = a + 1, a + nu + 2, a + nu + 1
            tris.append((a, b, c))
            tris.append((a, c, d))
    return uv, head_surface(uv[:, 0], uv[:, 1]), np.asarray(tris, dtype=np.int64)


def _morph_offsets(p: F64, n: F64) -> F64:
    """(M, N, 3) position deltas of the blend shapes, as smooth functions of the rest position."""
    x, y, z = p[:, 0], p[:, 1], p[:, 2]
    front = _smoothstep(0.1, 0.6, z)
    jaw = np.zeros_like(p)
    drop = _smoothstep(-0.3, -0.75, y) * front
    jaw[:, 1] = -0.22 * drop
    jaw[:, 2] = 0.05 * drop
    cheeks = np.exp(-(((np.abs(x) - 0.42) / 0.16) ** 2) - ((y + 0.3) / 0.18) ** 2) * front
    puff = 0.09 * cheeks[:, None] * n
    corners = np.exp(-(((np.abs(x) - 0.24) / 0.12) ** 2) - ((y + 0.52) / 0.1) ** 2) * front
    smile = np.zeros_like(p)
    smile[:, 0] = 0.05 * corners * np.sign(x)
    smile[:, 1] = 0.07 * corners
    smile[:, 2] = -0.03 * corners
    return np.stack([jaw, puff, smile])


@functools.lru_cache(maxsize=4)
def build_head(detail: tuple[int, int] = (48, 40)) -> Head:
    """The head at `detail` quads (around, up); cached, so the mesh and its rig texture always agree."""
    nu, nv = detail
    if nu < 8 or nv < 6 or nu * nv > 200_000:
        raise ValueError(f"head detail must be at least [8, 6] and at most 200000 quads, got {list(detail)}")
    uv, pos, tris = _grid(detail)
    mesh = MeshData.from_arrays(pos, tris, uvs=uv)
    n0 = mesh.normals.astype(np.float64)
    t0 = mesh.tangents[:, :3].astype(np.float64)
    deltas = _morph_offsets(pos, n0)
    dn, dt = [], []
    for dp in deltas:
        p_k = pos + dp
        n_k = vertex_normals(p_k, tris)
        n_k /= np.maximum(np.linalg.norm(n_k, axis=1, keepdims=True), 1e-20)
        t_k = compute_tangents(p_k, n_k, uv, tris)[:, :3].astype(np.float64)
        dn.append(n_k - n0)
        dt.append(t_k - t0)
    y, z = pos[:, 1], pos[:, 2]
    jaw_w = _smoothstep(-0.2, -0.5, y) * _smoothstep(-0.1, 0.35, z)
    return Head(mesh, (nu, nv), deltas, np.stack(dn), np.stack(dt), jaw_w)


def rig_rows(head: Head) -> int:
    """Rows of one block of the rig texture (RIG_WIDTH vertices per row)."""
    return -(-head.vertex_count // RIG_WIDTH)


def rig_texture(head: Head) -> F32:
    """The rig as one rgba32f image [h][w][4]: blocks of rig_rows() rows, one vertex per texel.

    Block 0: rest position, w = jaw weight; 1: rest normal; 2: rest tangent, w = handedness; then
    per morph target k (MORPHS order) blocks 3 + 3k .. 5 + 3k: position, normal, tangent deltas.
    Texels past the last vertex hold the frame (x, y, z) at the origin.
    """
    n, rows = head.vertex_count, rig_rows(head)
    blocks = 3 + 3 * len(MORPHS)
    out = np.zeros((blocks, rows * RIG_WIDTH, 4), np.float32)
    m = head.mesh
    out[1, n:, 2] = 1.0  # padding texels get a valid frame, so the deformed surface stays finite
    out[2, n:, 0] = out[2, n:, 3] = 1.0
    out[0, :n, :3], out[0, :n, 3] = m.positions, head.jaw_weight
    out[1, :n, :3] = m.normals
    out[2, :n] = m.tangents
    for k in range(len(MORPHS)):
        out[3 + 3 * k, :n, :3] = head.morph_pos[k]
        out[4 + 3 * k, :n, :3] = head.morph_nrm[k]
        out[5 + 3 * k, :n, :3] = head.morph_tan[k]
    return out.reshape(blocks * rows, RIG_WIDTH, 4)


def _rot(axis: int, degrees: float) -> F64:
    a = math.radians(degrees)
    c, s = math.cos(a), math.sin(a)
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    r = np.eye(4)
    r[i, i], r[i, j], r[j, i], r[j, j] = c, -s, s, c
    return r


def _translate(t: tuple[float, float, float] | F64) -> F64:
    m = np.eye(4)
    m[:3, 3] = t
    return m


def bone_matrices(pose: Pose) -> tuple[F64, F64]:
    """(neck, jaw) 4x4 skinning matrices: the neck turns about its pivot, the jaw is its child."""
    pivot, hinge = np.asarray(NECK_PIVOT), np.asarray(JAW_HINGE)
    yaw, pitch, roll = pose.neck
    rot = _rot(1, yaw) @ _rot(0, pitch) @ _rot(2, roll)
    neck = _translate(np.asarray(pose.offset) + pivot) @ rot @ _translate(-pivot)
    jaw = neck @ _translate(hinge) @ _rot(0, pose.jaw) @ _translate(-hinge)
    return neck, jaw


def _unit(v: F64) -> F64:
    out: F64 = v / np.maximum(np.linalg.norm(v, axis=-1, keepdims=True), 1e-20)
    return out


def deform(head: Head, pose: Pose) -> tuple[F64, F64, F64]:
    """Morphed then skinned (positions, unit normals, unit tangents orthogonal to them), float64."""
    w = np.asarray(pose.weights, np.float64)
    m = head.mesh
    p = m.positions.astype(np.float64) + np.tensordot(w, head.morph_pos, 1)
    n = _unit(m.normals.astype(np.float64) + np.tensordot(w, head.morph_nrm, 1))
    t = m.tangents[:, :3].astype(np.float64) + np.tensordot(w, head.morph_tan, 1)
    neck, jaw = bone_matrices(pose)
    s = head.jaw_weight[:, None]
    ph = np.hstack([p, np.ones((p.shape[0], 1))])
    p_out = (1 - s) * (ph @ neck.T)[:, :3] + s * (ph @ jaw.T)[:, :3]
    n_out = _unit((1 - s) * (n @ neck[:3, :3].T) + s * (n @ jaw[:3, :3].T))
    t_out = (1 - s) * (t @ neck[:3, :3].T) + s * (t @ jaw[:3, :3].T)
    t_out = _unit(t_out - n_out * np.sum(t_out * n_out, axis=1, keepdims=True))
    return p_out, n_out, t_out


def surface_frames(
    head: Head, normals: F64, tangents: F64, tri_vertices: NDArray[np.int64], bary: F64
) -> F64:
    """(K, 3, 3) frames [T, B, N] as columns at points given by triangle vertices and barycentrics.

    N = normalize(sum b_i n_i); T = the interpolated tangent made orthogonal to N; B = N x T times
    the handedness of the first vertex. effects/hair/common/rig.glsl builds the same frame on the GPU.
    """
    nrm = _unit(np.einsum("kj,kjc->kc", bary, normals[tri_vertices]))
    tan = np.einsum("kj,kjc->kc", bary, tangents[tri_vertices])
    tan = _unit(tan - nrm * np.sum(tan * nrm, axis=1, keepdims=True))
    hand = head.mesh.tangents[tri_vertices[:, 0], 3].astype(np.float64)[:, None]
    bit = np.cross(nrm, tan) * hand
    return np.stack([tan, bit, nrm], axis=-1)
