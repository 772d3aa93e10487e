"""Mesh files through trimesh: OBJ text, glTF and GLB round trips, scene transforms, clear errors."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import trimesh

from fxlab.scene import primitives as P
from fxlab.scene.loaders import load_mesh
from fxlab.scene.mesh import MeshData, SceneError

OBJ_QUAD = """\
# a unit quad facing +Z with uvs and normals
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
vt 0 0
vt 1 0
vt 1 1
vt 0 1
vn 0 0 1
f 1/1/1 2/2/1 3/3/1
f 1/1/1 3/3/1 4/4/1
"""


def _trimesh_of(m: MeshData) -> trimesh.Trimesh:
    return trimesh.Trimesh(
        vertices=m.positions,
        faces=m.indices,
        vertex_normals=m.normals,
        visual=trimesh.visual.TextureVisuals(uv=m.uvs),
        process=False,
    )


def test_obj_with_uvs_and_normals(tmp_path: Path) -> None:
    path = tmp_path / "quad.obj"
    path.write_text(OBJ_QUAD)
    m = load_mesh(path)
    assert m.vertex_count == 4 and m.triangle_count == 2
    assert np.allclose(m.normals, [0, 0, 1])
    assert np.allclose(m.tangents, [1, 0, 0, 1])
    assert np.allclose(m.face_normals(), [0, 0, 1])  # file winding kept
    by_pos = {tuple(p): tuple(uv) for p, uv in zip(m.positions.tolist(), m.uvs.tolist(), strict=True)}
    assert by_pos[(1.0, 1.0, 0.0)] == (1.0, 1.0)


def test_obj_without_normals_or_uvs(tmp_path: Path) -> None:
    path = tmp_path / "tri.obj"
    path.write_text("v 0 0 0\nv 0 0 -1\nv 0 1 0\nf 1 2 3\n")
    m = load_mesh(path)
    assert np.allclose(m.normals, [1, 0, 0])  # computed from the face
    assert np.allclose(m.uvs, 0)
    assert np.isfinite(m.tangents).all()
    assert np.abs(np.einsum("ij,ij->i", m.tangents[:, :3], m.normals)).max() < 1e-6


@pytest.mark.parametrize("file_type", ["glb", "gltf"])
def test_gltf_scene_round_trip_applies_node_transforms(tmp_path: Path, file_type: str) -> None:
    ball = P.sphere(1.0, 12, 8)
    scene = trimesh.Scene()
    scene.add_geometry(_trimesh_of(ball), node_name="left", geom_name="ball")
    scene.add_geometry(
        _trimesh_of(P.box(1.0)),
        node_name="right",
        geom_name="cube",
        transform=trimesh.transformations.translation_matrix([3.0, 0.0, 0.0]),
    )
    exported = scene.export(file_type=file_type)
    if isinstance(exported, dict):  # .gltf: the json plus its buffers
        for name, data in exported.items():
            (tmp_path / name).write_bytes(data)
        path = tmp_path / "model.gltf"
    else:
        path = tmp_path / "model.glb"
        path.write_bytes(exported)
    m = load_mesh(path)
    assert m.vertex_count == ball.vertex_count + 24
    assert m.triangle_count == ball.triangle_count + 12
    lo, hi = m.bounds()
    assert np.allclose(lo, [-1, -1, -1], atol=1e-5) and np.allclose(hi, [3.5, 1, 1], atol=1e-5)
    # The uvs survive (glTF flips v on disk; trimesh flips it back).
    uv_sorted = np.sort(m.uvs, axis=0)
    expected = np.sort(np.vstack([ball.uvs, P.box(1.0).uvs]), axis=0)
    assert np.allclose(uv_sorted, expected, atol=1e-6)
    assert np.abs(np.linalg.norm(m.normals, axis=1) - 1).max() < 1e-5


def test_missing_unreadable_and_unsupported_files(tmp_path: Path) -> None:
    with pytest.raises(SceneError, match="does not exist"):
        load_mesh(tmp_path / "nope.obj")
    bad = tmp_path / "bad.glb"
    bad.write_bytes(b"this is not a glb file at all")
    with pytest.raises(SceneError, match="could not be read"):
        load_mesh(bad)
    with pytest.raises(SceneError, match=r"unsupported format '\.stl'; supported: \.obj, \.gltf, \.glb"):
        load_mesh(tmp_path / "x.stl")
    empty = tmp_path / "empty.obj"
    empty.write_text("# nothing\n")
    with pytest.raises(SceneError, match="no triangle meshes|could not be read"):
        load_mesh(empty)
    (tmp_path / "dir.obj").mkdir()
    with pytest.raises(SceneError, match="not a file"):
        load_mesh(tmp_path / "dir.obj")
