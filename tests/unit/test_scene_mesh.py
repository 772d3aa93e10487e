"""MeshData layout, transforms, merging; tangent frames; transform helpers."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fxlab.scene import primitives as P
from fxlab.scene.mesh import ATTRIBUTES, FLOATS_PER_VERTEX, ArgReader, MeshData, SceneError, merge_meshes
from fxlab.scene.tangents import compute_tangents, vertex_normals
from fxlab.scene.transforms import (
    model_matrix,
    normal_matrix,
    rotation_axis_angle,
    rotation_between,
    rotation_euler_xyz,
    rotation_x,
    rotation_y,
    rotation_z,
    transform_directions,
    transform_points,
)


def quad(uvs: list[list[float]] | None = None) -> MeshData:
    pos = [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]]
    return MeshData.from_arrays(
        pos, [[0, 1, 2], [0, 2, 3]], uvs=uvs if uvs is not None else [[0, 0], [1, 0], [1, 1], [0, 1]]
    )


def test_interleaved_layout() -> None:
    m = quad()
    data = m.interleaved()
    assert data.dtype == np.float32 and data.shape == (4, FLOATS_PER_VERTEX)
    assert sum(n for _, n in ATTRIBUTES) == FLOATS_PER_VERTEX
    assert np.array_equal(data[:, 0:3], m.positions)
    assert np.array_equal(data[:, 3:6], m.normals)
    assert np.array_equal(data[:, 6:8], m.uvs)
    assert np.array_equal(data[:, 8:12], m.tangents)
    assert m.indices.dtype == np.uint32


def test_construction_checks() -> None:
    with pytest.raises(SceneError, match="out of range"):
        MeshData(np.zeros((3, 3)), np.zeros((3, 3)), np.zeros((3, 2)), np.zeros((3, 4)), [[0, 1, 3]])
    with pytest.raises(SceneError, match="3 positions but 2 uvs"):
        MeshData(np.zeros((3, 3)), np.zeros((3, 3)), np.zeros((2, 2)), np.zeros((3, 4)), [[0, 1, 2]])
    with pytest.raises(SceneError, match="non-negative"):
        MeshData(np.zeros((3, 3)), np.zeros((3, 3)), np.zeros((3, 2)), np.zeros((3, 4)), [[0, 1, -1]])


def test_merged_offsets_indices_and_bounds() -> None:
    a = P.box(1.0)
    b = P.box(1.0).transformed(model_matrix(translate=(3, 0, 0)))
    m = a.merged([b])
    assert m.vertex_count == 48 and m.triangle_count == 24
    assert np.array_equal(m.indices[12:], b.indices + 24)
    lo, hi = m.bounds()
    assert np.allclose(lo, [-0.5, -0.5, -0.5]) and np.allclose(hi, [3.5, 0.5, 0.5])
    assert merge_meshes([]).vertex_count == 0
    assert np.array_equal(MeshData.empty().bounds()[0], np.zeros(3))


def test_transformed_moves_positions_normals_tangents() -> None:
    m = P.box(1.0)
    mat = model_matrix(translate=(1, 2, 3), rotate_euler_deg_xyz=(0, 90, 0), scale=2.0)
    t = m.transformed(mat)
    assert np.allclose(t.positions, transform_points(mat, m.positions), atol=1e-6)
    assert np.allclose(t.normals, transform_directions(mat, m.normals) / 2.0, atol=1e-6)
    assert np.allclose(t.tangents[:, :3], transform_directions(mat, m.tangents[:, :3]) / 2.0, atol=1e-6)
    assert np.abs(np.einsum("ij,ij->i", t.normals, t.tangents[:, :3])).max() < 1e-6


def test_flipped_turns_the_mesh_inside_out() -> None:
    m = P.sphere(1.0, 12, 6)
    f = m.flipped()
    assert np.allclose(f.normals, -m.normals)
    assert np.allclose(f.face_normals(), -m.face_normals(), atol=1e-6)
    # Same tangent and bitangent directions: w flips with the normal.
    b0 = np.cross(m.normals, m.tangents[:, :3]) * m.tangents[:, 3:]
    b1 = np.cross(f.normals, f.tangents[:, :3]) * f.tangents[:, 3:]
    assert np.allclose(b0, b1, atol=1e-6)


# --- tangents -----------------------------------------------------------------------------


def test_quad_tangent_frame() -> None:
    m = quad()
    assert np.allclose(m.normals, [0, 0, 1])
    assert np.allclose(m.tangents, [1, 0, 0, 1])


def test_mirrored_uvs_give_negative_handedness() -> None:
    m = quad([[1, 0], [0, 0], [0, 1], [1, 1]])  # u runs along -X
    assert np.allclose(m.tangents, [-1, 0, 0, -1])
    bitangent = np.cross(m.normals, m.tangents[:, :3]) * m.tangents[:, 3:]
    assert np.allclose(bitangent, [0, 1, 0])  # +v is still +Y


def test_rotated_uvs_follow_u() -> None:
    m = quad([[0, 0], [0, 1], [-1, 1], [-1, 0]])  # +X is +v, +Y is -u
    assert np.allclose(m.tangents[:, :3], [0, -1, 0], atol=1e-6)
    assert np.all(m.tangents[:, 3] == 1.0)


def test_degenerate_uvs_fall_back_to_a_perpendicular_frame() -> None:
    for n in ([0, 0, 1], [1, 0, 0], [0.6, 0.8, 0]):
        pos = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], dtype=np.float64)
        normals = np.tile(n, (3, 1))
        tan = compute_tangents(pos, normals, np.zeros((3, 2)), [[0, 1, 2]])
        assert np.isfinite(tan).all()
        assert np.allclose(np.linalg.norm(tan[:, :3], axis=1), 1.0, atol=1e-6)
        assert np.abs(tan[:, :3] @ np.asarray(n, dtype=np.float64)).max() < 1e-6
        assert set(tan[:, 3].tolist()) <= {1.0, -1.0}
    # uvs collinear (a line in uv space) are degenerate too.
    pos = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], dtype=np.float64)
    tan = compute_tangents(pos, np.tile([0, 0, 1.0], (3, 1)), [[0, 0], [1, 1], [2, 2]], [[0, 1, 2]])
    assert np.allclose(tan[:, :3], [1, 0, 0])


def test_vertex_normals_are_area_weighted() -> None:
    pos = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]
    n = vertex_normals(pos, [[0, 1, 2], [0, 2, 3]])  # +Z and +X faces of equal area sharing 0 and 2
    assert np.allclose(n[1], [0, 0, 1]) and np.allclose(n[3], [1, 0, 0])
    assert np.allclose(n[0], np.array([1, 0, 1]) / math.sqrt(2))


# --- transforms ---------------------------------------------------------------------------


def test_rotations_are_right_handed() -> None:
    assert np.allclose(rotation_x(90)[:3, :3] @ [0, 1, 0], [0, 0, 1])
    assert np.allclose(rotation_y(90)[:3, :3] @ [0, 0, 1], [1, 0, 0])
    assert np.allclose(rotation_z(90)[:3, :3] @ [1, 0, 0], [0, 1, 0])
    assert np.allclose(rotation_axis_angle([0, 0, 2], 90), rotation_z(90))


def test_euler_xyz_applies_x_first() -> None:
    r = rotation_euler_xyz([90, 90, 0])
    # X first: +Y -> +Z; then Y: +Z -> +X.
    assert np.allclose(r[:3, :3] @ [0, 1, 0], [1, 0, 0])
    assert np.allclose(r, rotation_z(0) @ rotation_y(90) @ rotation_x(90))


def test_model_matrix_scales_then_rotates_then_translates() -> None:
    m = model_matrix(translate=(1, 0, 0), rotate_euler_deg_xyz=(0, 0, 90), scale=(2, 1, 1))
    assert np.allclose(transform_points(m, [1, 0, 0]), [1, 2, 0])
    assert np.allclose(model_matrix(), np.eye(4))


def test_normal_matrix_keeps_normals_perpendicular() -> None:
    m = model_matrix(rotate_euler_deg_xyz=(10, 20, 30), scale=(3, 1, 0.5))
    rng = np.random.default_rng(0)
    t = rng.normal(size=(50, 3))
    n = np.cross(t, rng.normal(size=(50, 3)))
    assert np.abs(np.einsum("ij,ij->i", t, n)).max() < 1e-9
    t2 = transform_directions(m, t)
    n2 = n @ normal_matrix(m).T
    assert np.abs(np.einsum("ij,ij->i", t2, n2)).max() < 1e-9


def test_rotation_between() -> None:
    for a, b in (
        ([0, 1, 0], [1, 0, 0]),
        ([0, 1, 0], [0, -1, 0]),
        ([1, 2, 3], [1, 2, 3]),
        ([1, 0, 0], [-1, 0, 0]),
    ):
        r = rotation_between(a, b)[:3, :3]
        an = np.asarray(a, float) / np.linalg.norm(a)
        bn = np.asarray(b, float) / np.linalg.norm(b)
        assert np.allclose(r @ an, bn)
        assert np.allclose(r @ r.T, np.eye(3)) and math.isclose(np.linalg.det(r), 1.0)


# --- argument reader ------------------------------------------------------------------------


def test_arg_reader_reports_unknown_keys_with_closest() -> None:
    r = ArgReader("thing 'x'", {"widht": 3, "height": 2})
    r.integer("width", 1)
    r.integer("height", 1)
    with pytest.raises(SceneError, match=r"thing 'x': unknown argument 'widht' \(did you mean 'width'\?\)"):
        r.finish()


def test_arg_reader_types() -> None:
    r = ArgReader("g", {"a": 2, "b": [1, 2], "c": 1.5, "d": True, "e": 3})
    assert r.number("a", 0.0) == 2.0
    assert r.vec("b", (0, 0), 2) == (1.0, 2.0)
    with pytest.raises(SceneError, match="must be an integer"):
        r.integer("c", 0)
    with pytest.raises(SceneError, match="must be a number"):
        r.number("d", 0.0)
    assert r.vec("e", (0, 0, 0), 3, scalar=True) == (3.0, 3.0, 3.0)
    assert r.number("missing", 4.5) == 4.5
    with pytest.raises(SceneError, match="args must be a mapping"):
        ArgReader("g", [1, 2])  # type: ignore[arg-type]
