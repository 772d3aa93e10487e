"""Guide hairs in the surface space of their roots, interpolated hairs per scalp cell, packed for the GPU.

Guides come from a hairstyle file (fxlab.scene.hair_style): each strand's Bezier chain is
tessellated, its root moved onto the rest head, and every point stored as an offset in the
root's rest frame, o_i = TBN_rest^T (p_i - root) (TECHNIQUES §8). The GPU (effects/hair/strands.frag)
rebuilds the frame from the morphed and skinned surface each frame: p_i = root + TBN_now o_i.

Interpolated hairs fill a region of the scalp, cut into cells of whole mesh quads. Each cell
holds the same number of slots at fixed, well-spread positions (an R2 sequence), each following
its nearest guide. The scalp textures decide on the GPU, per frame, which slots show: a cell
shows round(density * densityScale * area) of its slots (area: the cell's rest surface area,
exact because cells are whole quads), and a hair whose cut texel is below 0.5 is computed but
hidden. So painting the maps never re-packs anything.

Packed rows (one strand per row of an rgba32f texture, 4 + P texels wide, P = segments + 1):

    texel 0: root triangle vertex ids (3, exact in float32), kind (0 guide, 1 interpolated, -1 unused)
    texel 1: barycentrics (3), row of the strand's guide
    texel 2: root uv (2), slot index in its cell (-1 for a guide), cell rest area
    texel 3: cell centre uv (2), cell index (-1 for a guide), 0
    texel 4 + i: offset o_i (xyz) in the root frame; interpolated hairs carry their guide's offsets
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from fxlab.scene.hair_style import tessellate
from fxlab.scene.head import Head, surface_frames

F64 = NDArray[np.float64]
I64 = NDArray[np.int64]
F32 = NDArray[np.float32]
HEADER_TEXELS = 4
MAX_STRANDS = 16384  # one row per strand, within the largest texture side


@dataclass(frozen=True)
class Roots:
    """Points on the rest head as triangle vertex ids (K, 3) and barycentrics (K, 3)."""

    vertices: I64
    bary: F64

    def positions(self, vertex_positions: F64) -> F64:
        out: F64 = np.einsum("kj,kjc->kc", self.bary, vertex_positions[self.vertices])
        return out


@dataclass(frozen=True)
class Cells:
    """Scalp cells: each a block of whole mesh quads."""

    centres: F64  # (C, 2) uv
    origins: F64  # (C, 2) uv of the lower-left corner
    size: tuple[float, float]  # uv extent of one cell
    areas: F64  # (C,) rest surface area


@dataclass(frozen=True)
class HairSet:
    """Everything the strands pass needs, before packing."""

    guide_points: F64  # (G, P, 3) tessellated guides in head space (rest)
    guide_roots: Roots
    offsets: F64  # (G, P, 3) o_i in each guide's rest root frame
    hair_roots: Roots  # interpolated hairs
    hair_uv: F64  # (H, 2)
    hair_guide: I64  # (H,) guide index of each interpolated hair
    hair_cell: I64  # (H,)
    hair_slot: I64  # (H,)
    cells: Cells

    @property
    def points(self) -> int:
        return int(self.offsets.shape[1])


def _rest(head: Head) -> tuple[F64, F64, F64]:
    m = head.mesh
    return m.positions.astype(np.float64), m.normals.astype(np.float64), m.tangents[:, :3].astype(np.float64)


def project_to_surface(head: Head, points: F64) -> Roots:
    """The closest point of the rest mesh near each point: searched in the triangles around its nearest vertex.

    Style roots sit on or just off the scalp, so the nearest vertex's triangle fan holds the
    closest point; barycentrics are clamped to the triangle.
    """
    pos, _, _ = _rest(head)
    tris = head.mesh.indices.astype(np.int64)
    nearest = np.argmin(((points[:, None, :] - pos[None, :, :]) ** 2).sum(-1), axis=1)
    verts = np.zeros((len(points), 3), np.int64)
    bary = np.zeros((len(points), 3))
    for k, (p, v) in enumerate(zip(points, nearest, strict=True)):
        best = (np.inf, 0, np.zeros(3))
        for t in np.nonzero((tris == v).any(axis=1))[0]:
            a, b, c = pos[tris[t]]
            e0, e1, d = b - a, c - a, p - a
            gram = np.array([[e0 @ e0, e0 @ e1], [e0 @ e1, e1 @ e1]])
            if abs(np.linalg.det(gram)) < 1e-18:
                continue  # a degenerate triangle at the crown
            s, r = np.linalg.solve(gram, [d @ e0, d @ e1])
            w = np.clip(np.array([1 - s - r, s, r]), 0.0, None)
            w /= w.sum()
            dist = float(np.linalg.norm(w @ pos[tris[t]] - p))
            if dist < best[0]:
                best = (dist, int(t), w)
        verts[k], bary[k] = tris[best[1]], best[2]
    return Roots(verts, bary)


def uv_roots(head: Head, uv: F64) -> Roots:
    """The mesh triangle and barycentrics at each uv (the head is a regular grid, see fxlab.scene.head)."""
    nu, nv = head.detail
    x, y = uv[:, 0] * nu, uv[:, 1] * nv
    i = np.clip(np.floor(x).astype(np.int64), 0, nu - 1)
    j = np.clip(np.floor(y).astype(np.int64), 0, nv - 1)
    fu, fv = x - i, y - j
    a = j * (nu + 1) + i
    b, c, d = a + 1, a + nu + 2, a + nu + 1
    lower = fu >= fv  # triangle (a, b, c), else (a, c, d): the order build_head uses
    verts = np.where(lower[:, None], np.stack([a, b, c], 1), np.stack([a, c, d], 1))
    bary = np.where(
        lower[:, None], np.stack([1 - fu, fu - fv, fv], 1), np.stack([1 - fv, fu, fv - fu], 1)
    )
    return Roots(verts, bary)


def scalp_cells(head: Head, region: tuple[float, float, float, float], cell: int) -> Cells:
    """Cells of `cell` x `cell` quads covering `region` (u0, u1, v0, v1), snapped to whole cells."""
    nu, nv = head.detail
    u0, u1, v0, v1 = region
    i0, j0 = round(u0 * nu), round(v0 * nv)
    ci, cj = max(1, round((u1 - u0) * nu / cell)), max(1, round((v1 - v0) * nv / cell))
    if i0 < 0 or j0 < 0 or i0 + ci * cell > nu or j0 + cj * cell > nv:
        raise ValueError(f"hair region {list(region)} with cells of {cell} quads leaves the head's uv square")
    pos, _, _ = _rest(head)
    tris = head.mesh.indices.astype(np.int64)
    a, b, c = pos[tris[:, 0]], pos[tris[:, 1]], pos[tris[:, 2]]
    tri_area = 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)
    quad_area = (tri_area[0::2] + tri_area[1::2]).reshape(nv, nu)
    origins, areas = [], []
    for j in range(cj):
        for i in range(ci):
            qi, qj = i0 + i * cell, j0 + j * cell
            origins.append((qi / nu, qj / nv))
            areas.append(quad_area[qj : qj + cell, qi : qi + cell].sum())
    size = (cell / nu, cell / nv)
    o = np.asarray(origins, np.float64)
    return Cells(o + 0.5 * np.asarray(size), o, size, np.asarray(areas))


def r2_sequence(n: int) -> F64:
    """The first n points of the R2 low-discrepancy sequence in [0, 1)^2: every prefix is well spread."""
    g = 1.32471795724474602596  # plastic number
    a = np.array([1.0 / g, 1.0 / (g * g)])
    out: F64 = (0.5 + np.arange(1, n + 1)[:, None] * a) % 1.0
    return out


def build_hair_set(
    head: Head,
    strands: list[F64],
    *,
    segments: int,
    total: int,
    region: tuple[float, float, float, float],
    cell: int,
) -> HairSet:
    """Tessellate the guides, store them in surface space, and lay out `total` - guides interpolated slots."""
    if not 1 <= segments <= 64:
        raise ValueError(f"segments must be within 1..64, got {segments}")
    if total > MAX_STRANDS:
        raise ValueError(f"at most {MAX_STRANDS} strands, got {total}")
    pos, nrm, tan = _rest(head)
    pts = np.stack([tessellate(c, segments) for c in strands])
    g = len(strands)
    groots = project_to_surface(head, pts[:, 0])
    frames = surface_frames(head, nrm, tan, groots.vertices, groots.bary)
    root_pos = groots.positions(pos)
    offsets = np.einsum("gcr,gpc->gpr", frames, pts - root_pos[:, None, :])  # F^T (p - root)
    cells = scalp_cells(head, region, cell)
    per_cell = (total - g) // len(cells.areas)
    if per_cell < 1:
        raise ValueError(f"{total} strands leave no slots for {len(cells.areas)} cells after {g} guides")
    slot_uv = r2_sequence(per_cell)
    cell_idx = np.repeat(np.arange(len(cells.areas)), per_cell)
    slot = np.tile(np.arange(per_cell), len(cells.areas))
    uv = cells.origins[cell_idx] + slot_uv[slot] * np.asarray(cells.size)
    hroots = uv_roots(head, uv)
    hpos = hroots.positions(pos)
    guide = np.argmin(((hpos[:, None, :] - root_pos[None, :, :]) ** 2).sum(-1), axis=1)
    return HairSet(pts, groots, offsets, hroots, uv, guide, cell_idx, slot, cells)


def pack_hair(head: Head, hs: HairSet, total: int) -> F32:
    """The strands texture [total][4 + P][4] described in the module docstring."""
    p = hs.points
    g, h = len(hs.offsets), len(hs.hair_guide)
    out = np.zeros((total, HEADER_TEXELS + p, 4), np.float32)
    out[:, 0, 3] = -1.0
    uvs = head.mesh.uvs.astype(np.float64)
    groot_uv = hs.guide_roots.positions(uvs)
    out[:g, 0, :3] = hs.guide_roots.vertices
    out[:g, 0, 3] = 0.0
    out[:g, 1, :3] = hs.guide_roots.bary
    out[:g, 1, 3] = np.arange(g)
    out[:g, 2, :2] = groot_uv
    out[:g, 2, 2] = -1.0
    out[:g, 3, :2] = groot_uv
    out[:g, 3, 2] = -1.0
    out[:g, HEADER_TEXELS:, :3] = hs.offsets
    rows = slice(g, g + h)
    out[rows, 0, :3] = hs.hair_roots.vertices
    out[rows, 0, 3] = 1.0
    out[rows, 1, :3] = hs.hair_roots.bary
    out[rows, 1, 3] = hs.hair_guide
    out[rows, 2, :2] = hs.hair_uv
    out[rows, 2, 2] = hs.hair_slot
    out[rows, 2, 3] = hs.cells.areas[hs.hair_cell]
    out[rows, 3, :2] = hs.cells.centres[hs.hair_cell]
    out[rows, 3, 2] = hs.hair_cell
    out[rows, HEADER_TEXELS:, :3] = hs.offsets[hs.hair_guide]
    return out


def ribbon_mesh_arrays(strands: int, segments: int) -> tuple[F32, NDArray[np.uint32]]:
    """Vertices (strand, point, side) and triangles of `strands` ribbons of `segments` quads each.

    The ribbon vertex shader places every vertex from the strands pass; the attribute only says
    which strand, point and side it is (a_position), so the mesh never changes when the hair does.
    """
    p = segments + 1
    s, i, side = np.meshgrid(np.arange(strands), np.arange(p), np.arange(2), indexing="ij")
    verts = np.stack([s, i, side], -1).reshape(-1, 3).astype(np.float32)
    base = (np.arange(strands)[:, None] * p + np.arange(segments)[None, :]).ravel() * 2
    a, b, c, d = base, base + 1, base + 3, base + 2  # (i, left) (i, right) (i+1, right) (i+1, left)
    tris = np.stack([np.stack([a, b, c], 1), np.stack([a, c, d], 1)], 1).reshape(-1, 3)
    return verts, tris.astype(np.uint32)
