"""glTF export: every shipped preset with a glTF table becomes a material that the Khronos glTF
validator passes, that pygltflib (a real glTF parser) reads back to the table's values, whose mesh
trimesh loads, and whose stored preset `fxlab import` gives back exactly."""

from __future__ import annotations

import json
import math
import os
import shutil
import subprocess
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import trimesh
from pygltflib import GLTF2

from fxlab.export.common import ExportError, ExportJob, prepare
from fxlab.export.gltf import PREVIEW_SEGMENTS, expected_values, export_gltf
from fxlab.export.gltf_import import material_value, read_gltf
from fxlab.export.gltf_map import MAPPINGS, NO_MAPPING, blinn_roughness, evaluate, schlick_ior
from fxlab.presets.model import load_preset
from fxlab.presets.store import list_presets
from fxlab.scene.shapes import sphere
from tests.unit.test_export_cli import fxlab
from tests.unit.test_export_common import shipped_effect, shipped_presets

ROOT = Path(__file__).resolve().parents[2]
VALIDATOR = ROOT / ".venv" / "node" / "node_modules"
MAPPED = [(e, p) for e, p in shipped_presets() if e in MAPPINGS]


@cache
def _job(effect: str, preset: str | None) -> ExportJob:
    """shipped_job on the effect loaded once (loading dominates these tests' time)."""
    loaded = shipped_effect(effect)
    if preset is None:
        return prepare(loaded, {}, "defaults")
    path = list_presets(loaded.name, loaded.root, loaded.preset_roots)[preset]
    values, _ = load_preset(path, loaded.params, loaded.name, strict=True)
    return prepare(loaded, values.values, preset, values.description)


def _export(effect: str, preset: str | None, folder: Path) -> tuple[Path, Any]:
    job = _job(effect, preset)
    result = export_gltf(job, folder)
    return folder / f"{job.stem}.gltf", result


@cache
def _validator_ready() -> None:
    if shutil.which("node") is None or not (VALIDATOR / "gltf-validator").is_dir():
        pytest.fail("the Khronos glTF validator is missing: run tools/setup.sh (needs node and npm)")


def validate(paths: list[Path]) -> list[dict[str, Any]]:
    """The Khronos validator's reports on the files (one node process for all)."""
    _validator_ready()
    done = subprocess.run(["node", str(ROOT / "tools" / "gltf_validate.js"), *map(str, paths)], capture_output=True,
                          text=True, env={**os.environ, "NODE_PATH": str(VALIDATOR)}, timeout=120)  # fmt: skip
    assert done.returncode == 0, done.stderr
    reports: list[dict[str, Any]] = json.loads(done.stdout)
    assert len(reports) == len(paths)
    return reports


def test_every_shipped_effect_has_a_table_or_a_reason() -> None:
    from fxlab.effects import list_effects

    names = set(list_effects())
    assert names == set(MAPPINGS) | set(NO_MAPPING)


@pytest.mark.parametrize("effect", sorted(MAPPINGS))
def test_each_table_names_only_parameters_of_its_effect(effect: str) -> None:
    params = {p.name for p in shipped_effect(effect).params}
    mapping = MAPPINGS[effect]
    assert mapping.used() <= params, mapping.used() - params
    stray = set(mapping.unmapped) - params
    assert not stray or effect == "suit", stray  # suit lists its tone chain's names whatever the chain holds
    assert mapping.factors, "a table maps at least one value"


def test_the_khronos_validator_passes_every_effect_without_errors_warnings_or_infos(tmp_path: Path) -> None:
    paths = [_export(effect, None, tmp_path / effect)[0] for effect in sorted(MAPPINGS)]
    for path, report in zip(paths, validate(paths), strict=True):
        issues = report["issues"]
        assert (issues["numErrors"], issues["numWarnings"], issues["numInfos"]) == (0, 0, 0), (path, issues)
        used = json.loads(path.read_text()).get("extensionsUsed", [])
        assert report["info"].get("extensionsUsed", []) == used, path


def test_the_validator_catches_a_broken_export(tmp_path: Path) -> None:
    path, _ = _export("suit", None, tmp_path / "s")
    doc = json.loads(path.read_text())
    doc["materials"][0]["extensions"]["KHR_materials_clearcoat"]["clearcoatFactor"] = 1.5
    doc["buffers"][0]["byteLength"] += 4
    path.write_text(json.dumps(doc))
    (issues,) = (r["issues"] for r in validate([path]))
    codes = {m["code"] for m in issues["messages"]}
    assert {"VALUE_NOT_IN_RANGE", "BUFFER_BYTE_LENGTH_MISMATCH"} <= codes, codes


@pytest.mark.parametrize(("effect", "preset"), MAPPED)
def test_pygltflib_reads_back_the_table_values_and_import_gives_the_preset(
    tmp_path: Path, effect: str, preset: str | None
) -> None:
    job = _job(effect, preset)
    path, result = _export(effect, preset, tmp_path / job.stem)
    doc = GLTF2().load(str(path))
    assert doc is not None and len(doc.materials) == 1
    material = doc.materials[0]
    want = expected_values(job)
    for target, value in want.items():
        assert material_value(material, target) == value, target
    for ext in {t.split(".")[0] for t in want if t.startswith("KHR_")}:
        assert ext in doc.extensionsUsed
    assert (tmp_path / job.stem / doc.buffers[0].uri).stat().st_size == doc.buffers[0].byteLength
    for image in doc.images:
        assert (tmp_path / job.stem / image.uri).is_file()
    fx = material.extras["fxlab"]
    used = MAPPINGS[effect].used()
    assert set(fx["unmapped"]) == {p.name for p in job.params() if p.name not in used}
    assert all(any(n in w for w in result.unsupported) for n in fx["unmapped"])
    back = read_gltf(path, job.effect)
    assert back.values == dict(job.values)
    assert back.warnings == []


def test_lookdev_values_follow_the_documented_formulas(tmp_path: Path) -> None:
    job = _job("lookdev", "porcelain")
    doc = GLTF2().load(str(_export("lookdev", "porcelain", tmp_path / "p")[0]))
    m = doc.materials[0]
    v = job.values
    n = v["specExponent"]
    assert isinstance(n, float)
    r = m.pbrMetallicRoughness.roughnessFactor
    assert math.isclose(r**4, 2.0 / (n + 2.0), rel_tol=1e-12)
    ior = m.extensions["KHR_materials_ior"]["ior"]
    assert math.isclose(((ior - 1) / (ior + 1)) ** 2, v["rimBias"], rel_tol=1e-12)  # F0 of the ior
    assert m.pbrMetallicRoughness.baseColorFactor == [*v["baseColor"], 1.0]  # type: ignore[misc]
    assert m.pbrMetallicRoughness.metallicFactor == 0.0
    spec = m.extensions["KHR_materials_specular"]["specularColorFactor"]
    assert spec == [c * v["specStrength"] for c in v["specColor"]]  # type: ignore[operator, union-attr]
    tex = m.pbrMetallicRoughness.baseColorTexture
    s = v["mapScale"]
    assert tex.extensions["KHR_texture_transform"] == {"offset": [0.0, 1.0 - s], "scale": [s, s]}  # type: ignore[operator]
    assert doc.images[tex.index].uri == "textures/checker.png"


def test_suit_maps_its_layers_onto_sheen_clearcoat_and_normal_maps(tmp_path: Path) -> None:
    job = _job("suit", None)
    doc = GLTF2().load(str(_export("suit", None, tmp_path / "s")[0]))
    m = doc.materials[0]
    assert set(doc.extensionsUsed) >= {"KHR_materials_sheen", "KHR_materials_clearcoat", "KHR_materials_ior",
                                       "KHR_materials_specular", "KHR_texture_transform"}  # fmt: skip
    coat = m.extensions["KHR_materials_clearcoat"]
    assert coat["clearcoatFactor"] == job.values["layerRatio"]
    assert coat["clearcoatRoughnessFactor"] == blinn_roughness(job.values["spec2Exponent"])
    assert coat["clearcoatNormalTexture"]["scale"] == job.values["layer2Bump"]
    assert m.normalTexture.scale == job.values["bumpStrength"]
    images = {t.name: doc.images[t.source].uri for t in doc.textures}
    assert images == {"colorMap": "textures/color.png", "normalMap": "textures/normal.png",
                      "specColorMap": "textures/spec_color.png", "ratioMap": "textures/layer2_ratio.png"}  # fmt: skip
    assert doc.textures[coat["clearcoatTexture"]["index"]].name == "ratioMap"


def test_the_mesh_is_the_preview_sphere_with_fxlabs_uvs(tmp_path: Path) -> None:
    path, _ = _export("suit", None, tmp_path / "s")
    scene = trimesh.load(str(path), force="scene", process=False)
    (mesh,) = scene.geometry.values()
    ref = sphere(1.0, *PREVIEW_SEGMENTS)
    np.testing.assert_array_equal(np.asarray(mesh.vertices, np.float32), ref.positions)
    np.testing.assert_array_equal(np.asarray(mesh.faces), ref.indices.astype(np.int64))
    # trimesh turns glTF's top-left uv origin back into the bottom-left one fxlab and GL use: the
    # written v is 1 - v, so trimesh sees fxlab's uvs again
    uv = np.asarray(mesh.visual.uv, np.float32)
    np.testing.assert_allclose(uv, ref.uvs, atol=1e-7)


def test_values_outside_gltf_ranges_are_clamped_with_a_note() -> None:
    effect = shipped_effect("suit")
    job = prepare(effect, {"diffuseAmount": 2.0, "baseColor": [0.6, 0.2, 0.1]})
    values, notes = evaluate(MAPPINGS["suit"], job.values)
    assert values["pbrMetallicRoughness.baseColorFactor"] == [1.0, 0.4, 0.2, 1.0]
    assert any("baseColorFactor" in n and "clamped" in n for n in notes)


@pytest.mark.parametrize("f0", [0.02, 0.04, 0.05, 0.15, 0.5])
def test_schlick_ior_gives_back_its_f0(f0: float) -> None:
    n = schlick_ior(f0)
    assert math.isclose(((n - 1) / (n + 1)) ** 2, f0, rel_tol=1e-12)


def test_an_edited_factor_is_reported_on_import_and_the_stored_values_win(tmp_path: Path) -> None:
    path, _ = _export("lookdev", None, tmp_path / "l")
    doc = json.loads(path.read_text())
    doc["materials"][0]["pbrMetallicRoughness"]["roughnessFactor"] = 0.9
    path.write_text(json.dumps(doc))
    back = read_gltf(path, shipped_effect("lookdev"))
    assert back.values["specExponent"] == _job("lookdev", None).values["specExponent"]
    assert len(back.warnings) == 1 and "roughnessFactor is 0.9" in back.warnings[0]


def test_import_refuses_a_file_of_another_effect_or_not_gltf(tmp_path: Path) -> None:
    path, _ = _export("lookdev", None, tmp_path / "l")
    with pytest.raises(ExportError, match="exported from effect 'lookdev', not 'suit'"):
        read_gltf(path, shipped_effect("suit"))
    bad = tmp_path / "bad.gltf"
    bad.write_text("{not json")
    with pytest.raises(ExportError, match="not a glTF JSON file"):
        read_gltf(bad, shipped_effect("lookdev"))


def test_cli_round_trip_and_refusal(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "g"
    done = fxlab(capsys, "export", "lookdev", "--preset", "porcelain", "--to", "gltf", "--out", str(out))
    assert done.returncode == 0, done.stderr
    assert "warning: not expressible in gltf, not exported: rimPower" in done.stderr
    preset = tmp_path / "back.yaml"
    done = fxlab(capsys, "import", str(out / "lookdev_porcelain.gltf"), "--effect", "lookdev", "--out", str(preset))
    assert done.returncode == 0, done.stderr
    assert "specExponent" in preset.read_text()
    refused = tmp_path / "f"
    done = fxlab(capsys, "export", "focus", "--to", "gltf", "--out", str(refused))
    assert done.returncode == 2
    assert "cannot be exported to glTF: a depth-of-field post-process" in done.stderr
    assert "Traceback" not in done.stderr and not refused.exists()
