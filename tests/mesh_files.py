"""Small mesh files written by tests (the designer's own mesh), and the silhouette they must cast.

The tetrahedron stands on the triangle BASE in the z = 0 plane with its apex in front of it
(towards +z), so seen down -z through an orthographic [-1, 1]^2 camera its silhouette is
exactly BASE: the right triangle with the right angle at the bottom left.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

BASE = ((-0.8, -0.6), (0.6, -0.6), (-0.8, 0.7))
APEX = (-0.35, -0.2, 0.5)
UVS = ((0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (0.25, 0.25))


def tetra_vertices() -> np.ndarray:
    return np.array([[*BASE[0], 0.0], [*BASE[1], 0.0], [*BASE[2], 0.0], APEX])


TETRA_FACES = ((0, 2, 1), (0, 1, 3), (1, 2, 3), (2, 0, 3))  # counter-clockwise seen from outside


def write_tetra_obj(path: Path) -> Path:
    """An OBJ with positions and uvs but no normals (fxlab must make them)."""
    lines = ["# a tetrahedron for the mesh-slot tests"]
    lines += [f"v {x} {y} {z}" for x, y, z in tetra_vertices()]
    lines += [f"vt {u} {v}" for u, v in UVS]
    lines += ["f " + " ".join(f"{i + 1}/{i + 1}" for i in face) for face in TETRA_FACES]
    path.write_text("\n".join(lines) + "\n")
    return path


def write_tetra_ply(path: Path, mirrored: bool = False) -> Path:
    """The same tetrahedron as ASCII PLY, without normals or uvs; `mirrored`: x -> -x (silhouette flipped)."""
    v = tetra_vertices() * ((-1.0, 1.0, 1.0) if mirrored else 1.0)
    faces = [f[::-1] for f in TETRA_FACES] if mirrored else list(TETRA_FACES)  # still counter-clockwise
    head = ["ply", "format ascii 1.0", f"element vertex {len(v)}", "property float x", "property float y",
            "property float z", f"element face {len(TETRA_FACES)}", "property list uchar int vertex_indices",
            "end_header"]
    body = [f"{x} {y} {z}" for x, y, z in v] + [f"3 {a} {b} {c}" for a, b, c in faces]
    path.write_text("\n".join(head + body) + "\n")
    return path


def silhouette(n: int, gl_rows: bool = False) -> np.ndarray:
    """Pixel centres of an n x n image inside BASE: row 0 at the top (a PNG), or the bottom (GL)."""
    c = -1 + (np.arange(n) + 0.5) * 2 / n
    x, y = np.meshgrid(c, c if gl_rows else -c)
    (ax, ay), (bx, by), (cx, cy) = BASE
    return (x >= ax) & (y >= ay) & ((x - bx) * (cy - by) - (y - by) * (cx - bx) <= 0)
