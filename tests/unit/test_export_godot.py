"""Godot export: the .tres loads in godot-parser (a real Godot resource parser) with the preset's
values, the uniform block translates the annotations, and .tres -> preset gives them back."""

from __future__ import annotations

import tempfile
import warnings
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fxlab.effects import Effect
from fxlab.export.common import ExportError, ExportJob, flat, prepare, slot_file
from fxlab.export.godot import export_godot
from fxlab.export.godot_import import parse_tres, read_tres
from tests.unit.test_export_common import (
    every_kind_effect,
    random_values,
    shipped_effect,
    shipped_job,
    shipped_presets,
)

with warnings.catch_warnings():  # godot-parser builds its grammar with deprecated pyparsing names
    warnings.simplefilter("ignore", DeprecationWarning)
    import godot_parser

# godot-parser calls pyparsing with argument names pyparsing has deprecated; not ours to fix
pytestmark = pytest.mark.filterwarnings("ignore:.*argument is deprecated:DeprecationWarning")


def _export(job: ExportJob, folder: Path) -> tuple[Path, Any]:
    result = export_godot(job, folder)
    return folder / f"{job.stem}.tres", result


def _resource(tres: Path) -> tuple[dict[str, Any], dict[str, Any]]:
    """(shader parameters, ext_resources by id) as godot-parser reads them."""
    gd = godot_parser.load(str(tres))
    sections = gd.get_sections()
    assert sections[0].header.name == "gd_resource"
    assert sections[0].header["type"] == "ShaderMaterial"
    assert sections[0].header["load_steps"] == 1 + sum(1 for s in sections if s.header.name == "ext_resource")
    ext = {s.header["id"]: s.header for s in sections if s.header.name == "ext_resource"}
    res = next(s for s in sections if s.header.name == "resource")
    prefix = "shader_parameter/"
    params = {k.removeprefix(prefix): v for k, v in res.properties.items() if k.startswith(prefix)}
    assert res["shader"].args[0] in ext and ext[res["shader"].args[0]]["type"] == "Shader"
    return params, ext


def _numbers(v: Any) -> list[float]:
    if isinstance(v, godot_parser.GDObject):
        return [float(a) for a in v.args]
    if isinstance(v, bool):
        return [float(v)]
    return [float(v)]


@pytest.mark.parametrize(("effect", "preset"), shipped_presets())
def test_shipped_materials_load_in_godot_parser_with_the_preset_values(
    tmp_path: Path, effect: str, preset: str | None
) -> None:
    job = shipped_job(effect, preset)
    tres, result = _export(job, tmp_path / job.stem)
    params, ext = _resource(tres)
    reported = {u.split(" ", 1)[0] for u in result.unsupported if not u.startswith("pass '")}
    assert set(params) | reported == {p.name for p in job.effect.params}
    for p in job.effect.params:
        if p.name in reported:
            continue
        value, got = job.values[p.name], params[p.name]
        if p.glsl.is_sampler:  # the value's file, or the file the graph binds to the sampler
            path = slot_file(job.effect, p, value)
            if path is None:
                assert got is None
            else:
                assert ext[got.args[0]]["path"] == f"res://{job.stem}/{path}"
                assert (tmp_path / job.stem / path).is_file()
            continue
        expected = [float(x) for x in flat(value)]
        assert _numbers(got)[: len(expected)] == expected, p.name


def test_uniform_block_translates_every_annotation(tmp_path: Path) -> None:
    effect = every_kind_effect(tmp_path / "k")
    _, result = _export(prepare(effect, {}, "p"), tmp_path / "out")
    shader = (tmp_path / "out" / "k.gdshader").read_text()
    lines = [ln.strip() for ln in shader.splitlines()]
    for want in [
        "shader_type canvas_item;",
        "group_uniforms Look;",
        "uniform float gain : hint_range(0.0, 1.0, 0.05) = 0.5;",
        "uniform float spec : hint_range(2.0, 4000.0) = 64.0;",
        "uniform int steps : hint_range(1, 16, 1) = 4;",
        'uniform int mode : hint_enum("Off", "Soft light", "Hard") = 1;',
        "uniform vec3 tint : source_color = vec3(0.2, 0.4, 0.6);",
        "uniform vec4 glow = vec4(2.0, 1.5, 1.0, 1.0);",  # HDR: no source_color
        "uniform uvec3 mask = uvec3(1u, 2u, 3u);",
        "uniform mat3 rot3 = mat3(0.9, 0.1, 0.0, -0.1, 0.9, 0.0, 0.0, 0.0, 1.0);",
        "uniform float weights[3];",
        "uniform sampler2D ramp : repeat_enable, filter_linear_mipmap;",
        "uniform samplerCube env;",
        "uniform sampler2D noiseMap : repeat_enable, filter_linear_mipmap;",
        "group_uniforms;",
    ]:
        assert any(ln.startswith(want) for ln in lines), want
    assert lines.count("group_uniforms Look;") == 1
    assert {u.split(" ", 1)[0] for u in result.unsupported if not u.startswith("pass '")} == {"flags", "skew"}
    notes = "\n".join(result.notes)
    assert "'spec'" in notes and "log" in notes and "'glow'" in notes and "HDR" in notes


def test_godot_types_for_vectors_matrices_and_arrays(tmp_path: Path) -> None:
    effect = every_kind_effect(tmp_path / "k")
    tres, _ = _export(prepare(effect, {}, "p"), tmp_path / "out")
    params, _ = _resource(tres)
    kinds = {n: v.name for n, v in params.items() if isinstance(v, godot_parser.GDObject)}
    assert kinds["tint"] == "Color" and kinds["glow"] == "Vector4" and kinds["offset"] == "Vector2"
    assert kinds["cells"] == "Vector2i" and kinds["mask"] == "Vector3i"
    assert kinds["rot2"] == "Transform2D" and kinds["rot3"] == "Basis" and kinds["xform"] == "Projection"
    assert kinds["weights"] == "PackedFloat32Array" and kinds["points"] == "PackedVector3Array"
    assert kinds["ids"] == "PackedInt32Array"
    # Basis lists rows: GLSL column 0 (0.9, 0.1, 0) is the first entry of each row
    assert params["rot3"].args == [0.9, -0.1, 0.0, 0.1, 0.9, 0.0, 0.0, 0.0, 1.0]
    assert params["on"] is True and params["mode"] == 1 and params["noiseMap"] is None


def _round_trip(effect: Effect, values: dict[str, Any]) -> None:
    job = prepare(effect, values, "p")
    with tempfile.TemporaryDirectory() as tmp:
        tres, result = _export(job, Path(tmp) / "out")
        _resource(tres)  # godot-parser reads every generated file
        back = read_tres(tres, effect)
    reported = {u.split(" ", 1)[0] for u in result.unsupported if not u.startswith("pass '")}
    assert back.values == {k: v for k, v in job.values.items() if k not in reported}


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.data())
def test_tres_round_trip_of_random_in_range_values_for_every_shipped_effect(data: st.DataObject) -> None:
    name, _ = data.draw(st.sampled_from(shipped_presets()))
    effect = shipped_effect(name)
    _round_trip(effect, data.draw(random_values(effect)))


def test_tres_round_trip_of_every_kind(tmp_path: Path) -> None:
    effect = every_kind_effect(tmp_path / "k")

    @settings(max_examples=25, deadline=None)
    @given(random_values(effect))
    def check(values: dict[str, Any]) -> None:
        _round_trip(effect, values)

    check()


def test_import_refuses_out_of_range_values_naming_key_and_line(tmp_path: Path) -> None:
    effect = every_kind_effect(tmp_path / "k")
    tres, _ = _export(prepare(effect, {}, "p"), tmp_path / "out")
    text = tres.read_text()
    tres.write_text(text.replace("shader_parameter/steps = 4", "shader_parameter/steps = 40"))
    with pytest.raises(ExportError, match="'steps': 40 is above the maximum 16"):
        read_tres(tres, effect)
    tres.write_text(text.replace("shader_parameter/tint = Color(0.2, 0.4, 0.6, 1.0)", "shader_parameter/tint = true"))
    with pytest.raises(ExportError, match="'tint': expected vec3"):
        read_tres(tres, effect)
    tres.write_text(text.replace('ExtResource("2_ramp")', 'ExtResource("9_x")'))
    with pytest.raises(ExportError, match=r"\.tres:\d+: 'ramp': ExtResource\('9_x'\) is not declared"):
        read_tres(tres, effect)


def test_parser_reads_the_godot_value_syntax() -> None:
    text = """; a comment
[gd_resource type="ShaderMaterial" load_steps=2 format=3 uid="uid://abc"]

[resource]
a = Array[float]([1.0, 2.5])
b = {
"k": Vector2(1, -2e-3),
"s": "q\\"uote"
}
c = &"name"
d = [1, [2, 3], null, false]
"""
    sections = parse_tres(text, "x.tres")
    res = sections[1].entries
    assert res["a"].name == "Array" and res["a"].args == ([1.0, 2.5],)
    assert res["b"]["k"].args == (1, -0.002) and res["b"]["s"] == 'q"uote'
    assert res["c"] == "name" and res["d"] == [1, [2, 3], None, False]
    assert sections[1].lines["d"] == 11


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ('[gd_scene format=3]\n[node name="x"]\n', "not a Godot ShaderMaterial"),
        ('[gd_resource type="ShaderMaterial"]\n[resource]\nshader_parameter/gain = inf\n', "not a finite number"),
        ('[gd_resource type="ShaderMaterial"]\n[resource]\nx = Vector2(1, 2\n', "unexpected end"),
        ('[gd_resource type="ShaderMaterial"]\n', "no [resource]"),
        ("x = 1\n", "[section] first"),
    ],
)
def test_import_refuses_files_that_are_not_shader_materials(tmp_path: Path, text: str, words: str) -> None:
    effect = every_kind_effect(tmp_path / "k")
    path = tmp_path / "bad.tres"
    path.write_text(text)
    with pytest.raises(ExportError) as exc:
        read_tres(path, effect)
    assert words in str(exc.value)
