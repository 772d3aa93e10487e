"""Mesh files (OBJ, glTF, GLB, PLY) to MeshData, through trimesh.

A file may hold a scene of several geometries placed by a node graph: every triangle mesh
instance is baked with its world transform and all are merged into one MeshData (an effect's
mesh is one draw). Normals come from the file when it has them, else from the faces; missing
texture coordinates are zero; tangents are always computed (fxlab.scene.tangents).

trimesh is asked not to "process" (merge or reorder) vertices, so the vertex order and the
uv seams of the file survive.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from fxlab import limits
from fxlab.scene.mesh import MeshData, SceneError, merge_meshes

SUPPORTED_SUFFIXES = (".obj", ".gltf", ".glb", ".ply")


def _mesh_from_trimesh(geom: Any, transform: np.ndarray) -> MeshData | None:
    """One trimesh.Trimesh under a 4x4 world transform, or None for non-triangle geometry."""
    faces = getattr(geom, "faces", None)
    vertices = getattr(geom, "vertices", None)
    if faces is None or vertices is None or len(faces) == 0:
        return None
    positions = np.asarray(vertices, dtype=np.float64)
    indices = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
    normals = None
    # vertex_normals is computed on demand when the file had none; either way it matches the faces.
    vn = getattr(geom, "vertex_normals", None)
    if vn is not None and len(vn) == len(positions):
        normals = np.asarray(vn, dtype=np.float64)
    uvs = None
    visual = getattr(geom, "visual", None)
    uv = getattr(visual, "uv", None) if visual is not None else None
    if uv is not None and len(uv) == len(positions):
        uvs = np.asarray(uv, dtype=np.float64)[:, :2]
    mesh = MeshData.from_arrays(positions, indices, normals, uvs)
    if not np.allclose(transform, np.eye(4)):
        mesh = mesh.transformed(transform)
    return mesh


def load_mesh(path: Path | str) -> MeshData:
    """Load an OBJ, glTF, GLB or PLY file as one merged MeshData (scene transforms applied)."""
    p = Path(path)
    if p.suffix.lower() not in SUPPORTED_SUFFIXES:
        raise SceneError(
            f"mesh file {p}: unsupported format '{p.suffix}'; supported: {', '.join(SUPPORTED_SUFFIXES)}"
        )
    if not p.is_file():
        raise SceneError(
            f"mesh file {p} does not exist" if not p.exists() else f"mesh file {p} is not a file"
        )
    size = p.stat().st_size
    if size > limits.MESH_FILE_BYTES.value:
        raise SceneError(limits.MESH_FILE_BYTES.message(f"mesh file {p}", size))
    try:
        import trimesh

        scene: Any = trimesh.load(str(p), force="scene", process=False, maintain_order=True)
    except Exception as exc:  # trimesh raises many kinds for broken files
        raise SceneError(f"mesh file {p} could not be read: {type(exc).__name__}: {exc}") from exc
    meshes: list[MeshData] = []
    vertices = 0
    try:
        graph = scene.graph
        for node in graph.nodes_geometry:
            transform, geom_name = graph[node]
            geom = scene.geometry.get(geom_name)
            if geom is None:
                continue
            # checked before normals and tangents are made: those cost several times the file's memory
            vertices += len(getattr(geom, "vertices", ()))
            if vertices > limits.MESH_VERTICES.value:
                raise SceneError(limits.MESH_VERTICES.message("it", vertices))
            m = _mesh_from_trimesh(geom, np.asarray(transform, dtype=np.float64))
            if m is not None:
                meshes.append(m)
    except SceneError as exc:
        raise SceneError(f"mesh file {p}: {exc}") from exc
    if not meshes:
        raise SceneError(f"mesh file {p} holds no triangle meshes")
    return merge_meshes(meshes)
