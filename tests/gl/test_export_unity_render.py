"""The fragment code in the exported Unity .shader, built-in mappings included, renders what fxlab
renders: each Pass's HLSL is compiled by glslang's HLSL front end (entry fxlab_frag) under a prelude
in which Unity's built-ins (_Time, _WorldSpaceCameraPos, unity_CameraInvProjection, ...) are made
from fxlab's as Unity defines them, back to GLSL by SPIRV-Cross, and rendered by fxlab in place of
the pass's fragment shader. Unity multiplies `mul(M, v)`, so its matrix is fxlab's; a GL matrix
fed to an HLSL cbuffer member through glslang is seen transposed, hence the transpose() here."""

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
from fxlab.runtime.render import render_effect
from tests.gl.test_crosscompile_render import loose_uniforms, with_texture_comments
from tests.unit.test_export_unity_shader import programs

pytestmark = pytest.mark.gl

SIZE = (64, 64)
FROM_FXLAB = """
float fx_u_time; float3 fx_u_cameraPosition; float4x4 fx_u_viewInverse; float4x4 fx_u_projectionInverse;
#define _Time float4(fx_u_time / 20.0, fx_u_time, fx_u_time * 2.0, fx_u_time * 3.0)
#define _WorldSpaceCameraPos fx_u_cameraPosition
#define UNITY_MATRIX_I_V transpose(fx_u_viewInverse)
#define unity_CameraInvProjection transpose(fx_u_projectionInverse)
"""


def unity_fragment_as_glsl(body: str, original: str) -> str:
    hlsl = body
    for decl in ("float4 _Time;", "float3 _WorldSpaceCameraPos;", "float4x4 UNITY_MATRIX_I_V;",
                 "float4x4 unity_CameraInvProjection;"):
        assert decl in hlsl
        hlsl = hlsl.replace(decl, "", 1)
    hlsl = FROM_FXLAB + hlsl
    glsl = loose_uniforms(spirv_to_glsl(hlsl_to_spirv(hlsl, "fragment", "unity pass", "fxlab_frag")))
    glsl = re.sub(r"\bfx_(u_\w+)", r"\1", glsl)
    return with_texture_comments(glsl, original)


def test_unity_pass_fragment_renders_the_live_effect(tmp_path: Path, gl_ctx: Any) -> None:
    root = Path(__file__).resolve().parents[2] / "effects" / "lookdev"
    effect = load_effect(root)
    job = prepare(effect, {"rimColor": [1.0, 0.4, 0.2], "spin": True, "viewMode": 0}, "look")
    export_unity(job, tmp_path / "u")
    bodies = programs((tmp_path / "u" / "lookdev.shader").read_text(encoding="utf-8"))
    assert len(bodies) == 2
    original = effect.sources["main"].stages()["fragment"].text
    copy = tmp_path / "lookdev"
    shutil.copytree(root, copy)
    (copy / "lookdev.frag").write_text(unity_fragment_as_glsl(bodies[0], original), encoding="utf-8")
    crossed_effect = load_effect(copy)
    values = {k: (float(v) if isinstance(v, bool) else v) for k, v in job.values.items()
              if k in {p.name for p in crossed_effect.params}}  # fmt: skip
    live = render_effect(effect, dict(job.values), SIZE, ctx=gl_ctx).image
    crossed = render_effect(crossed_effect, values, SIZE, ctx=gl_ctx).image
    diff = np.abs(live.astype(np.int16) - crossed.astype(np.int16))
    assert diff.max() <= 1, f"{int((diff > 1).sum())} channels differ by more than 1 (up to {diff.max()})"
    assert live[..., :3].std() > 1.0
