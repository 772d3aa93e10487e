"""Loading effect.yaml into an EffectSpec: values, defaults, and every error with its line."""

from __future__ import annotations

import re
import textwrap
from pathlib import Path

import pytest

from fxlab.graph.errors import GraphDiagnostic, GraphError
from fxlab.graph.spec import (
    BLEND_PRESETS,
    BlendSpec,
    ClearSpec,
    DrawSpec,
    ResourceSpec,
    SizeSpec,
    load_effect_spec,
)

DATA = Path(__file__).parent / "data" / "graphs"


def write_effect(folder: Path, text: str) -> Path:
    """Write effect.yaml and an empty file for every shader or asset path it mentions."""
    text = textwrap.dedent(text)
    for rel in re.findall(r"[\w/]+\.(?:frag|vert|geom|png|npy|obj)\b", text):
        (folder / rel).parent.mkdir(parents=True, exist_ok=True)
        (folder / rel).write_text("// test\n")
    (folder / "effect.yaml").write_text(text)
    return folder


def load_errors(folder: Path, text: str) -> list[GraphDiagnostic]:
    with pytest.raises(GraphError) as info:
        load_effect_spec(write_effect(folder, text))
    return info.value.diagnostics


def test_deferred_fixture_loads_with_lines_and_defaults() -> None:
    spec = load_effect_spec(DATA / "deferred")
    assert spec.name == "deferred" and spec.description == "graph compiler fixture"
    assert spec.path == DATA / "deferred" / "effect.yaml"
    assert spec.camera.fov == 50 and spec.camera.distance == 4 and spec.camera.type == "perspective"
    assert spec.meshes["ball"].generator == "sphere"
    assert spec.meshes["ball"].args == {"segments": (32, 16), "radius": 1.0}
    out = spec.resources["output"]
    assert out.implicit and out.kind == "2d" and out.format == "rgba8" and out.size == SizeSpec(1.0)
    assert spec.resources["gdepth"].is_depth and spec.resources["debug"].size == SizeSpec(0.5)
    gbuffer, lighting, debug, tonemap = spec.passes
    assert gbuffer.draw == DrawSpec("meshes", ("ball",)) and gbuffer.cull == "back"
    assert gbuffer.color_writes == ("albedo", "normal") and gbuffer.depth_write == "gdepth"
    assert gbuffer.writes == ("albedo", "normal", "gdepth")
    assert lighting.reads == (("u_albedo", "albedo"), ("u_normal", "normal"), ("u_depth", "gdepth"))
    assert [p.line for p in spec.passes] == [15, 21, 25, 29]
    assert lighting.line_of("reads.u_normal") == 23
    assert gbuffer.clear is None and gbuffer.blend is None and gbuffer.depth.test is None
    assert debug.vertex is None and tonemap.draw == DrawSpec()


def test_size_resolve_and_byte_size() -> None:
    assert SizeSpec(0.5).resolve((101, 50)) == (50, 25)
    assert SizeSpec(0.001).resolve((640, 480)) == (1, 1)
    assert SizeSpec(None, (96, 96)).resolve((640, 480)) == (96, 96)
    assert ResourceSpec("a", format="rgba16f").byte_size((4, 2)) == 4 * 2 * 8
    assert ResourceSpec("c", kind="cube", size=SizeSpec(None, (8, 8))).byte_size((1, 1)) == 6 * 64 * 4
    mips = ResourceSpec("m", format="r8", size=SizeSpec(None, (4, 4)), mipmaps=True)
    assert mips.byte_size((1, 1)) == 16 + 4 + 1
    vol = ResourceSpec("v", kind="3d", format="r32f", size=SizeSpec(None, (4, 4, 2)), layers=2)
    assert vol.byte_size((1, 1)) == 4 * 4 * 2 * 4 and vol.is_float


def test_blend_presets_follow_gl_equations() -> None:
    assert BLEND_PRESETS["subtract"] == BlendSpec("one", "one", "subtract", "one", "one", "subtract")
    assert BLEND_PRESETS["reverse_subtract"].op == "reverse_subtract"
    assert BLEND_PRESETS["alpha"].src == "src_alpha" and BLEND_PRESETS["alpha"].src_alpha == "one"
    assert BLEND_PRESETS["premultiplied"].dst == "one_minus_src_alpha"
    assert set(BLEND_PRESETS) == {"add", "subtract", "reverse_subtract", "alpha", "premultiplied", "min",
                                  "max"}  # fmt: skip


def test_every_pass_key_parses(tmp_path: Path) -> None:
    spec = load_effect_spec(write_effect(tmp_path, """
        defines: {QUALITY: 2, FAST: true, NAME: abc}
        resources:
          env:   {kind: cube, format: rgba16f, size: 64, mipmaps: true}
          arr:   {kind: 2d_array, size: [32, 16], layers: 4}
          vol:   {kind: 3d, format: r32f, size: [8, 8, 4]}
          shadow: {kind: depth, format: depth32f, size: [300, 200], compare: less_equal}
          plain_depth: {kind: depth}
          ramp:  {generator: ramp, args: {thin: [1, 0.75, 0.55]}}
          prev:  {format: rgba16f, persistent: true, clear: [0, 0, 0, 1]}
        passes:
          - name: sky
            fragment: sky.frag
            geometry: sky.geom
            writes: [env]
            faces: all
            cube_origin: [0, 1, 0]
            cube_near: 0.1
            cube_far: 50
          - name: main
            vertex: main.vert
            fragment: main.frag
            defines: {METHOD_B: 1}
            reads: {u_env: env, u_ramp: ramp}
            clear: {color: [0.1, 0.2, 0.3, 1]}
            blend: {src: src_alpha, dst: one_minus_src_alpha}
            depth: {test: false, func: less_equal, write: false}
            polygon_offset: [1.0, 2.0]
            color_mask: [true, true, true, false]
            viewport: [0, 0, 16, 16]
            layer: 2
            repeat: 3
            enabled_by: showMain
          - {name: add, fragment: main.frag, blend: add, clear: false, faces: [0, 4]}
          - {name: once, fragment: main.frag, clear: true}
    """))
    assert spec.defines == (("QUALITY", "2"), ("FAST", "1"), ("NAME", "abc"))
    env, arr, vol = spec.resources["env"], spec.resources["arr"], spec.resources["vol"]
    assert env.size == SizeSpec(None, (64, 64)) and env.mipmaps and env.is_cube
    assert arr.layers == 4 and vol.layers == 4 and vol.size.absolute == (8, 8, 4)
    assert arr.format == "rgba8" and spec.resources["shadow"].format == "depth32f"
    assert spec.resources["shadow"].compare == "less_equal"
    assert spec.resources["plain_depth"].format == "depth24"
    assert spec.resources["ramp"].is_input and spec.resources["ramp"].args == {"thin": (1, 0.75, 0.55)}
    assert spec.resources["prev"].initial_clear == (0, 0, 0, 1)
    sky, main, add, once = spec.passes
    assert sky.faces == (0, 1, 2, 3, 4, 5) and sky.cube_origin == (0, 1, 0) and sky.cube_far == 50
    assert sky.geometry == "sky.geom"
    assert main.defines == (("METHOD_B", "1"),) and main.color_writes == ("output",)
    assert main.clear == ClearSpec((0.1, 0.2, 0.3, 1.0), None)
    over = "one_minus_src_alpha"
    assert main.blend == BlendSpec("src_alpha", over, "add", "src_alpha", over)
    assert (main.depth.test, main.depth.func, main.depth.write) == (False, "less_equal", False)
    assert main.polygon_offset == (1.0, 2.0) and main.color_mask == (True, True, True, False)
    assert main.viewport == (0, 0, 16, 16) and main.layer == 2 and main.repeat == 3
    assert main.enabled_by == "showMain"
    assert add.blend == BLEND_PRESETS["add"] and add.clear == ClearSpec(None, None) and add.faces == (0, 4)
    assert once.clear == ClearSpec((0, 0, 0, 0), 1.0)


def test_unknown_keys_name_the_closest_valid_key_and_line(tmp_path: Path) -> None:
    errors = load_errors(tmp_path, """
        resources:
          thick: {formt: rg16f}
        passes:
          - name: a
            fragmnet: a.frag
            writes: [thick]
          - name: b
            fragment: b.frag
            reeds: {u_t: thick}
    """)
    text = [str(e) for e in errors]
    assert any(":3: error: unknown key 'formt' in resource 'thick' (did you mean 'format'?)" in t
               for t in text)  # fmt: skip
    assert any(":6: error: unknown key 'fragmnet' in pass 'a' (did you mean 'fragment'?)" in t for t in text)
    assert any(":5: error: pass 'a': 'fragment' is required" in t for t in text)
    assert any(":10: error: unknown key 'reeds' in pass 'b' (did you mean 'reads'?)" in t for t in text)
    assert [e.line for e in errors] == sorted(e.line or 0 for e in errors)


def test_every_load_problem_is_reported_at_once(tmp_path: Path) -> None:
    errors = load_errors(tmp_path, """
        camera: {type: fisheye, near: 10, far: 1}
        meshes:
          ball: {generator: spere}
        resources:
          a: {kind: 4d}
          b: {kind: depth, format: rgba8}
          c: {size: 12.5}
          d: {size: 20000}
          e: {kind: cube}
          f: {size: [4, 4, 4]}
          g: {file: missing.jpg, persistent: true}
        passes:
          - name: p
            fragment: p.frag
            cull: sideways
            blend: multiply
            repeat: 0
            draw: ball
            faces: [7]
            writes: {color: [output], depht: z}
    """)
    lines = {e.line for e in errors}
    assert {2, 4, 6, 7, 8, 9, 10, 11, 12, 16, 17, 18, 19, 20, 21} <= lines
    text = "\n".join(str(e) for e in errors)
    for fragment in ("'type' must be one of perspective, orthographic", "'far' (1) must be greater",
                     "did you mean 'sphere'", "'kind' must be one of",
                     "format 'rgba8' does not fit kind 'depth'",
                     "a whole number of pixels", "between 1 and 16384", "cube target needs a square size",
                     "[w, h, d] is only for kind 3d", "file 'missing.jpg' not found",
                     "cannot be persistent", "'cull' must be one of none, back, front",
                     "unknown blend 'multiply'",
                     "'repeat' must be between 1", "did you mean {mesh: ball}", "'faces' must be all",
                     "did you mean 'depth'"):  # fmt: skip
        assert fragment in text, fragment


def test_yaml_syntax_error_becomes_a_graph_error(tmp_path: Path) -> None:
    (tmp_path / "effect.yaml").write_text("passes:\n  - name: [unclosed\n")
    with pytest.raises(GraphError) as info:
        load_effect_spec(tmp_path)
    assert len(info.value.diagnostics) == 1 and info.value.diagnostics[0].line is not None


def test_missing_shader_and_missing_passes(tmp_path: Path) -> None:
    (tmp_path / "effect.yaml").write_text("passes:\n  - {name: a, fragment: nowhere.frag}\n")
    with pytest.raises(GraphError, match=r"effect.yaml:2: error: pass 'a': 'fragment': file 'nowhere.frag'"):
        load_effect_spec(tmp_path / "effect.yaml")
    (tmp_path / "effect.yaml").write_text("name: x\n")
    with pytest.raises(GraphError, match="'passes' is required"):
        load_effect_spec(tmp_path)


def test_declared_output_replaces_the_implicit_one(tmp_path: Path) -> None:
    spec = load_effect_spec(write_effect(tmp_path, """
        output: final
        resources:
          final: {format: rgba16f}
          output: {format: rgba16f, size: 0.5}
        passes:
          - {name: a, fragment: a.frag}
    """))
    assert spec.output == "final" and spec.passes[0].color_writes == ("final",)
    assert not spec.resources["output"].implicit and spec.resources["output"].size == SizeSpec(0.5)
    assert spec.name == tmp_path.name


def test_diagnostic_and_error_formatting() -> None:
    d = GraphDiagnostic("fx/effect.yaml", 12, "bad thing", ("a",))
    assert str(d) == "fx/effect.yaml:12: error: bad thing"
    warning = GraphDiagnostic("fx/effect.yaml", None, "hm", severity="warning")
    assert str(warning) == "fx/effect.yaml: warning: hm"
    err = GraphError([d, GraphDiagnostic("p", 3, "other")])
    assert str(err) == "fx/effect.yaml:12: error: bad thing\np:3: error: other"


def test_draw_instances_is_a_count_of_copies_checked_with_its_line(tmp_path: Path) -> None:
    head = """\
        name: inst
        meshes: {ball: {generator: sphere}}
        passes:
          - name: p
            vertex: v.vert
            fragment: f.frag
        """
    spec = load_effect_spec(write_effect(tmp_path / "ok", head + "    draw: {mesh: ball, instances: 3}\n"))
    assert spec.passes[0].draw == DrawSpec("meshes", ("ball",), 3)
    spec = load_effect_spec(write_effect(tmp_path / "one", head + "    draw: {meshes: [ball]}\n"))
    assert spec.passes[0].draw.instances == 1
    for i, (bad, words) in enumerate([("0", "between 1 and 65536, not 0"), ("70000", "not 70000"),
                                      ("2.5", "whole number"), ("true", "whole number"),
                                      ("three", "whole number")]):  # fmt: skip
        errors = load_errors(tmp_path / f"bad{i}", head + f"    draw: {{mesh: ball,\n           instances: {bad}}}\n")
        assert len(errors) == 1 and errors[0].line == 8, errors
        assert "'instances'" in errors[0].message and words in errors[0].message, errors[0].message
    errors = load_errors(tmp_path / "nomesh", head + "    draw: {instances: 3}\n")
    assert errors and errors[0].line == 7 and "'draw' must be" in errors[-1].message
