"""Level of detail (fxlab.runtime.lod): the suit's meshes at their lowered detail against the
same meshes as given, as coverage and normals at the render size."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from scipy.ndimage import binary_dilation

from fxlab.effects import EffectError, load_effect
from fxlab.runtime.executor import Renderer
from fxlab.runtime.lod import lod_args
from fxlab.scene.camera import OrbitCamera
from fxlab.scene.primitives import generate
from fxlab.scene.transforms import model_matrix
from tests.helpers import write_effect

pytestmark = pytest.mark.gl

LOD_CHECK = Path(__file__).resolve().parent / "data" / "lod_check"


@pytest.mark.parametrize("size", [(256, 144), (640, 360)])
def test_lowered_meshes_stay_within_a_pixel_and_two_degrees(gl_ctx: Any, size: tuple[int, int]) -> None:
    """Every pixel covered by one render and not the other lies within one pixel of the other's
    silhouette; where both cover a pixel away from edges, 99% of normals agree within 2 degrees
    (measured 1.16 at 256x144, 0.87 at 640x360)."""
    r = Renderer(gl_ctx, load_effect(LOD_CHECK), size, keep=("full", "lod"))
    try:
        caps = r.render({}, capture=("full", "lod")).captures
        tris = {name: len(m.data.indices) for name, m in r.meshes.items()}
    finally:
        r.release()
    for name in ("hero", "ball", "ring"):
        assert tris[f"{name}_lod"] < tris[name], (name, tris)  # the check compares different meshes
    full, lod = caps["full"], caps["lod"]
    a, b = full[..., 3] > 0, lod[..., 3] > 0
    ring = np.ones((3, 3), bool)
    assert (a ^ b).any()
    assert not ((a & ~binary_dilation(b, ring)) | (b & ~binary_dilation(a, ring))).any()
    inside = a & b & ~binary_dilation(~a, ring) & ~binary_dilation(~b, ring)
    cos = np.clip(np.sum(full[..., :3] * lod[..., :3], axis=-1), -1.0, 1.0)[inside]
    assert np.percentile(np.degrees(np.arccos(cos)), 99) < 2.0


def test_a_mesh_coarse_for_its_size_is_kept_and_a_fine_one_lowered() -> None:
    camera = OrbitCamera.from_spec(load_effect(LOD_CHECK).spec.camera)
    model = model_matrix((0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (1.0, 1.0, 1.0))
    args = {"radius": 0.4, "segments": [64, 48]}
    ball = generate("sphere", args)
    assert lod_args(args, ball, model, camera, (256, 144), 0.5) == {"radius": 0.4, "segments": [23, 18]}
    assert lod_args(args, ball, model, camera, (3840, 2160), 0.5) is None
    coarse = {"radius": 0.4, "segments": [12, 8]}
    assert lod_args(coarse, generate("sphere", coarse), model, camera, (256, 144), 0.5) is None


def test_lod_needs_a_detail_to_lower(tmp_path: Path) -> None:
    files = {"effect.yaml": """
        meshes:
          ball: {generator: sphere, radius: 1, lod_error: 0.5}
        passes:
          - {name: p, fragment: p.frag, draw: {mesh: ball}}
    """, "p.frag": "out vec4 c; void main() { c = vec4(1.0); }"}  # fmt: skip
    with pytest.raises(EffectError, match="'lod_error' needs a generator given 'detail' or 'segments'"):
        load_effect(write_effect(tmp_path / "e", files))
