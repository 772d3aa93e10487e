"""The executor on headless llvmpipe: what passes draw (meshes, transforms, MRT, viewports, culling).

Split from the executor suite by topic; renders tests/gl/data/draws and checks it against the
analytic geometry (helpers: executor_kit).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from fxlab.effects import load_effect
from fxlab.runtime.executor import Renderer

pytestmark = pytest.mark.gl


# -- what passes draw ------------------------------------------------------------------------


def test_meshes_transforms_mrt_viewports_and_culling(gl_ctx: Any) -> None:
    from fxlab.scene.transforms import model_matrix

    n = 128
    renderer = Renderer(gl_ctx, load_effect(Path(__file__).parent / "data" / "draws"), (n, n))
    try:
        result = renderer.render(capture=["gbuffer", "card", "atlas_5", "cull_n", "cull_b", "cull_f"])
        cap = result.captures
        # MRT + depth: a rotated, non-uniformly scaled sphere; normals through u_normalMatrix (mat3)
        normals, world, depth = cap["gbuffer:normals"], cap["gbuffer:world"], cap["gbuffer:depth"][..., 0]
        covered = normals[..., 3] > 0.5
        assert covered.sum() > 3000 and np.all(depth[~covered] == 1.0)
        model = model_matrix((0.1, -0.1, 0.0), (0.0, 30.0, 20.0), (1.6, 0.9, 0.7))
        inv = np.linalg.inv(model)
        p = world[covered][:, :3].astype(np.float64)
        q = p @ inv[:3, :3].T + inv[:3, 3]  # object space: on the unit sphere (facets: just inside)
        assert np.abs(np.linalg.norm(q, axis=1) - 1).max() < 2e-3
        grad = q @ inv[:3, :3]  # the ellipsoid's analytic normal, inv^T q, as rows
        grad /= np.linalg.norm(grad, axis=1, keepdims=True)
        cos = np.clip((grad * normals[covered][:, :3]).sum(1), -1, 1)
        assert np.degrees(np.arccos(cos)).max() < 0.5
        cam = renderer.camera
        clip = np.c_[p, np.ones(len(p))] @ (cam.projection(1.0) @ cam.view()).T
        np.testing.assert_allclose(depth[covered], (clip[:, 2] / clip[:, 3] + 1) / 2, atol=1e-5)
        # a plane moved by its mesh transform covers exactly its rectangle
        c = -2 + (np.arange(n) + 0.5) * 4 / n
        x, y = np.meshgrid(c, c)
        rect = (x > -1.5) & (x < -0.5) & (y > 0.75) & (y < 1.25)
        np.testing.assert_array_equal(cap["card"][..., 0], rect.astype(np.float32))
        # six passes, six viewports of a 3x2 atlas
        atlas = cap["atlas_5"][..., 0]
        for k in range(6):
            x0, y0 = (k % 3) * 16, (k // 3) * 16
            assert np.all(atlas[y0:y0 + 16, x0:x0 + 16] == k + 1), k
        # culling: front faces add 1, back faces 10
        assert set(np.unique(cap["cull_n"])) == {0.0, 11.0}
        assert set(np.unique(cap["cull_b"])) == {0.0, 1.0}
        assert set(np.unique(cap["cull_f"])) == {0.0, 10.0}
        np.testing.assert_array_equal(cap["cull_n"] > 0, cap["cull_b"] > 0)
    finally:
        renderer.release()
