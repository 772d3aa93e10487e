"""`fxlab export --to json` and its importer: values with types, ranges, groups and labels.

The schema is documented in docs/export-json-schema.md. JSON can hold every fxlab value, so
nothing is ever reported as unsupported here: floats are written in their shortest exact form
and read back bit for bit; matrices are lists of columns, as in YAML presets; enums are the
choice's index with its label beside it.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from fxlab.atomic import atomic_write_text
from fxlab.effects import Effect
from fxlab.export.common import ExportError, ExportJob, ExportResult, ImportResult, read_import_file, validate_imported
from fxlab.params.spec import ParamSpec, Value
from fxlab.params.values import plain_yaml, to_yaml_value

FORMAT = "fxlab-preset"
FORMAT_VERSION = 1
MAX_JSON_BYTES = 4_000_000


def _value(spec: ParamSpec, value: Value) -> Any:
    """Matrices as columns; enums stay indices here (the label goes in "choice")."""
    if spec.choices:
        return plain_yaml(value)
    return to_yaml_value(spec, value)


def parameter_entry(spec: ParamSpec, value: Value) -> dict[str, Any]:
    choice = spec.choices[value] if spec.choices and isinstance(value, int) and spec.array_size is None else None
    return {
        "name": spec.name,
        "type": spec.type,
        "arraySize": spec.array_size,
        "value": _value(spec, value),
        "default": _value(spec, spec.texture if spec.glsl.is_sampler else spec.default),
        "widget": str(spec.widget),
        "group": spec.group,
        "label": spec.display_label,
        "tip": spec.tip,
        "min": spec.minimum,
        "max": spec.maximum,
        "step": spec.step,
        "log": spec.log,
        "softRange": spec.range_inferred,
        "choices": list(spec.choices),
        "choice": choice,
        "texture": spec.texture,
        "hidden": spec.hidden,
        "passes": list(spec.passes),
    }


def to_document(job: ExportJob) -> dict[str, Any]:
    params = job.params()
    return {
        "format": FORMAT,
        "formatVersion": FORMAT_VERSION,
        "effect": job.effect.name,
        "preset": job.preset,
        "description": job.description,
        "groups": list(dict.fromkeys(p.group for p in params)),
        "parameters": [parameter_entry(p, job.values[p.name]) for p in params],
    }


def to_text(job: ExportJob) -> str:
    return json.dumps(to_document(job), indent=2, ensure_ascii=False, allow_nan=False) + "\n"


def export_json(job: ExportJob, out: Path) -> ExportResult:
    """Write the JSON file atomically."""
    out.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_text(out, to_text(job))
    return ExportResult(files=[out])


def _no_duplicates(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, value in pairs:
        if key in out:
            raise ValueError(f"key {key!r} appears twice in one object")
        out[key] = value
    return out


def _reject_constant(name: str) -> Any:
    raise ValueError(f"{name} is not a number fxlab accepts")


def parse_json(text: str, source: str) -> dict[str, Any]:
    try:
        doc = json.loads(text, object_pairs_hook=_no_duplicates, parse_constant=_reject_constant)
    except json.JSONDecodeError as exc:
        raise ExportError([f"{source}:{exc.lineno}: not valid JSON: {exc.msg}"]) from None
    except (ValueError, RecursionError) as exc:
        raise ExportError([f"{source}: {exc}"]) from None
    if not isinstance(doc, dict):
        raise ExportError([f"{source}: expected a JSON object with \"format\": \"{FORMAT}\""])
    return doc


def read_json(path: Path, effect: Effect) -> ImportResult:
    """Values of an exported JSON file, validated against `effect` (refusals name the key)."""
    source = str(path)
    text = read_import_file(path, MAX_JSON_BYTES)
    return import_document(parse_json(text, source), effect, source)


def import_document(doc: dict[str, Any], effect: Effect, source: str) -> ImportResult:
    if doc.get("format") != FORMAT:
        raise ExportError([f"{source}: 'format' is {doc.get('format')!r}, not {FORMAT!r}"])
    version = doc.get("formatVersion")
    if not isinstance(version, int) or isinstance(version, bool) or not 1 <= version <= FORMAT_VERSION:
        raise ExportError([f"{source}: 'formatVersion' {version!r} is not one this fxlab reads (1)"])
    if doc.get("effect") != effect.name:
        raise ExportError([f"{source}: exported from effect {doc.get('effect')!r}, not {effect.name!r}"])
    entries = doc.get("parameters")
    if not isinstance(entries, list):
        raise ExportError([f"{source}: 'parameters' must be a list"])
    specs = {p.name: p for p in effect.params}
    raw: dict[str, object] = {}
    errors: list[str] = []
    for i, entry in enumerate(entries):
        if not isinstance(entry, dict) or not isinstance(entry.get("name"), str) or "value" not in entry:
            errors.append(f"{source}: parameters[{i}] needs a 'name' and a 'value'")
            continue
        name = entry["name"]
        spec = specs.get(name)
        if spec is not None and entry.get("type", spec.type) != spec.type:
            errors.append(f"{source}: '{name}': exported as {entry.get('type')}, but the effect has a {spec.type}")
            continue
        if name in raw:
            errors.append(f"{source}: '{name}' is listed twice")
            continue
        raw[name] = entry["value"]
    if errors:
        raise ExportError(errors)
    result = ImportResult(description=str(doc.get("description") or ""))
    result.values = validate_imported(effect, raw, source, result.warnings)
    missing = [p.name for p in effect.params if p.name not in result.values]
    if missing:
        result.warnings.append(f"{source}: not in the file, left at their defaults: {', '.join(missing)}")
    return result
