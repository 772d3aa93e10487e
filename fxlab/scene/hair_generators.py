"""effect.yaml generators of the hair effect: the head mesh and rig, the ribbon mesh and the strands texture.

==================== ===========================================================================
generator            arguments (defaults)
==================== ===========================================================================
head (mesh)          detail [48, 40] (quads around, up)
hair_ribbons (mesh)  strands 4096, segments 16: one camera-facing ribbon per strand
head_rig (texture)   detail [48, 40]; rgba32f rows of fxlab.scene.head.rig_texture
hair_strands         style (a .hair file in the effect folder), segments 16, strands 4096
(texture)            (rows: guides first, then interpolated slots), region [0, 1, 0.5, 1]
                     (u0 u1 v0 v1 of the scalp cells), cell 2 (quads per cell side),
                     detail [48, 40] (must match the head's)
marschner_m          size 256, alpha_r -7.5, beta_r 7.5 (degrees): M_R, M_TT, M_TRT, cos theta_d
(texture)            over (sin theta_i, sin theta_r) (fxlab.scene.marschner)
marschner_n          size 64, eta 1.55, absorption 0.3: N_R, N_TT, N_TRT over (cos phi, cos theta_d)
(texture)
==================== ===========================================================================
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from fxlab.scene.hair import MAX_STRANDS, build_hair_set, pack_hair, ribbon_mesh_arrays
from fxlab.scene.hair_style import HairStyleError, load_style
from fxlab.scene.head import build_head, rig_texture
from fxlab.scene.marschner import m_table, n_table
from fxlab.scene.mesh import ArgReader, MeshData, SceneError

F32 = NDArray[np.float32]


def _detail(r: ArgReader) -> tuple[int, int]:
    nu, nv = r.ints("detail", (48, 40), 2, lo=1)
    try:
        build_head((nu, nv))
    except ValueError as exc:
        raise r.error("detail", str(exc)) from None
    return nu, nv


def gen_head(r: ArgReader) -> MeshData:
    detail = _detail(r)
    r.finish()
    return build_head(detail).mesh


def gen_hair_ribbons(r: ArgReader) -> MeshData:
    strands = r.integer("strands", 4096, lo=1, hi=MAX_STRANDS)
    segments = r.integer("segments", 16, lo=1, hi=64)
    r.finish()
    verts, tris = ribbon_mesh_arrays(strands, segments)
    n = len(verts)
    zeros = np.zeros((n, 3), np.float32)
    tan = np.zeros((n, 4), np.float32)
    return MeshData(verts, zeros, np.zeros((n, 2), np.float32), tan, tris)


def gen_head_rig(r: ArgReader, root: Path) -> tuple[F32, int]:
    detail = _detail(r)
    r.finish()
    return rig_texture(build_head(detail)), 4


def gen_hair_strands(r: ArgReader, root: Path) -> tuple[F32, int]:
    style = r.raw("style")
    if not isinstance(style, str) or not style:
        raise r.error("style", "must name a hairstyle file (.hair) in the effect folder")
    segments = r.integer("segments", 16, lo=1, hi=64)
    total = r.integer("strands", 4096, lo=1, hi=MAX_STRANDS)
    u0, u1, v0, v1 = r.vec("region", (0.0, 1.0, 0.5, 1.0), 4, lo=0.0, hi=1.0)
    cell = r.integer("cell", 2, lo=1, hi=64)
    detail = _detail(r)
    r.finish()
    head = build_head(detail)
    try:
        strands = load_style(root / style)
        hs = build_hair_set(head, strands, segments=segments, total=total, region=(u0, u1, v0, v1), cell=cell)
    except HairStyleError as exc:
        raise SceneError(str(exc)) from None
    except ValueError as exc:
        raise SceneError(f"texture generator 'hair_strands': {exc}") from None
    return pack_hair(head, hs, total), 4


def gen_marschner_m(r: ArgReader, root: Path) -> tuple[F32, int]:
    size = r.integer("size", 256, lo=8, hi=2048)
    alpha = r.number("alpha_r", -7.5, lo=-20.0, hi=20.0)
    beta = r.number("beta_r", 7.5, lo=1.0, hi=30.0)
    r.finish()
    return m_table(size, alpha, beta), 4


def gen_marschner_n(r: ArgReader, root: Path) -> tuple[F32, int]:
    size = r.integer("size", 64, lo=8, hi=512)
    eta = r.number("eta", 1.55, lo=1.01, hi=3.0)
    sigma = r.number("absorption", 0.3, lo=0.0, hi=20.0)
    r.finish()
    return n_table(size, eta, sigma), 4
