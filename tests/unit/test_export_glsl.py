"""Baked GLSL without GL: the text rewrite, the literals, and the exported folder as an effect.

The renders that prove the baked shaders reproduce the live effect are in tests/gl/test_baked_glsl.py.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from fxlab import yamlio
from fxlab.effects import load_effect
from fxlab.export.common import MARKER, ExportError, prepare
from fxlab.export.glsl_bake import export_glsl
from fxlab.export.glsl_source import bake_text, glsl_literal
from fxlab.params.build import build_params
from fxlab.params.spec import ParamSpec, Value
from fxlab.shaders.uniforms import parse_uniforms
from tests.helpers import write_effect
from tests.unit.test_export_common import every_kind_effect

SOURCE = """#version 330 core
#line 1 0
layout(location = 3) uniform highp float gain = 0.5;  // @range(0, 1)
uniform float u_time, speed = 2.0;
/// @texture("old/path.png") @group("Maps")
uniform sampler2D albedo;
uniform sampler2D plain;
uniform int mode =
    1;  // @enum(A, B, C)
#if 0
uniform vec3 tint = vec3(1.0);  // a branch the driver skips is baked too
#else
uniform vec3 tint = vec3(1.0);
#endif
uniform Block { float inBlock; } block;
uniform uint seed = 3u;
uniform float w[2] = float[2](1.0, 2.0);
#line 100001 1
void main() { float speedy = speed; }
"""


def _params(text: str) -> dict[str, ParamSpec]:
    decls, _ = parse_uniforms(text, ("main.frag", "lib.glsl"))
    return {p.name: p for p in build_params(decls)}


def _bake(values: dict[str, Value], textures: dict[str, str | None]) -> str:
    def locate(source: int, line: int) -> str:
        return f"{('main.frag', 'lib.glsl')[source]}:{line % 100000}"

    return bake_text(SOURCE, _params(SOURCE), values, textures, "test", locate)


def test_uniforms_become_constants_and_builtins_and_samplers_stay() -> None:
    params = _params(SOURCE)
    values = {n: p.default for n, p in params.items()} | {"gain": 0.25, "mode": 2, "tint": (0.1, 0.2, 0.3)}
    out = _bake(values, {"albedo": "textures/a.png", "plain": "textures/b.png"})
    lines = out.split("\n")
    assert len(lines) == len(SOURCE.split("\n")), "line count is kept"
    assert lines[0] == "#version 330 core" and lines[1] == "// fxlab: from main.frag:1"
    assert lines[2] == "const highp float gain = 0.25;  // @range(0, 1)"
    assert lines[3] == "uniform float u_time; const float speed = 2.0;"
    assert lines[4] == '/// @texture("textures/a.png") @group("Maps")'
    assert lines[5] == "uniform sampler2D albedo;"
    assert lines[6] == 'uniform sampler2D plain;  // @texture("textures/b.png")'
    assert lines[7] == "" and lines[8] == "const int mode = 2 /* C */;  // @enum(A, B, C)"
    assert lines[10].startswith("const vec3 tint = vec3(0.1, 0.2, 0.3);") and lines[12] == lines[10].split("  //")[0]
    assert lines[14] == "uniform Block { float inBlock; } block;"
    assert lines[15] == "const uint seed = 3u;"
    assert lines[16] == "const float w[2] = float[2](1.0, 2.0);"
    assert lines[17] == "// fxlab: from lib.glsl:1"
    assert lines[18] == "void main() { float speedy = speed; }"
    left, _ = parse_uniforms(out)
    assert {d.name for d in left} == {"u_time", "albedo", "plain"}  # the block member is no parameter


def test_a_sampler_without_texture_loses_its_annotation() -> None:
    params = _params(SOURCE)
    out = _bake({n: p.default for n, p in params.items()}, {"albedo": None, "plain": None})
    assert "@texture" not in out
    assert '/// @group("Maps")' in out


@pytest.mark.parametrize(
    ("glsl", "value", "text"),
    [
        ("uniform uint s = 0u;", 4294967295, "4294967295u"),
        ("uniform int s = 0;", -(2**31), "(-2147483647 - 1)"),
        ("uniform float s = 0.0;", 0.1, "0.1"),
        ("uniform float s = 0.0;", 3.0e38, "3e+38"),
        ("uniform float s = 0.0;", 1e-7, "1e-07"),
        ("uniform bvec2 s = bvec2(true);", (True, False), "bvec2(true, false)"),
        ("uniform uvec2 s = uvec2(1u);", (1, 2), "uvec2(1u, 2u)"),
        ("uniform ivec3 s = ivec3(0);", (1, -2, 3), "ivec3(1, -2, 3)"),
        ("uniform mat2x3 s = mat2x3(1.0);", (1.0, 2.0, 3.0, 4.0, 5.0, 6.0), "mat2x3(1.0, 2.0, 3.0, 4.0, 5.0, 6.0)"),
        ("uniform vec2 s[2] = vec2[2](vec2(0.0), vec2(1.0));", ((0.5, 1.0), (2.0, 0.25)),
         "vec2[2](vec2(0.5, 1.0), vec2(2.0, 0.25))"),
    ],
)
def test_literals(glsl: str, value: Value, text: str) -> None:
    spec = _params(glsl)["s"]
    assert glsl_literal(spec, value) == text


def test_a_declaration_of_another_type_is_refused_by_name() -> None:
    params = _params("uniform vec3 tint = vec3(1.0);")
    with pytest.raises(ExportError, match="'tint' is declared as vec4 here but the parameter is a vec3"):
        bake_text("uniform vec4 tint;\n", params, {"tint": (1.0, 1.0, 1.0)}, {}, "pass 'x'")


def test_export_writes_a_valid_effect_with_no_tunable_parameters(tmp_path: Path) -> None:
    effect = every_kind_effect(tmp_path / "k")
    out = tmp_path / "baked"
    result = export_glsl(prepare(effect, {"gain": 0.75, "mode": 2}, "look"), out)
    assert {f.name for f in result.files} >= {"effect.yaml", "main.vert", "main.frag", "ramp.png"}
    baked = load_effect(out)
    assert [p.name for p in baked.params] == ["ramp", "env", "noiseMap", "photoMap"]
    assert baked.param("ramp").texture == "textures/ramp.png"  # type: ignore[union-attr]
    assert (out / "textures" / "ramp.png").read_bytes() == (effect.root / "textures" / "ramp.png").read_bytes()
    frag = (out / "main.frag").read_text()
    assert frag.startswith("#version 330 core\n// Baked by fxlab")
    assert "const float gain = 0.75;" in frag and "const int mode = 2 /* Hard */;" in frag
    assert "#line" not in frag and "#include" not in frag
    doc = yamlio.load(out / "effect.yaml")
    assert doc["passes"][0]["vertex"] == "main.vert" and doc["passes"][0]["fragment"] == "main.frag"
    assert doc["name"] == "baked" and "look" in doc["description"]


def test_includes_and_defines_are_flattened_into_the_text(tmp_path: Path) -> None:
    write_effect(tmp_path / "inc", {
        "effect.yaml": """
            include_paths: [lib]
            defines: {GAIN_SCALE: 2.0}
            passes:
              - {name: main, fragment: main.frag, defines: {USE_TINT: 1}}
        """,
        "main.frag": """
            #version 330 core
            #include "tint.glsl"
            out vec4 fragColor;
            void main() { fragColor = vec4(tinted() * GAIN_SCALE, 1.0); }
        """,
        "lib/tint.glsl": """
            uniform vec3 tint = vec3(0.5);  // @color
            vec3 tinted() {
            #if USE_TINT
                return tint;
            #else
                return vec3(1.0);
            #endif
            }
        """,
    })  # fmt: skip
    out = tmp_path / "baked"
    export_glsl(prepare(load_effect(tmp_path / "inc"), {"tint": [0.25, 0.5, 1.0]}, "p"), out)
    frag = (out / "main.frag").read_text()
    assert "#define GAIN_SCALE 2.0" in frag and "#define USE_TINT 1" in frag
    assert "const vec3 tint = vec3(0.25, 0.5, 1.0);" in frag and "// fxlab: from lib/tint.glsl:1" in frag
    doc = yamlio.load(out / "effect.yaml")
    assert "include_paths" not in doc and "defines" not in doc and "defines" not in doc["passes"][0]
    assert load_effect(out).params == []


GATED = {
    "effect.yaml": """
        resources:
          glow: {kind: 2d, format: rgba16f}
          probe: {kind: cube, format: rgba16f, size: 16}
        passes:
          - {name: capture, fragment: probe.frag, writes: [probe], cube_origin_param: probeAt}
          - {name: glow, fragment: glow.frag, writes: [glow], enabled_by: showGlow}
          - {name: dim, fragment: glow.frag, writes: [glow], enabled_by: "!showGlow"}
          - {name: main, fragment: main.frag, reads: {u_glow: glow, u_probe: probe}}
    """,
    "probe.frag": "#version 330 core\nout vec4 c;\nuniform vec3 probeAt = vec3(0.0, 1.0, 0.0);\n"
                  "void main() { c = vec4(probeAt, 1.0); }\n",
    "glow.frag": "#version 330 core\nout vec4 c;\nuniform bool showGlow = true;\nvoid main() { c = vec4(1.0); }\n",
    "main.frag": "#version 330 core\nin vec2 v_uv;\nout vec4 c;\nuniform sampler2D u_glow;\n"
                 "uniform samplerCube u_probe;\n"
                 "void main() { c = texture(u_glow, v_uv) + texture(u_probe, vec3(1.0)); }\n",
}  # fmt: skip


@pytest.mark.parametrize("show", [True, False])
def test_graph_conditions_and_parameter_origins_are_folded(tmp_path: Path, show: bool) -> None:
    effect = load_effect(write_effect(tmp_path / "gated", GATED))
    out = tmp_path / "baked"
    result = export_glsl(prepare(effect, {"showGlow": show, "probeAt": [1.0, 2.0, 3.0]}, "p"), out)
    doc = yamlio.load(out / "effect.yaml")
    passes = {p["name"]: p for p in doc["passes"]}
    assert set(passes) == {"capture", "main", "glow" if show else "dim"}
    assert all("enabled_by" not in p for p in passes.values())
    assert passes["capture"]["cube_origin"] == [1.0, 2.0, 3.0] and "cube_origin_param" not in passes["capture"]
    assert "glow" not in doc["resources"] or not doc["resources"]["glow"].get("persistent")
    assert any(f"pass '{'dim' if show else 'glow'}' removed" in n for n in result.notes)
    assert [p.name for p in load_effect(out).params] == ["u_glow", "u_probe"]  # graph-bound samplers


def test_a_pass_turned_off_leaves_its_target_cleared_for_readers(tmp_path: Path) -> None:
    files = dict(GATED)
    files["effect.yaml"] = GATED["effect.yaml"].replace('          - {name: dim, fragment: glow.frag, writes: [glow], '
                                                        'enabled_by: "!showGlow"}\n', "")  # fmt: skip
    effect = load_effect(write_effect(tmp_path / "gated", files))
    out = tmp_path / "baked"
    export_glsl(prepare(effect, {"showGlow": False}, "p"), out)
    doc = yamlio.load(out / "effect.yaml")
    assert [p["name"] for p in doc["passes"]] == ["capture", "main"]
    assert doc["resources"]["glow"]["persistent"] is True  # never written: reads as cleared
    load_effect(out)


def test_export_never_clears_a_folder_it_did_not_write(tmp_path: Path) -> None:
    effect = every_kind_effect(tmp_path / "k")
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("keep me")
    with pytest.raises(ExportError, match="not an earlier fxlab export"):
        export_glsl(prepare(effect, {}, "p"), mine)
    assert (mine / "notes.txt").read_text() == "keep me"
    out = tmp_path / "out"
    export_glsl(prepare(effect, {}, "p"), out)
    (out / "stale.frag").write_text("old")
    export_glsl(prepare(effect, {}, "p"), out)  # an earlier export is replaced whole
    assert not (out / "stale.frag").exists() and (out / MARKER).is_file()


def test_mesh_files_and_the_files_they_name_come_along(tmp_path: Path) -> None:
    gltf = '{"asset": {"version": "2.0"}, "buffers": [{"uri": "tri.bin", "byteLength": 36}], ' \
           '"images": [{"uri": "data:image/png;base64,AAAA"}]}'
    write_effect(tmp_path / "m", {
        "effect.yaml": """
            meshes:
              tri: {file: meshes/tri.obj}
              blob: {file: meshes/blob.gltf}
            passes:
              - {name: main, vertex: fxlab/mesh.vert, fragment: main.frag, draw: {meshes: [tri, blob]}}
        """,
        "main.frag": "#version 330 core\nout vec4 c;\nvoid main() { c = vec4(1.0); }\n",
        "meshes/tri.obj": "mtllib tri.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
        "meshes/tri.mtl": "newmtl a\nKd 1 1 1\n",
        "meshes/blob.gltf": gltf,
        "meshes/tri.bin": "x" * 36,
    })  # fmt: skip
    out = tmp_path / "baked"
    export_glsl(prepare(load_effect(tmp_path / "m"), {}, "p"), out)
    for rel in ("meshes/tri.obj", "meshes/tri.mtl", "meshes/blob.gltf", "meshes/tri.bin"):
        assert (out / rel).read_bytes() == (tmp_path / "m" / rel).read_bytes(), rel
    doc = yamlio.load(out / "effect.yaml")
    assert doc["meshes"]["tri"]["file"] == "meshes/tri.obj"
    assert load_effect(out).params == []
