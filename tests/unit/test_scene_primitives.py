"""Primitives: outward CCW winding, closed surfaces, smooth normals, tangents along +u, composite layouts."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fxlab.scene import primitives as P
from fxlab.scene.mesh import MeshData, SceneError
from fxlab.scene.transforms import model_matrix, scaling

CLOSED = {
    "sphere": lambda: P.sphere(1.0, 50, 50),
    "sphere_coarse": lambda: P.sphere(0.7, 5, 3),
    "torus": lambda: P.torus(1.0, 0.3, (64, 24)),
    "capsule": lambda: P.capsule(0.4, 2.0, (24, 6)),
    "capsule_ball": lambda: P.capsule(0.5, 1.0, (16, 4)),
    "box": lambda: P.box((1.0, 2.0, 3.0)),
    "character": lambda: P.character(),
    "hand": lambda: P.hand(),
    "hand_bones": lambda: P.hand_bones(),
    "toolbox": lambda: P.toolbox(),
    "shelf": lambda: P.shelf(),
    "table": lambda: P.table(),
}


def signed_volume(m: MeshData) -> float:
    p = m.positions.astype(np.float64)
    i = m.indices.astype(np.int64)
    return float(np.einsum("ij,ij->i", p[i[:, 0]], np.cross(p[i[:, 1]], p[i[:, 2]])).sum() / 6.0)


def directed_edges_closed(m: MeshData) -> bool:
    """Weld positions; a closed, consistently wound surface uses each directed edge exactly once
    and its reverse exactly once."""
    key = np.round(m.positions.astype(np.float64) * 1e5).astype(np.int64)
    _, ids = np.unique(key, axis=0, return_inverse=True)
    tri = ids.reshape(-1)[m.indices.astype(np.int64)]
    edges = np.concatenate([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]])
    edges = edges[edges[:, 0] != edges[:, 1]]
    fwd = {tuple(e) for e in edges.tolist()}
    if len(fwd) != len(edges):
        return False  # a directed edge used twice: inconsistent winding or non-manifold
    return all((b, a) in fwd for a, b in fwd)


@pytest.mark.parametrize("name", sorted(CLOSED))
def test_closed_primitives_wind_outward(name: str) -> None:
    m = CLOSED[name]()
    assert signed_volume(m) > 0, "CCW-from-outside winding encloses a positive volume"
    # Vertex normals point to the same side as the geometric normals of the faces using them.
    fn = m.face_normals()
    for k in range(3):
        vn = m.normals[m.indices[:, k]].astype(np.float64)
        assert np.all(np.einsum("ij,ij->i", fn, vn) > 0.0)


@pytest.mark.parametrize("name", ["sphere", "sphere_coarse", "torus", "capsule", "capsule_ball", "box"])
def test_simple_primitives_are_closed_surfaces(name: str) -> None:
    assert directed_edges_closed(CLOSED[name]())


def test_sphere_winding_points_away_from_centre() -> None:
    m = P.sphere(1.0, 50, 50)
    p = m.positions.astype(np.float64)
    centroids = p[m.indices.astype(np.int64)].mean(axis=1)
    assert np.all(
        np.einsum("ij,ij->i", m.face_normals(), centroids) > 0.99 * np.linalg.norm(centroids, axis=1)
    )
    assert m.triangle_count == 2 * 50 * 49  # pole fans lose their degenerate halves


def test_torus_winding_points_away_from_the_tube_axis() -> None:
    m = P.torus(1.0, 0.3, (64, 24))
    c = m.positions.astype(np.float64)[m.indices.astype(np.int64)].mean(axis=1)
    ring = c.copy()
    ring[:, 1] = 0.0
    ring = ring / np.linalg.norm(ring, axis=1, keepdims=True)  # nearest point on the unit ring
    assert np.all(np.einsum("ij,ij->i", m.face_normals(), c - ring) > 0)


@pytest.mark.parametrize(
    ("mesh", "max_angle_deg"),
    [
        (P.sphere(1.0, 50, 50), 7.2),
        (P.torus(1.0, 0.3, (64, 24)), 15.0),
        (P.capsule(0.5, 2.0, (32, 8)), 11.25),
    ],
)
def test_normals_are_unit_and_agree_with_geometry(mesh: MeshData, max_angle_deg: float) -> None:
    assert np.allclose(np.linalg.norm(mesh.normals, axis=1), 1.0, atol=1e-6)
    fn = mesh.face_normals()
    cos_limit = math.cos(math.radians(max_angle_deg))
    for k in range(3):
        vn = mesh.normals[mesh.indices[:, k]].astype(np.float64)
        assert np.einsum("ij,ij->i", fn, vn).min() > cos_limit


def test_sphere_normals_are_radial_and_positions_on_the_sphere() -> None:
    m = P.sphere(2.5, 20, 10)
    p = m.positions.astype(np.float64)
    assert np.allclose(np.linalg.norm(p, axis=1), 2.5, atol=1e-6)
    assert np.allclose(m.normals, p / 2.5, atol=1e-6)


def _uv_directions(m: MeshData) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    p = m.positions.astype(np.float64)
    uv = m.uvs.astype(np.float64)
    i = m.indices.astype(np.int64)
    e1, e2 = p[i[:, 1]] - p[i[:, 0]], p[i[:, 2]] - p[i[:, 0]]
    d1, d2 = uv[i[:, 1]] - uv[i[:, 0]], uv[i[:, 2]] - uv[i[:, 0]]
    det = d1[:, 0] * d2[:, 1] - d2[:, 0] * d1[:, 1]
    ok = np.abs(det) > 1e-12
    r = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
    sdir = (e1 * d2[:, 1:2] - e2 * d1[:, 1:2]) * r[:, None]
    tdir = (e2 * d1[:, 0:1] - e1 * d2[:, 0:1]) * r[:, None]
    return sdir, tdir, ok


@pytest.mark.parametrize(
    "mesh",
    [P.sphere(1.0, 50, 50), P.torus(), P.capsule(), P.box((1, 2, 3)), P.plane((2, 3), (4, 5))],
    ids=["sphere", "torus", "capsule", "box", "plane"],
)
def test_tangents_orthonormal_and_along_u(mesh: MeshData) -> None:
    t = mesh.tangents[:, :3].astype(np.float64)
    n = mesh.normals.astype(np.float64)
    assert np.allclose(np.linalg.norm(t, axis=1), 1.0, atol=1e-5)
    assert np.abs(np.einsum("ij,ij->i", t, n)).max() < 1e-5
    assert set(np.unique(mesh.tangents[:, 3]).tolist()) == {1.0}, "parametric uvs are unmirrored from outside"
    sdir, tdir, ok = _uv_directions(mesh)
    for k in range(3):
        v = mesh.indices[ok, k]
        s_unit = sdir[ok] / np.linalg.norm(sdir[ok], axis=1, keepdims=True)
        assert np.einsum("ij,ij->i", t[v], s_unit).min() > 0.9
        bitangent = np.cross(n[v], t[v]) * mesh.tangents[v, 3:4]
        assert np.einsum("ij,ij->i", bitangent, tdir[ok]).min() > 0


def test_sphere_tangent_is_the_analytic_du_direction() -> None:
    m = P.sphere(1.0, 50, 50)
    phi = 2 * np.pi * m.uvs[:, 0].astype(np.float64)
    expected = np.stack([-np.sin(phi), np.zeros_like(phi), -np.cos(phi)], axis=1)
    body = np.abs(m.positions[:, 1]) < 0.99
    assert np.einsum("ij,ij->i", m.tangents[body, :3], expected[body]).min() > 0.995


def _ray_tris_z(m: MeshData, xy: np.ndarray) -> np.ndarray:
    """All-layers signed thickness along -Z rays (method B: +depth on back faces, -depth on front)."""
    p = m.positions.astype(np.float64)
    tri = p[m.indices.astype(np.int64)]
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    nz = m.face_normals()[:, 2]
    out = np.zeros(len(xy))
    for k, (x, y) in enumerate(xy):
        # 2D barycentrics of (x, y) in the xy projection of each triangle.
        v0, v1 = b[:, :2] - a[:, :2], c[:, :2] - a[:, :2]
        w = np.array([x, y]) - a[:, :2]
        den = v0[:, 0] * v1[:, 1] - v1[:, 0] * v0[:, 1]
        with np.errstate(divide="ignore", invalid="ignore"):
            s = (w[:, 0] * v1[:, 1] - v1[:, 0] * w[:, 1]) / den
            t = (v0[:, 0] * w[:, 1] - w[:, 0] * v0[:, 1]) / den
        hit = (np.abs(den) > 1e-15) & (s >= 0) & (t >= 0) & (s + t <= 1)
        z = a[hit, 2] + s[hit] * (b[hit, 2] - a[hit, 2]) + t[hit] * (c[hit, 2] - a[hit, 2])
        depth = 10.0 - z  # camera at z = 10 looking down -Z
        out[k] = np.sum(np.where(nz[hit] < 0, depth, -depth))
    return out


def test_sphere_chord_matches_analytic_thickness() -> None:
    """TECHNIQUES §1 oracle 1 on the CPU: the 50x50 sphere's signed chord is +2 sqrt(1 - r^2)."""
    m = P.sphere(1.0, 50, 50)
    rng = np.random.default_rng(1)
    r = np.sqrt(rng.uniform(0, 0.9**2, 120))
    ang = rng.uniform(0, 2 * np.pi, 120)
    xy = np.stack([r * np.cos(ang), r * np.sin(ang)], 1)
    got = _ray_tris_z(m, xy)
    expected = 2 * np.sqrt(1 - r**2)
    assert np.abs(got - expected).max() < 0.012  # inscribed polyhedron: chords a little short
    assert np.all(got > 0), "a negative chord means the winding is inverted"
    assert np.all(_ray_tris_z(m, np.array([[1.01, 0.0], [0.0, -1.2]])) == 0)


def test_box_faces_and_uvs() -> None:
    m = P.box((2.0, 4.0, 6.0))
    lo, hi = m.bounds()
    assert np.allclose(lo, [-1, -2, -3]) and np.allclose(hi, [1, 2, 3])
    assert m.vertex_count == 24 and m.triangle_count == 12
    assert np.allclose(m.face_normals(), m.normals[m.indices[:, 0]], atol=1e-6)
    assert set(map(tuple, m.uvs.tolist())) == {(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)}


def test_inward_box_and_room_face_the_centre() -> None:
    m = P.box(2.0, inward=True)
    c = m.positions.astype(np.float64)[m.indices.astype(np.int64)].mean(axis=1)
    assert np.all(np.einsum("ij,ij->i", m.face_normals(), c) < 0)
    assert signed_volume(m) < 0
    assert np.all(m.tangents[:, 3] == 1.0), "uvs unmirrored seen from inside"
    room = P.room((5.0, 3.0, 4.0))
    lo, hi = room.bounds()
    assert np.allclose(lo, [-2.5, 0, -2]) and np.allclose(hi, [2.5, 3, 2])
    inside = np.array([0.0, 1.5, 0.0])
    cr = room.positions.astype(np.float64)[room.indices.astype(np.int64)].mean(axis=1)
    assert np.all(np.einsum("ij,ij->i", room.face_normals(), inside - cr) > 0)


def test_plane_faces_up_with_u_along_x() -> None:
    m = P.plane((2.0, 3.0), (4, 6))
    assert m.vertex_count == 5 * 7 and m.triangle_count == 2 * 24
    assert np.allclose(m.face_normals(), [0, 1, 0])
    assert np.allclose(m.tangents, [1, 0, 0, 1], atol=1e-6)
    lo, hi = m.bounds()
    assert np.allclose(lo, [-1, 0, -1.5]) and np.allclose(hi, [1, 0, 1.5])
    corner = np.argmin(m.uvs[:, 0] + m.uvs[:, 1])
    assert np.allclose(m.positions[corner], [-1, 0, 1.5])  # uv (0, 0) at -X, +Z: v runs towards -Z


def test_capsule_extent_and_profile() -> None:
    m = P.capsule(0.3, 2.0, (24, 6), cylinder_rings=3)
    lo, hi = m.bounds()
    assert np.allclose(lo, [-0.3, -1.0, -0.3], atol=1e-6) and np.allclose(hi, [0.3, 1.0, 0.3], atol=1e-6)
    p = m.positions.astype(np.float64)
    core = np.clip(p[:, 1], -0.7, 0.7)
    dist = np.linalg.norm(p - np.stack([np.zeros_like(core), core, np.zeros_like(core)], 1), axis=1)
    assert np.allclose(dist, 0.3, atol=1e-6)
    with pytest.raises(SceneError, match="less than 2"):
        P.capsule(1.0, 1.0)


def test_character_stands_on_the_floor_at_its_height() -> None:
    m = P.character(height=1.8)
    lo, hi = m.bounds()
    assert abs(lo[1]) < 1e-6 and abs(hi[1] - 1.8) < 1e-4
    assert 0.4 < hi[0] - lo[0] < 1.2 and hi[2] - lo[2] < 0.5
    tall = P.character(height=2.0)
    assert abs(tall.bounds()[1][1] - 2.0) < 1e-4


def test_hand_layout_and_bones_inside_flesh() -> None:
    flesh, bones = P.hand_parts(2.0)
    m = P.hand(2.0)
    lo, hi = m.bounds()
    assert abs(hi[1] - 1.0) < 1e-3 and abs(lo[1] + 1.0) < 1e-3  # centred, length 2 along +Y
    assert hi[2] - lo[2] < 0.6  # flat: palm facing +Z
    b = P.hand_bones(2.0)
    assert b.vertex_count > 0
    bl, bh = b.bounds()
    assert np.all(bl > lo) and np.all(bh < hi)
    # Every tessellated bone vertex lies strictly inside the analytic flesh, with a margin that
    # covers the flesh's own tessellation (inscribed polygons lose r * (1 - cos(pi / 24))).
    assert P.parts_contain(flesh, b.positions.astype(np.float64), margin=0.01).all()
    assert len([p for p in bones if isinstance(p, P.Capsule)]) == 5 * 3 + 4 + 2


def test_left_hand_mirrors_and_stays_outward() -> None:
    right, left = P.hand(side="right"), P.hand(side="left")
    assert np.allclose(right.bounds()[1][0], -left.bounds()[0][0], atol=1e-5)
    assert signed_volume(left) > 0
    curled = P.hand(curl=40.0)
    assert curled.bounds()[1][2] > right.bounds()[1][2] + 0.1  # fingertips bend towards the palm side


def test_furniture_stands_on_the_floor() -> None:
    for m in (P.toolbox(), P.shelf(), P.table(), P.room(furniture=True)):
        assert abs(m.bounds()[0][1]) < 1e-6


def test_transformed_primitive_keeps_unit_normals_under_nonuniform_scale() -> None:
    m = P.sphere(1.0, 24, 12).transformed(scaling((2.0, 1.0, 0.5)))
    p = m.positions.astype(np.float64)
    analytic = p / np.array([4.0, 1.0, 0.25])
    analytic /= np.linalg.norm(analytic, axis=1, keepdims=True)
    assert np.allclose(m.normals, analytic, atol=1e-5)
    assert signed_volume(m) > 0


def test_mirroring_transform_keeps_outward_winding_and_flips_handedness() -> None:
    m = P.box(1.0).transformed(model_matrix(scale=(-1.0, 1.0, 1.0)))
    assert signed_volume(m) > 0
    assert np.all(m.tangents[:, 3] == -1.0)
    c = m.positions.astype(np.float64)[m.indices.astype(np.int64)].mean(axis=1)
    assert np.all(np.einsum("ij,ij->i", m.face_normals(), c) > 0)


# --- generate() ---------------------------------------------------------------------------


def test_generate_every_name() -> None:
    for name in P.GENERATORS:
        m = P.generate(name, {})
        assert m.vertex_count > 0 and m.triangle_count > 0
        assert np.isfinite(m.interleaved()).all()


def test_generate_passes_arguments() -> None:
    m = P.generate("sphere", {"segments": [10, 6], "radius": 2.0})
    assert m.vertex_count == 11 * 7
    assert np.allclose(np.linalg.norm(m.positions, axis=1), 2.0, atol=1e-6)
    assert P.generate("sphere", {"slices": 8, "stacks": 4}).vertex_count == 9 * 5
    assert P.generate("box", {"size": 2}).bounds()[1].tolist() == [1.0, 1.0, 1.0]
    # A whole mesh entry may be passed: placement keys are the caller's.
    P.generate("torus", {"generator": "torus", "major": 1, "minor": 0.3, "translate": [0, 1, 0], "scale": 2})


def test_generate_errors_name_the_fix() -> None:
    with pytest.raises(SceneError, match=r"unknown mesh generator 'spehre' \(did you mean 'sphere'\?\)"):
        P.generate("spehre", {})
    with pytest.raises(SceneError, match=r"mesh generator 'sphere'.*'radus' \(did you mean 'radius'\?\)"):
        P.generate("sphere", {"radus": 1.0})
    with pytest.raises(SceneError, match="'radius' must be > 0"):
        P.generate("sphere", {"radius": -1})
    with pytest.raises(SceneError, match="'segments' must have 2 numbers"):
        P.generate("torus", {"segments": [1, 2, 3]})
    with pytest.raises(SceneError, match="'segments' must be >= 3"):
        P.generate("sphere", {"segments": [2, 2]})
    with pytest.raises(SceneError, match="must be a number"):
        P.generate("capsule", {"radius": "big"})
    with pytest.raises(SceneError, match="must be true or false"):
        P.generate("room", {"furniture": 1})
    with pytest.raises(
        SceneError, match=r"'side' must be one of right, left, got 'lfet' \(did you mean 'left'\?\)"
    ):
        P.generate("hand", {"side": "lfet"})
    with pytest.raises(SceneError, match="minor < major"):
        P.generate("torus", {"major": 0.2, "minor": 0.3})
