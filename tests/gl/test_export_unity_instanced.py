"""The instanced lamps Pass of indirect's Unity shader draws what fxlab draws.

indirect's `lamps` pass is an instanced draw (`instances: 3`) whose own vertex shader picks a light
by gl_InstanceID. The export cross-compiles that vertex shader (SV_InstanceID) into the Pass. Here
both stages of the exported Pass go back through glslang's HLSL front end and SPIRV-Cross to GLSL
(SV_InstanceID comes back as gl_InstanceID, plus a base instance that is 0 for these draws), stand
in for lamp.vert and lamp.frag, and the frame must match the live effect within 1/255, with the
three lamps visibly drawn. Unity's VP matrix is made from fxlab's as in test_export_unity_render.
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
from tests.gl.test_crosscompile_render import loose_uniforms
from tests.unit.test_export_unity_shader import programs

pytestmark = pytest.mark.gl

SIZE = (96, 96)
VP = "float4x4 fx_u_viewProjection;\n#define UNITY_MATRIX_VP transpose(fx_u_viewProjection)\n"


def _stage(body: str, stage: str, entry: str) -> str:
    glsl = loose_uniforms(spirv_to_glsl(hlsl_to_spirv(body, stage, f"lamps {stage}", entry)))
    if stage == "vertex":  # the varyings link by name again
        glsl = re.sub(r"\b_entryPointOutput_(\w+)\b", r"\1", glsl)
    return re.sub(r"\bfx_(u_\w+)", r"\1", glsl)


def test_the_unity_lamps_pass_draws_three_instanced_lamps_like_fxlab(tmp_path: Path, gl_ctx: Any) -> None:
    root = Path(__file__).resolve().parents[2] / "effects" / "indirect"
    effect = load_effect(root)
    job = prepare(effect, {"lampRadius": 0.15}, "big lamps")
    result = export_unity(job, tmp_path / "u")
    assert not [u for u in result.unsupported if "lamps" in u]
    shader = (tmp_path / "u" / "indirect.shader").read_text(encoding="utf-8")
    body = programs(shader)[unity_pass_names(effect).index("lamps")]
    assert re.search(r"uint \w+ : SV_InstanceID;", body)
    assert body.count("float4x4 UNITY_MATRIX_VP;") == 1
    body = body.replace("float4x4 UNITY_MATRIX_VP;", VP, 1)
    vert = _stage(body, "vertex", "fxlab_vert")
    assert "gl_InstanceID" in vert
    copy = tmp_path / "indirect"
    shutil.copytree(root, copy)
    (copy / "lamp.vert").write_text(vert, encoding="utf-8")
    (copy / "lamp.frag").write_text(_stage(body, "fragment", "fxlab_frag"), encoding="utf-8")
    crossed_effect = load_effect(copy)
    names = {p.name for p in crossed_effect.params}
    values = {k: v for k, v in job.values.items() if k in names}
    live = render_effect(effect, dict(job.values), SIZE, ctx=gl_ctx).image.astype(np.int16)
    crossed = render_effect(crossed_effect, values, SIZE, ctx=gl_ctx).image.astype(np.int16)
    unlit = render_effect(effect, {**job.values, "lampRadius": 0.0}, SIZE, ctx=gl_ctx).image.astype(np.int16)
    diff = np.abs(live - crossed)
    assert diff.max() <= 1, f"{int((diff > 1).sum())} channels differ by more than 1 (up to {diff.max()})"
    lamps = np.abs(live - unlit).max(axis=2) > 8
    assert lamps.sum() > 30, "the lamps are drawn (bigger than a few pixels)"
