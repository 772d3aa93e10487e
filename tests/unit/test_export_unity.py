"""Unity export: the .mat loads in unityparser (a real Unity YAML parser) with the preset's values,
the ShaderLab Properties block translates the annotations, and .mat -> preset gives them back."""

from __future__ import annotations

import re
import tempfile
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from unityparser import UnityDocument

from fxlab.effects import Effect
from fxlab.export.common import ExportError, ExportJob, flat, prepare, slot_file
from fxlab.export.unity import export_unity, guid_for
from fxlab.export.unity_import import read_mat
from tests.unit.test_export_common import (
    every_kind_effect,
    random_values,
    shipped_effect,
    shipped_job,
    shipped_presets,
)

TAGS = "%YAML 1.1\n%TAG !u! tag:unity3d.com,2011:\n"
UNHELD = {"rot2", "rot3", "xform", "skew", "weights", "points", "ids"}


def _export(job: ExportJob, folder: Path) -> tuple[Path, Any]:
    result = export_unity(job, folder)
    mat = folder / f"{job.stem}.mat"
    return mat, result


def _material(mat: Path) -> Any:
    doc = UnityDocument.load_yaml(str(mat))
    assert len(doc.entries) == 1
    entry = doc.entry
    assert type(entry).__name__ == "Material" and entry.anchor == "2100000"
    return entry


def _saved(entry: Any) -> dict[str, dict[str, Any]]:
    props = entry.m_SavedProperties
    assert str(props["serializedVersion"]) == "3"
    out: dict[str, dict[str, Any]] = {}
    for key in ("m_TexEnvs", "m_Ints", "m_Floats", "m_Colors"):
        out[key] = {k: v for item in props[key] for k, v in item.items()}
    return out


@pytest.mark.parametrize(("effect", "preset"), shipped_presets())
def test_shipped_materials_load_in_unityparser_with_the_preset_values(
    tmp_path: Path, effect: str, preset: str | None
) -> None:
    job = shipped_job(effect, preset)
    mat, result = _export(job, tmp_path / job.stem)
    saved = _saved(_material(mat))
    held = {n for store in saved.values() for n in store}
    reported = {u.split(" ", 1)[0] for u in result.unsupported if not u.startswith("pass '")}
    assert held | reported == {p.name for p in job.effect.params}, "every parameter is held or reported"
    for p in job.effect.params:
        if p.name in reported:
            continue
        value = job.values[p.name]
        if p.glsl.is_sampler:  # the value's file, or the file the graph binds to the sampler
            tex, path = saved["m_TexEnvs"][p.name]["m_Texture"], slot_file(job.effect, p, value)
            assert (str(tex["fileID"]) == "0") == (path is None)
            if path is not None:
                assert str(tex["guid"]) == guid_for("texture", path)
                assert (mat.parent / f"{path}.meta").is_file() and (mat.parent / path).is_file()
            continue
        if p.name in saved["m_Colors"]:
            c = saved["m_Colors"][p.name]
            got = [float(c[k]) for k in "rgba"][: p.glsl.components]
        else:
            store = saved["m_Floats"] if p.name in saved["m_Floats"] else saved["m_Ints"]
            got = [float(store[p.name])]
        assert got == [float(x) for x in flat(value)], p.name


def test_shaderlab_properties_translate_every_annotation(tmp_path: Path) -> None:
    effect = every_kind_effect(tmp_path / "k")
    job = prepare(effect, {"on": True, "tint": [0.5, 0.5, 0.5]}, "p")
    _, result = _export(job, tmp_path / "out")
    shader = (tmp_path / "out" / "k.shader").read_text()
    block = shader.split("    Properties\n", 1)[1].split("    // URP render pipeline", 1)[0]
    expected = [
        '[Header(Look)]',
        'gain ("Gain", Range(0.0, 1.0)) = 0.5',
        '[PowerSlider(5.51)] spec ("Spec \'exp\'", Range(2.0, 4000.0)) = 64.0',
        'soft ("Soft", Float) = 2.0  // No range: inferred 0..4',
        '[Header(Counts)]',
        '[IntRange] steps ("Steps", Range(1, 16)) = 4',
        'count ("Count", Int) = 3',
        'seed ("Seed", Int) = 7',
        '[Enum(Off, 0, Soft light, 1, Hard, 2)] mode ("Mode", Float) = 1',
        '[Toggle] on ("On", Float) = 1',
        'offset ("Offset", Vector) = (0.1, -0.2, 0, 0)',
        'tint ("Tint", Color) = (0.2, 0.4, 0.6, 1.0)',
        '[HDR] glow ("Glow", Color) = (2.0, 1.5, 1.0, 1.0)',
        'cells ("Cells", Vector) = (3, -4, 0, 0)',
        'flags ("Flags", Vector) = (1, 0, 0, 0)',
        'ramp ("Ramp", 2D) = "white" {}',
        'env ("Env", Cube) = "" {}',
        'noiseMap ("Noise Map", 2D) = "white" {}  // bound to a resource by the graph: a slot with no file',
        '[HideInInspector] hiddenScale ("Hidden Scale", Float) = 1.0',
    ]
    lines = [ln.strip() for ln in block.splitlines()]
    for want in expected:
        assert want in lines, want
    property_line = re.compile(r'^(\[[^\]]+\] )*\w+ \("[^"]*", (Float|Int|Color|Vector|2D|Cube|3D|2DArray|'
                               r'Range\([-\d.e]+, [-\d.e]+\))\) = \S.*$')  # fmt: skip
    for ln in lines:
        if ln and not ln.startswith(("//", "{", "}", "[Header(")):
            assert property_line.match(ln), ln
    for name in UNHELD:
        assert f"// not expressible in a Unity material: {name} (" in block
    assert {u.split(" ", 1)[0] for u in result.unsupported if not u.startswith("pass '")} == UNHELD
    assert all("Material.Set" in u for u in result.unsupported if not u.startswith("pass '"))
    entry = _material(tmp_path / "out" / "k_p.mat")
    assert list(entry.m_ValidKeywords) == ["ON_ON"]
    assert not UNHELD & {n for store in _saved(entry).values() for n in store}


def test_values_a_slot_cannot_hold_are_reported_not_rounded(tmp_path: Path) -> None:
    effect = every_kind_effect(tmp_path / "k")
    job = prepare(effect, {"seed": 2**32 - 1, "cells": [2**25, 1]}, "p")
    mat, result = _export(job, tmp_path / "out")
    problems = {u.split(" ", 1)[0]: u for u in result.unsupported}
    assert "largest Unity Int" in problems["seed"] and "2^24" in problems["cells"]
    saved = _saved(_material(mat))
    assert "seed" not in saved["m_Ints"] and "cells" not in saved["m_Colors"]
    back = read_mat(mat, effect)
    assert "seed" not in back.values and any("seed" in w for w in back.warnings)


def test_textures_travel_with_meta_files_and_come_back_by_guid(tmp_path: Path) -> None:
    effect = every_kind_effect(tmp_path / "k")
    mat, _ = _export(prepare(effect, {}, "p"), tmp_path / "out")
    meta = (tmp_path / "out" / "textures" / "ramp.png.meta").read_text()
    assert f"guid: {guid_for('texture', 'textures/ramp.png')}" in meta
    assert (tmp_path / "out" / "textures" / "ramp.png").read_bytes() == (effect.root / "textures/ramp.png").read_bytes()
    tex = _saved(_material(mat))["m_TexEnvs"]
    assert str(tex["ramp"]["m_Texture"]["guid"]) == guid_for("texture", "textures/ramp.png")
    assert str(tex["noiseMap"]["m_Texture"]["fileID"]) == "0"
    assert str(tex["env"]["m_Texture"]["guid"]) == guid_for("texture", "textures/env.png")
    assert str(tex["photoMap"]["m_Texture"]["guid"]) == guid_for("texture", "textures/ramp.png")  # graph-bound
    assert read_mat(mat, effect).values["photoMap"] is None  # ... and fed by the graph again on import
    assert read_mat(mat, effect).values["ramp"] == "textures/ramp.png"
    (tmp_path / "out" / "textures" / "ramp.png.meta").unlink()
    back = read_mat(mat, effect)
    assert "ramp" not in back.values and any("ramp" in w and "GUID" in w for w in back.warnings)


def _round_trip(effect: Effect, values: dict[str, Any]) -> None:
    job = prepare(effect, values, "p")
    with tempfile.TemporaryDirectory() as tmp:
        mat, result = _export(job, Path(tmp) / "out")
        back = read_mat(mat, effect)
    reported = {u.split(" ", 1)[0] for u in result.unsupported if not u.startswith("pass '")}
    expected = {k: v for k, v in job.values.items() if k not in reported}
    assert back.values == expected


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.data())
def test_mat_round_trip_of_random_in_range_values_for_every_shipped_effect(data: st.DataObject) -> None:
    name, _ = data.draw(st.sampled_from(shipped_presets()))
    effect = shipped_effect(name)
    _round_trip(effect, data.draw(random_values(effect)))


def test_mat_round_trip_of_every_kind(tmp_path: Path) -> None:
    effect = every_kind_effect(tmp_path / "k")

    @settings(max_examples=25, deadline=None)
    @given(random_values(effect))
    def check(values: dict[str, Any]) -> None:
        _round_trip(effect, values)

    check()


def _edit(mat: Path, old: str, new: str) -> None:
    text = mat.read_text()
    assert old in text
    mat.write_text(text.replace(old, new))


def test_import_refuses_out_of_range_and_bad_toggles_by_key(tmp_path: Path) -> None:
    effect = every_kind_effect(tmp_path / "k")
    mat, _ = _export(prepare(effect, {}, "p"), tmp_path / "out")
    _edit(mat, "- gain: 0.5", "- gain: 1.75")
    with pytest.raises(ExportError, match="'gain': 1.75 is above the maximum 1.0"):
        read_mat(mat, effect)
    _edit(mat, "- gain: 1.75", "- gain: 0.5")
    _edit(mat, "- on: 1", "- on: 0.5")
    with pytest.raises(ExportError, match="'on': a toggle must be 0 or 1"):
        read_mat(mat, effect)
    _edit(mat, "- on: 0.5", "- on: 1")
    _edit(mat, "- steps: 4", "- steps: 4.5")
    with pytest.raises(ExportError, match="'steps': .*whole number"):
        read_mat(mat, effect)


def test_import_reads_unity_edits_and_reports_stale_properties(tmp_path: Path) -> None:
    effect = every_kind_effect(tmp_path / "k")
    mat, _ = _export(prepare(effect, {}, "p"), tmp_path / "out")
    _edit(mat, "- gain: 0.5", "- gain: 0.25\n    - _Glossiness: 0.5")
    _edit(mat, "- count: 3", "- count: 5")
    back = read_mat(mat, effect)
    assert back.values["gain"] == 0.25 and back.values["count"] == 5
    assert any("_Glossiness" in w for w in back.warnings)
    assert any("cannot hold" in w and "xform" in w for w in back.warnings)


@pytest.mark.parametrize(
    ("text", "words"),
    [
        (f"{TAGS}--- !u!21 &1\nMaterial: [unclosed\n", "not a Unity YAML file"),
        (f"{TAGS}--- !u!1 &1\nGameObject: {{m_Name: x}}\n", "no Material object"),
        ("a: &x 1\nb: *x\n", "aliases"),
        ("Material:\n  m_SavedProperties:\n    m_Floats:\n      data: {first: {name: a}, second: 1}\n",
         "serializedVersion 3"),
    ],
)
def test_import_refuses_files_that_are_not_materials(tmp_path: Path, text: str, words: str) -> None:
    effect = every_kind_effect(tmp_path / "k")
    path = tmp_path / "bad.mat"
    path.write_text(text)
    with pytest.raises(ExportError) as exc:
        read_mat(path, effect)
    assert words in str(exc.value)
