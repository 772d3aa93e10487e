"""indirect's `room` Pass in the Unity shader keeps its own vertex shader, and draws what fxlab draws.

room.vert picks each mesh's material colour by u_meshIndex and hands it to room.frag as a flat
varying, `v_color`, which the generated vertex stage cannot write. The export cross-compiles
room.vert into the Pass instead. Here both stages of the exported Pass go back through glslang's
HLSL front end and SPIRV-Cross to GLSL, stand in for room.vert and room.frag, and the frame must
match the live effect within 1/255. The pass draws four meshes with four materials: the same
stages with u_meshIndex held at 0 must differ, so a wrong material index would show.
Unity's matrices are made from fxlab's as in test_export_unity_instanced.
"""

from __future__ import annotations

import re
import shutil
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from fxlab.effects import load_effect
from fxlab.export.common import prepare
from fxlab.export.crosscompile import hlsl_to_spirv, spirv_to_glsl
from fxlab.export.unity import export_unity
from fxlab.export.unity_shader import unity_pass_names
from fxlab.runtime.render import render_effect
from tests.gl.test_crosscompile_render import loose_uniforms, with_texture_comments
from tests.unit.test_export_unity_shader import programs

pytestmark = pytest.mark.gl

SIZE = (96, 96)
MATRICES = {  # Unity's declarations (programs()' prelude) -> fxlab's uniforms, as Unity multiplies them
    "float4x4 unity_ObjectToWorld;": "float4x4 fx_u_model;\n#define unity_ObjectToWorld transpose(fx_u_model)\n",
    "float4x4 unity_WorldToObject;": "float4x4 fx_u_modelInverse;\n"
                                     "#define unity_WorldToObject transpose(fx_u_modelInverse)\n",
    "float4x4 UNITY_MATRIX_VP;": "float4x4 fx_u_viewProjection;\n"
                                 "#define UNITY_MATRIX_VP transpose(fx_u_viewProjection)\n",
}  # fmt: skip


def _stage(body: str, stage: str, entry: str) -> str:
    glsl = loose_uniforms(spirv_to_glsl(hlsl_to_spirv(body, stage, f"room {stage}", entry)))
    if stage == "vertex":  # the varyings link by name again
        glsl = re.sub(r"\b_entryPointOutput_(\w+)\b", r"\1", glsl)
    return re.sub(r"\bfx_(u_\w+)", r"\1", glsl)


def test_the_unity_room_pass_keeps_its_vertex_shader_and_draws_each_mesh_like_fxlab(
    tmp_path: Path, gl_ctx: Any
) -> None:
    root = Path(__file__).resolve().parents[2] / "effects" / "indirect"
    effect = load_effect(root)
    job = prepare(effect, {"lampRadius": 0.0}, "no lamps")
    result = export_unity(job, tmp_path / "u")
    assert not [u for u in result.unsupported if "'room'" in u]
    shader = (tmp_path / "u" / "indirect.shader").read_text(encoding="utf-8")
    body = programs(shader)[unity_pass_names(effect).index("room")]
    assert "pass 'room''s own vertex shader, cross-compiled" in body
    for decl, ours in MATRICES.items():
        assert body.count(decl) == 1
        body = body.replace(decl, ours, 1)
    vert = _stage(body, "vertex", "fxlab_vert")
    assert re.search(r"flat out vec3 v_color;", vert) and "u_meshIndex" in vert
    original = effect.sources["room"].stages()["fragment"].text
    frag = with_texture_comments(_stage(body, "fragment", "fxlab_frag"), original)
    copy = tmp_path / "indirect"
    shutil.copytree(root, copy)
    (copy / "room.frag").write_text(frag, encoding="utf-8")
    (copy / "room.vert").write_text(vert, encoding="utf-8")
    crossed_effect = load_effect(copy)
    names = {p.name for p in crossed_effect.params}
    values = {k: v for k, v in job.values.items() if k in names}
    live = render_effect(effect, dict(job.values), SIZE, ctx=gl_ctx).image.astype(np.int16)
    crossed = render_effect(crossed_effect, values, SIZE, ctx=gl_ctx).image.astype(np.int16)
    diff = np.abs(live - crossed)
    assert diff.max() <= 1, f"{int((diff > 1).sum())} channels differ by more than 1 (up to {diff.max()})"
    (copy / "room.vert").write_text(re.sub(r"\bu_meshIndex\b(?!\s*;)", "0", vert), encoding="utf-8")
    one_material = render_effect(load_effect(copy), values, SIZE, ctx=gl_ctx).image.astype(np.int16)
    wrong = np.abs(live - one_material).max(axis=2) > 8
    assert wrong.sum() > SIZE[0] * SIZE[1] // 10, "the meshes' materials differ, so a wrong u_meshIndex shows"
