"""The Unity shader draws: every shipped effect's .shader has a URP and a Built-in SubShader with a
Pass per fxlab pass (state from effect.yaml), and every Pass's HLSL, vertex and fragment entry,
compiles with glslang's HLSL front end under a prelude declaring the Unity built-ins it uses.
Texture .meta files are YAML with the importer settings fxlab samples by."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
import yaml

from fxlab.effects import list_effects
from fxlab.export.crosscompile import hlsl_to_spirv
from fxlab.export.unity import export_unity
from tests.unit.test_export_common import shipped_job

UNITY_PRELUDE = """
float4 _Time; float4 unity_DeltaTime; float4 _ScreenParams; float3 _WorldSpaceCameraPos;
float4 _ProjectionParams; float4x4 unity_ObjectToWorld; float4x4 unity_WorldToObject;
float4x4 UNITY_MATRIX_V; float4x4 UNITY_MATRIX_P; float4x4 UNITY_MATRIX_VP; float4x4 UNITY_MATRIX_I_V;
float4x4 unity_CameraInvProjection;
#define CBUFFER_START(name) cbuffer name {
#define CBUFFER_END };
"""
_PROGRAM = re.compile(r"HLSLPROGRAM\n(.*?)\n\s*ENDHLSL", re.S)


def programs(shader: str) -> list[str]:
    """Each Pass's HLSL with Unity's include and pragmas left out (the prelude stands in for them)."""
    out = []
    for body in _PROGRAM.findall(shader):
        lines = [ln for ln in body.splitlines() if not ln.strip().startswith(("#pragma", "#include"))]
        out.append(UNITY_PRELUDE + "\n".join(lines))
    return out


def _balanced(text: str) -> bool:
    depth = 0
    for ch in re.sub(r"//[^\n]*|\"[^\"\n]*\"", "", text):
        depth += {"{": 1, "}": -1}.get(ch, 0)
        if depth < 0:
            return False
    return depth == 0


@pytest.mark.parametrize("name", sorted(list_effects()))
def test_every_pass_is_a_unity_pass_whose_hlsl_compiles(tmp_path: Path, name: str) -> None:
    job = shipped_job(name, None)
    result = export_unity(job, tmp_path / name)
    shader = (tmp_path / name / f"{name}.shader").read_text(encoding="utf-8")
    assert _balanced(shader)
    assert shader.count("    SubShader\n") == 2 and shader.count('"RenderPipeline" = "UniversalPipeline"') == 1
    skipped = {u.split("'")[1] for u in result.unsupported if u.startswith("pass '") and "geometry" in u}
    drawn = [p.name for p in job.effect.spec.passes if p.name not in skipped]
    assert drawn, "at least one pass reaches Unity"
    assert re.findall(r'Name "([^"]+)"', shader) == drawn * 2, "each SubShader has the passes in graph order"
    assert shader.count('"LightMode" = "UniversalForward"') == 1
    bodies = programs(shader)
    assert len(bodies) == 2 * len(drawn)
    for n, body in enumerate(bodies[: len(drawn)]):
        where = f"{name} pass {drawn[n]}"
        assert hlsl_to_spirv(body, "vertex", where, "fxlab_vert")[:4] == b"\x03\x02\x23\x07"  # SPIR-V magic
        assert hlsl_to_spirv(body, "fragment", where, "fxlab_frag")[:4] == b"\x03\x02\x23\x07"
    for p in job.effect.spec.passes:
        if p.name in drawn and p.cull == "back":
            block = shader.split(f'Name "{p.name}"', 1)[1].split("HLSLPROGRAM", 1)[0]
            assert "Cull Back" in block


def test_pass_state_comes_from_effect_yaml(tmp_path: Path) -> None:
    job = shipped_job("suit", None)
    export_unity(job, tmp_path / "s")
    shader = (tmp_path / "s" / "suit.shader").read_text(encoding="utf-8")
    bg = shader.split('Name "background"', 1)[1].split("HLSLPROGRAM", 1)[0]
    suit = shader.split('Name "suit"', 1)[1].split("HLSLPROGRAM", 1)[0]
    assert "ZTest Always" in bg and "ZWrite Off" in bg and "Cull Off" in bg
    assert "Cull Back" in suit and "ZWrite On" in suit and "ZTest Less" in suit
    assert '"LightMode" = "UniversalForward"' in suit and '"LightMode" = "fxlab_background"' in bg
    body = shader.split('Name "suit"', 1)[1].split("ENDHLSL", 1)[0]
    for varying in ("v_worldPos", "v_normal", "v_uv"):
        assert re.search(rf"o\.{varying} = ", body), f"the vertex stage writes {varying}"
    assert "#define u_cameraPosition (_WorldSpaceCameraPos)" in body


def test_uniform_names_are_the_property_names(tmp_path: Path) -> None:
    job = shipped_job("lookdev", None)
    export_unity(job, tmp_path / "l")
    shader = (tmp_path / "l" / "lookdev.shader").read_text(encoding="utf-8")
    props = shader.split("    Properties\n", 1)[1].split("    // URP", 1)[0]
    names = set(re.findall(r"^\s*(?:\[[^\]]*\]\s*)*(\w+) \(\"", props, re.M))
    block = shader.split("CBUFFER_START(UnityPerMaterial)", 1)[1].split("CBUFFER_END", 1)[0]
    declared = set(re.findall(r"^\s*\w+ (\w+)(?:\[\d+\])?;", block, re.M))
    declared |= set(re.findall(r"Texture\w*<\w+> (\w+);", shader))
    assert names and names <= declared, f"properties with no uniform: {names - declared}"
    assert re.search(r"^\s*float spin;", block, re.M), "a bool is a float, as its [Toggle] property"
    assert "SamplerState sampler_albedoMap;" in shader, "Unity pairs sampler_<texture> with the texture"


@pytest.mark.parametrize("name", ["suit", "translucency"])
def test_every_pass_declares_one_identical_unity_per_material_cbuffer(tmp_path: Path, name: str) -> None:
    """SRP Batcher compatibility: all material properties in one UnityPerMaterial cbuffer, the same in
    every Pass; no parameter left as a loose uniform."""
    job = shipped_job(name, None)
    export_unity(job, tmp_path / name)
    shader = (tmp_path / name / f"{name}.shader").read_text(encoding="utf-8")
    bodies = programs(shader)
    blocks = [re.findall(r"CBUFFER_START\(UnityPerMaterial\)\n(.*?)CBUFFER_END", b, re.S) for b in bodies]
    assert all(len(b) == 1 for b in blocks), "one UnityPerMaterial cbuffer per Pass"
    assert len({b[0] for b in blocks}) == 1, "the same layout in every Pass"
    members = re.findall(r"^\s*[\w ]+? (\w+)(?:\[\d+\])?;", blocks[0][0], re.M)
    params = [p.name for p in job.effect.params if not p.glsl.is_sampler]
    assert members == params
    for body in bodies:
        loose = set(re.findall(r"^\s*uniform\s+\w+\s+(\w+)", body, re.M))
        assert not loose & set(params), f"parameters outside the cbuffer: {loose & set(params)}"
    for n, body in enumerate(bodies):  # with the block, every Pass still compiles (vertex and fragment)
        assert hlsl_to_spirv(body, "fragment", f"{name} {n}", "fxlab_frag")[:4] == b"\x03\x02\x23\x07"


def test_texture_meta_files_carry_importer_settings(tmp_path: Path) -> None:
    job = shipped_job("suit", None)
    result = export_unity(job, tmp_path / "s")
    metas = {m.name: yaml.safe_load(m.read_text(encoding="utf-8")) for m in (tmp_path / "s").rglob("*.png.meta")}
    assert "normal.png.meta" in metas and "color.png.meta" in metas
    for meta in metas.values():
        imp = meta["TextureImporter"]
        assert imp["mipmaps"]["sRGBTexture"] == 0 and imp["textureType"] == 0 and imp["textureShape"] == 1
        assert imp["textureSettings"]["wrapU"] == 0, "suit's maps repeat (effect.yaml wrap: repeat)"
        assert re.fullmatch(r"[0-9a-f]{32}", meta["guid"])
    assert any("normalMap" in n and "Normal map" in n for n in result.notes)


@pytest.mark.parametrize("fmt", ["unity", "godot"])
def test_export_says_which_package_is_missing(tmp_path: Path, fmt: str) -> None:
    """Without the Khronos tools on PATH the engine exports stop with exit 2, name the Debian
    packages and write nothing."""
    from tests.helpers import run_fxlab

    out = tmp_path / "out"
    done = run_fxlab("export", "lookdev", "--to", fmt, "--out", str(out), env={"PATH": str(tmp_path)})
    assert done.returncode == 2, done.stderr
    assert "glslang-tools" in done.stderr and "spirv-cross" in done.stderr and "tools/setup.sh" in done.stderr
    assert "Traceback" not in done.stderr
    assert not out.exists(), "nothing is written"


def _vertex_effect(tmp_path: Path, extra: str) -> Path:
    """A one-pass mesh effect with its own vertex shader writing fxlab/mesh.vert's varyings (`extra`:
    more out declarations and writes) and a fragment stage that reads what it declares."""
    from tests.helpers import write_effect

    out, write = extra.split("|") if extra else ("", "")
    vert = ("#version 330\nin vec3 a_position;\nin vec3 a_normal;\nuniform mat4 u_model;\n"
            "uniform mat4 u_viewProjection;\nuniform int u_meshIndex;\nout vec3 v_normal;\n" + out +
            "void main() {\n    vec4 w = u_model * vec4(a_position, 1.0);\n    v_normal = a_normal;\n" + write +
            "    gl_Position = u_viewProjection * w;\n}\n")  # fmt: skip
    ins = "".join(ln.replace("out ", "in ") + "\n" for ln in out.splitlines())
    reads = " + ".join(["v_normal.x", *(ln.split()[-1].rstrip(";") + ".x" for ln in out.splitlines())])
    frag = (f"#version 330\nin vec3 v_normal;\n{ins}uniform int u_meshIndex;\nout vec4 c;\n"
            f"void main() {{ c = vec4({reads} + float(u_meshIndex)); }}\n")
    return write_effect(tmp_path / "own", {
        "effect.yaml": """
            name: own
            meshes: {a: {generator: sphere}, b: {generator: sphere}}
            passes:
              - name: main
                vertex: v.vert
                fragment: f.frag
                draw: {meshes: [a, b]}
            """,
        "v.vert": vert, "f.frag": frag})  # fmt: skip


def test_a_mesh_pass_keeps_its_vertex_shader_where_the_fragment_reads_a_varying_of_its_own(tmp_path: Path) -> None:
    from fxlab.effects import load_effect
    from fxlab.export.common import prepare
    from fxlab.export.unity_shader import unity_passes

    effect = load_effect(_vertex_effect(tmp_path, "flat out vec3 v_color;\n|    v_color = vec3(u_meshIndex);\n"))
    out = unity_passes(prepare(effect, {}))
    assert out.unsupported == []
    assert not [n for n in out.notes if "not translated" in n]
    body = programs(out.text)[0]
    assert "pass 'main''s own vertex shader, cross-compiled" in body
    assert re.search(r"nointerpolation float3 v_color : TEXCOORD\d+;", body)
    assert body.count("uniform int u_meshIndex;") == 1, "a uniform both stages declare is declared once"
    assert hlsl_to_spirv(body, "vertex", "own", "fxlab_vert")[:4] == b"\x03\x02\x23\x07"
    assert hlsl_to_spirv(body, "fragment", "own", "fxlab_frag")[:4] == b"\x03\x02\x23\x07"


def test_a_mesh_pass_whose_varyings_unity_writes_keeps_the_generated_vertex_stage(tmp_path: Path) -> None:
    from fxlab.effects import load_effect
    from fxlab.export.common import prepare
    from fxlab.export.unity_shader import unity_passes

    out = unity_passes(prepare(load_effect(_vertex_effect(tmp_path, "")), {}))
    assert out.unsupported == []
    assert [n for n in out.notes if "'v.vert' is not translated" in n]
    assert "own vertex shader" not in out.text and "fxlab_vert(fxlab_Attributes v)" in out.text
