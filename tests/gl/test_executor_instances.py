"""Instanced draws (`draw: {instances: N}`): one draw call gives N copies, told apart by gl_InstanceID.

A tiny effect draws a small square N times; the vertex stage moves copy i to column i and
writes i + 1, so the float target read back holds exactly N squares valued 1..N, nothing else.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from tests.gl.executor_kit import run, write_effect

pytestmark = pytest.mark.gl

VERT = """#version 330
in vec3 a_position;
out float v_id;
void main() {
    v_id = float(gl_InstanceID + 1);
    // the plane lies in XZ, 0.25 wide: copy i is centred on column i of four across clip space
    gl_Position = vec4(a_position.x - 0.75 + 0.5 * float(gl_InstanceID), a_position.z, 0.0, 1.0);
}
"""
FRAG = """#version 330
in float v_id;
out vec4 fragColor;
void main() { fragColor = vec4(v_id, 0.0, 0.0, 1.0); }
"""


def _effect(root: Path, instances: int) -> Path:
    yaml = f"""name: instanced
meshes:
  tile: {{generator: plane, size: [0.25, 0.25]}}
resources:
  ids: {{format: r32f, size: [64, 64], filter: nearest}}
passes:
  - name: tiles
    vertex: tile.vert
    fragment: tile.frag
    draw: {{mesh: tile, instances: {instances}}}
    writes: [ids]
    clear: {{color: [0, 0, 0, 0]}}
  - name: show
    fragment: show.frag
    reads: {{u_ids: ids}}
"""
    show = "#version 330\nuniform sampler2D u_ids;\nout vec4 c;\nvoid main() { c = vec4(0.0); }\n"
    return write_effect(root, yaml, {"tile.vert": VERT, "tile.frag": FRAG, "show.frag": show})


@pytest.mark.parametrize("instances", [1, 3, 4])
def test_an_instanced_draw_draws_n_copies_each_with_its_instance_id(gl_ctx: Any, tmp_path: Path,
                                                                    instances: int) -> None:  # fmt: skip
    renderer, result = run(gl_ctx, _effect(tmp_path / "fx", instances), (64, 64), keep=("ids",))
    try:
        ids = result.captures["tiles:ids"][..., 0]
        assert set(np.unique(ids)) == {0.0, *(float(i + 1) for i in range(instances))}
        for i in range(4):  # copy i covers the 8x8 texels of column i around x = 8 + 16 i, y = 32
            block = ids[28:36, 4 + 16 * i:12 + 16 * i]
            expected = float(i + 1) if i < instances else 0.0
            assert np.all(block == expected), (i, np.unique(block))
            assert int((ids == expected).sum()) == 64 or expected == 0.0
    finally:
        renderer.release()
