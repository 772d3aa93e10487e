"""JSON export: valid against the schema in docs/export-json-schema.md, and it round-trips exactly.

jsonschema is not a dependency, so the few keywords the documented schema uses ($ref, type,
const, enum, required, properties, additionalProperties, items, anyOf, minimum, minLength,
minItems) are checked by a small validator here, which reads the schema from the doc itself:
the doc cannot drift from what fxlab writes.
"""

from __future__ import annotations

import json
import re
import tempfile
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fxlab.effects import Effect
from fxlab.export.common import ExportError, prepare
from fxlab.export.json_format import export_json, read_json, to_document
from fxlab.params.values import coerce_value
from tests.unit.test_export_common import (
    every_kind_effect,
    random_values,
    shipped_effect,
    shipped_job,
    shipped_presets,
)

DOC = Path(__file__).resolve().parents[2] / "docs" / "export-json-schema.md"
_TYPES: dict[str, Any] = {"object": dict, "array": list, "string": str, "boolean": bool, "null": type(None)}


def documented_schema() -> dict[str, Any]:
    blocks = re.findall(r"```json\n(.*?)```", DOC.read_text(encoding="utf-8"), re.DOTALL)
    assert len(blocks) == 1, "the doc must hold exactly one ```json schema block"
    schema: dict[str, Any] = json.loads(blocks[0])
    return schema


def _is_type(value: Any, name: str) -> bool:
    if name == "integer":
        return isinstance(value, int) and not isinstance(value, bool)
    if name == "number":
        return isinstance(value, int | float) and not isinstance(value, bool)
    return isinstance(value, _TYPES[name])


def validate(value: Any, schema: dict[str, Any], root: dict[str, Any], path: str = "$") -> list[str]:
    """Errors of `value` against `schema` (the subset of JSON Schema the doc uses)."""
    known = {"$schema", "title", "$defs", "$ref", "type", "const", "enum", "required", "properties",
             "additionalProperties", "items", "anyOf", "minimum", "minLength", "minItems"}  # fmt: skip
    assert set(schema) <= known, f"validator does not know {set(schema) - known}"
    if "$ref" in schema:
        target: Any = root
        for part in schema["$ref"].removeprefix("#/").split("/"):
            target = target[part]
        return validate(value, target, root, path)
    errors: list[str] = []
    if "type" in schema:
        names = schema["type"] if isinstance(schema["type"], list) else [schema["type"]]
        if not any(_is_type(value, n) for n in names):
            return [f"{path}: {value!r} is not of type {names}"]
    if "const" in schema and value != schema["const"]:
        errors.append(f"{path}: {value!r} != {schema['const']!r}")
    if "enum" in schema and value not in schema["enum"]:
        errors.append(f"{path}: {value!r} not in enum")
    if "anyOf" in schema and all(validate(value, s, root, path) for s in schema["anyOf"]):
        errors.append(f"{path}: {value!r} matches none of anyOf")
    if "minimum" in schema and isinstance(value, int | float) and value < schema["minimum"]:
        errors.append(f"{path}: {value} < {schema['minimum']}")
    if "minLength" in schema and isinstance(value, str) and len(value) < schema["minLength"]:
        errors.append(f"{path}: too short")
    if isinstance(value, list):
        if len(value) < schema.get("minItems", 0):
            errors.append(f"{path}: fewer than {schema['minItems']} items")
        for i, item in enumerate(value):
            if "items" in schema:
                errors += validate(item, schema["items"], root, f"{path}[{i}]")
    if isinstance(value, dict):
        errors += [f"{path}: missing {k!r}" for k in schema.get("required", []) if k not in value]
        props = schema.get("properties", {})
        for k, v in value.items():
            if k in props:
                errors += validate(v, props[k], root, f"{path}.{k}")
            elif schema.get("additionalProperties") is False:
                errors.append(f"{path}: unexpected key {k!r}")
    return errors


SCHEMA = documented_schema()


def test_the_validator_rejects_what_the_schema_forbids(tmp_path: Path) -> None:
    doc = to_document(prepare(every_kind_effect(tmp_path / "k"), {}, "p"))
    assert validate(doc, SCHEMA, SCHEMA) == []
    broken = json.loads(json.dumps(doc))
    broken["parameters"][0]["widget"] = "knob"
    del broken["parameters"][1]["passes"]
    broken["parameters"][2]["extra"] = 1
    broken["formatVersion"] = 2
    errors = validate(broken, SCHEMA, SCHEMA)
    assert len(errors) == 4, errors


@pytest.mark.parametrize(("effect", "preset"), shipped_presets())
def test_every_shipped_export_matches_the_documented_schema(effect: str, preset: str | None) -> None:
    job = shipped_job(effect, preset)
    doc = json.loads(json.dumps(to_document(job)))
    assert validate(doc, SCHEMA, SCHEMA) == []
    specs = {p.name: p for p in job.effect.params}
    assert [e["name"] for e in doc["parameters"]] == list(specs)
    for entry in doc["parameters"]:  # the per-type shape the schema cannot say
        assert coerce_value(specs[entry["name"]], entry["value"]) == job.values[entry["name"]]


def test_every_kind_exports_with_types_ranges_groups_and_labels(tmp_path: Path) -> None:
    effect = every_kind_effect(tmp_path / "k")
    doc = to_document(prepare(effect, {"mode": 2}, "p", "a look"))
    assert validate(json.loads(json.dumps(doc)), SCHEMA, SCHEMA) == []
    by = {e["name"]: e for e in doc["parameters"]}
    assert by["spec"]["log"] is True and by["spec"]["min"] == 2.0
    assert (by["gain"]["min"], by["gain"]["max"], by["gain"]["step"], by["gain"]["group"]) == (0.0, 1.0, 0.05, "Look")
    assert by["soft"]["softRange"] is True and by["soft"]["tip"] == "No range: inferred 0..4"
    assert (by["mode"]["value"], by["mode"]["choice"]) == (2, "Hard")
    assert by["mode"]["choices"] == ["Off", "Soft light", "Hard"]
    assert by["skew"]["value"] == [[1.0, 0.5, 0.25], [0.125, 1.0, 0.5]]  # columns
    assert by["points"]["value"] == [[1.0, 0.5, 0.25], [0.5, 0.5, 0.5]]
    assert by["spec"]["label"] == 'Spec "exp"'
    assert by["ramp"]["value"] == "textures/ramp.png" and by["noiseMap"]["value"] is None
    assert by["env"]["value"] == "textures/env.png" and by["env"]["type"] == "samplerCube"
    assert doc["groups"] == ["Look", "Parameters", "Counts", "Maps"]
    assert doc["description"] == "a look"


def _round_trip(effect: Effect, values: dict[str, Any]) -> None:
    job = prepare(effect, values, "p")
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "x.json"
        export_json(job, out)
        back = read_json(out, effect)
    assert back.values == dict(job.values)
    assert back.warnings == []


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.data())
def test_json_round_trip_of_random_in_range_values_for_every_shipped_effect(data: st.DataObject) -> None:
    name, _ = data.draw(st.sampled_from(shipped_presets()))
    effect = shipped_effect(name)
    _round_trip(effect, data.draw(random_values(effect)))


def test_json_round_trip_of_every_kind(tmp_path: Path) -> None:
    folder = tmp_path / "k"
    effect = every_kind_effect(folder)

    @settings(max_examples=25, deadline=None)
    @given(random_values(effect))
    def check(values: dict[str, Any]) -> None:
        _round_trip(effect, values)

    check()


def _write(tmp_path: Path, doc: Any) -> Path:
    path = tmp_path / "in.json"
    path.write_text(json.dumps(doc) if not isinstance(doc, str) else doc)
    return path


def test_import_refuses_out_of_range_and_wrong_types_by_key(tmp_path: Path) -> None:
    effect = every_kind_effect(tmp_path / "k")
    doc = to_document(prepare(effect, {}, "p"))
    by = {e["name"]: e for e in doc["parameters"]}
    by["gain"]["value"] = 3.0
    by["tint"]["value"] = "blue"
    with pytest.raises(ExportError) as exc:
        read_json(_write(tmp_path, doc), effect)
    text = "\n".join(exc.value.messages)
    assert "'gain': 3.0 is above the maximum 1.0" in text and "'tint': expected vec3" in text


def test_import_names_type_mismatch_unknown_and_missing(tmp_path: Path) -> None:
    effect = every_kind_effect(tmp_path / "k")
    doc = to_document(prepare(effect, {}, "p"))
    doc["parameters"][0]["type"] = "vec4"
    with pytest.raises(ExportError, match="'gain': exported as vec4, but the effect has a float"):
        read_json(_write(tmp_path, doc), effect)
    doc = to_document(prepare(effect, {}, "p"))
    doc["parameters"] = [e for e in doc["parameters"] if e["name"] != "soft"]
    doc["parameters"].append({"name": "sotf", "value": 1.0})
    result = read_json(_write(tmp_path, doc), effect)
    assert any("skipped 'sotf'" in w and "'soft'" in w for w in result.warnings)
    assert any("left at their defaults: soft" in w for w in result.warnings)
    assert "soft" not in result.values


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ('{"format": "fxlab-preset", "format": "x"}', "appears twice"),
        ('{"format": "fxlab-preset", "formatVersion": 1, "effect": "k", "parameters": [NaN]}', "NaN"),
        ("[1, 2", "not valid JSON"),
        ('{"format": "other"}', "'format' is 'other'"),
        ('{"format": "fxlab-preset", "formatVersion": 9}', "formatVersion"),
        ('{"format": "fxlab-preset", "formatVersion": 1, "effect": "lookdev", "parameters": []}', "not 'k'"),
    ],
)
def test_import_refuses_malformed_files_clearly(tmp_path: Path, text: str, words: str) -> None:
    effect = every_kind_effect(tmp_path / "k")
    with pytest.raises(ExportError) as exc:
        read_json(_write(tmp_path, text), effect)
    assert words in str(exc.value)
