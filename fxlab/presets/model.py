"""The Preset: a named set of parameter values for one effect, and its YAML form.

A preset holds values only; the effect's ParamSpecs decide what is valid. Loading
collects every problem at once (a designer fixing a file wants the whole list), and
each problem names the file, YAML line and key. Strict mode (`fxlab check`) makes any
bad value an error; lenient mode (renderer, workbench) loads what still fits an effect
that changed under the preset and turns each skipped value into a warning.
File format and messages: docs/presets.md.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType

import yaml

from .. import yamlio
from ..params.spec import ParamSpec, Value
from ..params.values import (
    FLOAT32_MAX,
    ParamValueError,
    check_range,
    closest_name,
    coerce_value,
    plain_yaml,
    to_yaml_value,
)

SCHEMA_VERSION = 1
TOP_LEVEL_KEYS = ("effect", "version", "description", "uses", "values", "snapshot", "camera", "meshes",
                  "environments")
# What of the orbit camera a preset may pin (`camera:`); the effect's camera gives the rest.
CAMERA_NUMBERS = ("yaw", "pitch", "distance", "fov")
CAMERA_VECTORS = {"target": 3, "extent": 4}
SEVERITIES = ("error", "warning")


@dataclass(frozen=True)
class PresetIssue:
    """One problem with a preset file; `severity` is "error" or "warning"."""

    path: str
    line: int | None
    key: str | None
    message: str
    severity: str = "error"

    def __post_init__(self) -> None:
        if self.severity not in SEVERITIES:
            raise ValueError(f"severity must be one of {SEVERITIES}, not {self.severity!r}")

    def __str__(self) -> str:
        where = f"{self.path}:{self.line}" if self.line else self.path
        return f"{where}: {self.severity}: {self.message}"


class PresetError(Exception):
    """A preset that cannot be used; carries every issue found, errors and warnings."""

    def __init__(self, issues: Sequence[PresetIssue]) -> None:
        self.issues = list(issues)
        super().__init__("\n".join(str(i) for i in self.issues) or "invalid preset")

    @property
    def errors(self) -> list[PresetIssue]:
        return [i for i in self.issues if i.severity == "error"]


def _frozen(values: Mapping[str, Value]) -> Mapping[str, Value]:
    return MappingProxyType(dict(values))


@dataclass(frozen=True)
class Preset:
    """Values for some parameters of one effect; unmentioned parameters keep their defaults."""

    effect: str
    name: str
    values: Mapping[str, Value] = field(default_factory=dict, hash=False)
    version: int = SCHEMA_VERSION
    description: str = ""
    path: Path | None = None
    # Golden-image settings (size, tolerance, times, frames; docs/testing.md), kept verbatim
    # so that saving a preset never drops them; fxlab.testing validates their contents.
    snapshot: Mapping[str, object] = field(default_factory=dict, hash=False)
    # Presets of used chains this one builds on (`uses: {dof: portrait}`): chain -> preset name, and
    # the values they gave. `values` holds the result (theirs, then this file's on top); saving
    # writes `uses` and only the values that differ from what the included presets give.
    uses: Mapping[str, str] = field(default_factory=dict, hash=False)
    included: Mapping[str, Value] = field(default_factory=dict, hash=False)
    # The view the look was judged from (yaw, pitch, distance, target, fov, extent), if saved with it.
    camera: Mapping[str, object] = field(default_factory=dict, hash=False)
    # Mesh slots of the effect replaced by the designer's own files (`meshes: {head: scans/me.obj}`):
    # slot -> path, relative to the effect folder or absolute (fxlab.app.mesh_override applies them).
    meshes: Mapping[str, str] = field(default_factory=dict, hash=False)
    # Environment cubes drawn from the designer's own HDRI (`environments: {env: {file: x.hdr, rotation: 90}}`):
    # resource -> file path or {file, rotation, intensity, size} (fxlab.app.env_override checks and applies them).
    environments: Mapping[str, object] = field(default_factory=dict, hash=False)

    def __post_init__(self) -> None:
        # A read-only copy: a caller's dict changing later must not change the preset.
        object.__setattr__(self, "values", _frozen(self.values))
        object.__setattr__(self, "snapshot", MappingProxyType(dict(self.snapshot)))
        object.__setattr__(self, "uses", MappingProxyType(dict(self.uses)))
        object.__setattr__(self, "included", _frozen(self.included))
        object.__setattr__(self, "camera", MappingProxyType(dict(self.camera)))
        object.__setattr__(self, "meshes", MappingProxyType(dict(self.meshes)))
        object.__setattr__(self, "environments", MappingProxyType(dict(self.environments)))

    def with_values(self, changes: Mapping[str, Value]) -> Preset:
        """A copy with `changes` set on top of the current values."""
        merged = dict(self.values)
        merged.update(changes)
        return dataclasses.replace(self, values=merged)


class _Collector:
    """Gathers issues for one file so that validation never stops at the first one."""

    def __init__(self, path: str) -> None:
        self.path = path
        self.issues: list[PresetIssue] = []

    def error(self, line: int | None, key: str | None, message: str) -> None:
        self.issues.append(PresetIssue(self.path, line, key, message, "error"))

    def warning(self, line: int | None, key: str | None, message: str) -> None:
        self.issues.append(PresetIssue(self.path, line, key, message, "warning"))

    def raise_if_errors(self) -> None:
        if any(i.severity == "error" for i in self.issues):
            raise PresetError(self.issues)


def _line(container: object, key: str | int) -> int | None:
    if isinstance(container, yamlio.LinedDict) and isinstance(key, str):
        return container.line_of(key) or None
    if isinstance(container, yamlio.LinedList) and isinstance(key, int):
        return container.line_of(key) or None
    return None


def _at(key: str, line: int | None) -> str:
    return f"{key!r} (line {line})" if line else repr(key)


def _header(doc: yamlio.LinedDict, out: _Collector, effect: str) -> tuple[int, str]:
    for key in doc:
        if key not in TOP_LEVEL_KEYS:
            near = closest_name(key, TOP_LEVEL_KEYS)
            hint = f"did you mean {near!r}?" if near else "valid keys: " + ", ".join(TOP_LEVEL_KEYS)
            out.error(_line(doc, key), key, f"unknown key {key!r}; {hint}")

    if "effect" not in doc:
        out.error(doc.line or None, "effect", f"missing 'effect' (this preset is for {effect!r}?)")
    elif doc["effect"] != effect:
        got = doc["effect"]
        shown = repr(got) if isinstance(got, str) else f"{got!r} (not text)"
        out.error(_line(doc, "effect"), "effect", f"preset is for effect {shown}, not {effect!r}")

    version = SCHEMA_VERSION
    if "version" not in doc:
        out.warning(doc.line or None, "version", f"no 'version'; assuming {SCHEMA_VERSION}")
    else:
        raw = doc["version"]
        if isinstance(raw, bool) or not isinstance(raw, int) or raw < 1:
            out.error(_line(doc, "version"), "version", f"'version' must be a whole number >= 1, not {raw!r}")
        elif raw > SCHEMA_VERSION:
            out.error(
                _line(doc, "version"),
                "version",
                f"version {raw} is newer than this fxlab supports ({SCHEMA_VERSION}); update fxlab",
            )
        else:
            version = raw

    description = doc.get("description")
    if description is None:
        description = ""
    elif not isinstance(description, str):
        out.error(_line(doc, "description"), "description", "'description' must be text")
        description = ""
    return version, description


def _value_problem(key: str, spec: ParamSpec, raw: object) -> tuple[str, int | None] | None:
    """Why `raw` does not fit `spec` (and the list index at fault), or None if it fits."""
    try:
        value = coerce_value(spec, raw)
    except ParamValueError as exc:
        text = exc.message
        if exc.expected not in text and not spec.choices:  # enum messages list the labels already
            text += f" ({key} is {exc.expected})"
        return text, exc.index
    problem = check_range(spec, value)
    return (problem, None) if problem else None


def _values(
    doc: yamlio.LinedDict, out: _Collector, params: Sequence[ParamSpec], strict: bool
) -> dict[str, Value]:
    if "values" not in doc or doc["values"] is None:
        if "values" not in doc:
            out.warning(doc.line or None, "values", "no 'values'; the preset changes nothing")
        return {}
    raw_values = doc["values"]
    if not isinstance(raw_values, yamlio.LinedDict):
        out.error(_line(doc, "values"), "values", "'values' must be a mapping of parameter name to value")
        return {}

    specs: dict[str, ParamSpec] = {}
    for spec in params:
        specs.setdefault(spec.name, spec)
    values: dict[str, Value] = {}
    for key, raw in raw_values.items():
        line = _line(raw_values, key)
        spec_or_none = specs.get(key)
        if spec_or_none is None:
            near = closest_name(key, specs)
            if strict:
                hint = f"did you mean {near!r}?" if near else "no similar parameter"
                out.error(line, key, f"unknown parameter {key!r}; {hint}")
            else:
                hint = f"closest is {near!r}" if near else "no similar parameter"
                out.warning(line, key, f"skipped {_at(key, line)}: no such parameter; {hint}")
            continue
        problem = _value_problem(key, spec_or_none, raw)
        if problem is None:
            values[key] = coerce_value(spec_or_none, raw)
            continue
        text, index = problem
        if index is not None:
            line = _line(raw, index) or line
        if strict:
            out.error(line, key, f"{key!r}: {text}")
        else:
            out.warning(line, key, f"skipped {_at(key, line)}: {text}")
    return values


def _plain_data(raw: object) -> object:
    """YAML data without line bookkeeping (LinedDict/LinedList -> dict/list)."""
    if isinstance(raw, Mapping):
        return {str(k): _plain_data(v) for k, v in raw.items()}
    if isinstance(raw, list | tuple):
        return [_plain_data(v) for v in raw]
    return raw


def _snapshot(doc: yamlio.LinedDict, out: _Collector) -> dict[str, object]:
    raw = doc.get("snapshot")
    if raw is None:
        return {}
    if not isinstance(raw, yamlio.LinedDict):
        out.error(_line(doc, "snapshot"), "snapshot", "'snapshot' must be a mapping of golden-image settings")
        return {}
    return {str(k): _plain_data(v) for k, v in raw.items()}


def _camera_number(value: object) -> bool:
    """A real number the camera math (float64, then float32 matrices) can hold: no NaN, inf or 1e300."""
    return (not isinstance(value, bool) and isinstance(value, int | float) and math.isfinite(value)
            and abs(value) <= FLOAT32_MAX)


def _camera(doc: yamlio.LinedDict, out: _Collector) -> dict[str, object]:
    """`camera: {yaw: 30, pitch: 10, distance: 3, target: [0, 0.5, 0]}`: the view saved with the look."""
    raw = doc.get("camera")
    if raw is None:
        return {}
    if not isinstance(raw, yamlio.LinedDict):
        out.error(_line(doc, "camera"), "camera", "'camera' must be a mapping such as {yaw: 30, pitch: 10}")
        return {}
    known = (*CAMERA_NUMBERS, *CAMERA_VECTORS)
    camera: dict[str, object] = {}
    for key, value in raw.items():
        line = _line(raw, key)
        if key not in known:
            near = closest_name(str(key), known)
            hint = f"did you mean {near!r}?" if near else "valid keys: " + ", ".join(known)
            out.error(line, f"camera.{key}", f"camera: unknown key {key!r}; {hint}")
            continue
        if key in CAMERA_NUMBERS:
            if not _camera_number(value):
                out.error(line, f"camera.{key}", f"camera.{key} must be a number (finite, within a 32-bit "
                                                 f"float's range), not {value!r}")
                continue
            if key in ("distance", "fov") and value <= 0:
                out.error(line, f"camera.{key}", f"camera.{key} must be > 0, not {value!r}")
                continue
            camera[key] = float(value)
            continue
        n = CAMERA_VECTORS[key]
        if (not isinstance(value, list) or len(value) != n
                or not all(_camera_number(v) for v in value)):
            out.error(line, f"camera.{key}", f"camera.{key} must be a list of {n} numbers (finite, within a "
                                             f"32-bit float's range), not {_plain_data(value)!r}")
            continue
        camera[key] = [float(v) for v in value]
    return camera


def _environments(doc: yamlio.LinedDict, out: _Collector) -> dict[str, object]:
    """`environments: {RESOURCE: FILE | {file, rotation, intensity, size}}`: HDRIs for environment cubes."""
    raw = doc.get("environments")
    if raw is None:
        return {}
    if not isinstance(raw, yamlio.LinedDict):
        out.error(_line(doc, "environments"), "environments", "'environments' must be a mapping of cube resource "
                                                              "to file, such as {env: {file: hdri/sky.hdr}}")
        return {}
    envs: dict[str, object] = {}
    for key, value in raw.items():
        if isinstance(value, str) and value.strip():
            envs[str(key)] = value
        elif isinstance(value, yamlio.LinedDict):
            envs[str(key)] = _plain_data(value)
        else:
            out.error(_line(raw, key), f"environments.{key}", f"environments.{key} must be a file path or "
                                                              f"{{file: ..., rotation: ..., intensity: ...}}, "
                                                              f"not {_plain_data(value)!r}")
    return envs


def _meshes(doc: yamlio.LinedDict, out: _Collector) -> dict[str, str]:
    """`meshes: {SLOT: FILE}`: the designer's own mesh files in the effect's mesh slots."""
    raw = doc.get("meshes")
    if raw is None:
        return {}
    if not isinstance(raw, yamlio.LinedDict):
        out.error(_line(doc, "meshes"), "meshes", "'meshes' must be a mapping of mesh slot to file, "
                                                  "such as {head: scans/head.obj}")
        return {}
    meshes: dict[str, str] = {}
    for key, value in raw.items():
        if not isinstance(value, str) or not value.strip():
            out.error(_line(raw, key), f"meshes.{key}", f"meshes.{key} must be a file path, not {_plain_data(value)!r}")
            continue
        meshes[str(key)] = value
    return meshes


def _uses(
    doc: yamlio.LinedDict, out: _Collector, params: Sequence[ParamSpec], strict: bool, nested: bool
) -> tuple[dict[str, str], dict[str, Value]]:
    """`uses: {CHAIN: PRESET}`: the values of a used chain's own preset (CHAIN/presets/PRESET.yaml)."""
    from ..graph.compose import find_chain  # a chain is found as an effect's `uses:` finds it

    raw = doc.get("uses")
    if raw is None:
        return {}, {}
    if not isinstance(raw, yamlio.LinedDict):
        out.error(_line(doc, "uses"), "uses", "'uses' must be a mapping of chain to one of its presets")
        return {}, {}
    if nested:
        out.error(_line(doc, "uses"), "uses", "a preset included by another cannot include presets itself")
        return {}, {}
    uses: dict[str, str] = {}
    values: dict[str, Value] = {}
    for chain, name in raw.items():
        line = _line(raw, chain)
        if not isinstance(name, str) or not name or "/" in name:
            out.error(line, chain, f"uses.{chain} must be the name of one of the chain's presets, not {name!r}")
            continue
        found = find_chain(chain, Path(out.path).parent)
        if found is None:
            out.error(line, chain, f"uses: no chain '{chain}' (a folder with chain.yaml or effect.yaml)")
            continue
        file = found.parent / "presets" / f"{name}.yaml"
        if not file.is_file():
            have = sorted(p.stem for p in (found.parent / "presets").glob("*.yaml"))
            out.error(line, chain, f"uses: chain '{chain}' has no preset {name!r} ({file}); "
                                   f"it has: {', '.join(have) or 'none'}")  # fmt: skip
            continue
        try:
            sub, issues = _load(file, params, found.parent.name, strict, nested=True)
        except PresetError as exc:
            out.issues.extend(exc.issues)
            continue
        out.issues.extend(issues)
        uses[chain] = name
        values.update(sub.values)
    return uses, values


def parse_preset(
    text: str, path: str, params: Sequence[ParamSpec], effect: str, strict: bool = True
) -> tuple[Preset, list[PresetIssue]]:
    """Parse and validate preset text; returns the preset and its warnings (see _parse)."""
    return _parse(text, path, params, effect, strict, nested=False)


def _parse(
    text: str, path: str, params: Sequence[ParamSpec], effect: str, strict: bool, nested: bool
) -> tuple[Preset, list[PresetIssue]]:
    """Parse and validate preset text; returns the preset and its warnings.

    Raises PresetError (with every issue) if anything is an error. The preset's name is
    the file's stem.
    """
    out = _Collector(path)
    try:
        doc = yamlio.loads(text, path)
    except yamlio.YamlError as exc:
        out.error(exc.line, None, exc.message)
        raise PresetError(out.issues) from None
    if not isinstance(doc, yamlio.LinedDict):
        out.error(1, None, "a preset must be a mapping with 'effect', 'version' and 'values'")
        raise PresetError(out.issues)
    version, description = _header(doc, out, effect)
    uses, included = _uses(doc, out, params, strict, nested)
    values = {**included, **_values(doc, out, params, strict)}
    snapshot = _snapshot(doc, out)
    camera = _camera(doc, out)
    meshes = _meshes(doc, out)
    environments = _environments(doc, out)
    out.raise_if_errors()
    p = Path(path)
    preset = Preset(effect, p.stem, values, version, description, p, snapshot, uses, included, camera, meshes,
                    environments)
    return preset, out.issues


def load_preset(
    path: Path, params: Sequence[ParamSpec], effect: str, strict: bool = True
) -> tuple[Preset, list[PresetIssue]]:
    """Read and validate a preset file (never modifies it); see parse_preset."""
    return _load(path, params, effect, strict, nested=False)


def _load(
    path: Path, params: Sequence[ParamSpec], effect: str, strict: bool, nested: bool
) -> tuple[Preset, list[PresetIssue]]:
    try:
        size = path.stat().st_size
        if size > yamlio.MAX_YAML_BYTES:
            raise yamlio.YamlError(
                str(path), None, f"file is {size} bytes, over the {yamlio.MAX_YAML_BYTES} byte limit for YAML"
            )
        text = path.read_text(encoding="utf-8")
    except yamlio.YamlError as exc:
        raise PresetError([PresetIssue(str(path), None, None, exc.message)]) from None
    except UnicodeDecodeError:
        raise PresetError([PresetIssue(str(path), None, None, "file is not UTF-8 text")]) from None
    except OSError as exc:
        reason = exc.strerror or str(exc)
        raise PresetError([PresetIssue(str(path), None, None, f"cannot read: {reason}")]) from None
    preset, issues = _parse(text, str(path), params, effect, strict, nested)
    return dataclasses.replace(preset, path=path), issues


def _yaml_line(key: str, data: object) -> str:
    """`key: value` in PyYAML's quoting (so `on`, `null`, `#x` survive) and flow lists."""
    flow = None if isinstance(data, list) else False  # None: innermost lists in flow style
    return yaml.dump(
        {key: data},
        Dumper=yamlio.Dumper,
        default_flow_style=flow,
        sort_keys=False,
        allow_unicode=True,
        width=1 << 30,
    )


def dump_preset(preset: Preset, params: Sequence[ParamSpec]) -> str:
    """The preset as YAML text: header, then values in parameter order, one comment per group.

    Output is stable (same preset, same text) so that presets diff well in git. Values
    for names that are not parameters go last under their own comment.
    """
    parts = [_yaml_line("effect", preset.effect), _yaml_line("version", preset.version)]
    if preset.description:
        parts.append(_yaml_line("description", preset.description))
    if preset.snapshot:
        snap = {"snapshot": _plain_data(preset.snapshot)}
        parts.append(yaml.dump(snap, Dumper=yamlio.Dumper, default_flow_style=None, sort_keys=False,
                               allow_unicode=True, width=1 << 30))
    if preset.camera:
        parts.append(yaml.dump({"camera": _plain_data(preset.camera)}, Dumper=yamlio.Dumper, default_flow_style=None,
                               sort_keys=False, allow_unicode=True, width=1 << 30))
    if preset.meshes:
        parts.append(yaml.dump({"meshes": dict(preset.meshes)}, Dumper=yamlio.Dumper, default_flow_style=False,
                               sort_keys=False, allow_unicode=True, width=1 << 30))
    if preset.environments:
        parts.append(yaml.dump({"environments": _plain_data(dict(preset.environments))}, Dumper=yamlio.Dumper,
                               default_flow_style=None, sort_keys=False, allow_unicode=True, width=1 << 30))
    if preset.uses:
        parts.append(yaml.dump({"uses": dict(preset.uses)}, Dumper=yamlio.Dumper, default_flow_style=False,
                               sort_keys=False, allow_unicode=True, width=1 << 30))
        own = {k: v for k, v in preset.values.items() if k not in preset.included or preset.included[k] != v}
        preset = dataclasses.replace(preset, values=own)  # what the included presets give is not repeated
    if not preset.values:
        parts.append("values: {}\n")
        return "".join(parts)
    parts.append("values:\n")

    groups: dict[str, list[ParamSpec]] = {}
    seen: set[str] = set()
    for spec in params:
        if spec.name in preset.values and spec.name not in seen:
            seen.add(spec.name)
            groups.setdefault(spec.group, []).append(spec)
    extra = [name for name in preset.values if name not in seen]

    def block(comment: str, lines: list[str]) -> None:
        parts.append("  # " + " ".join(comment.split()) + "\n")
        for chunk in lines:
            # split on "\n" only: str.splitlines would also cut at U+2028 inside a quoted string
            parts.extend("  " + ln + "\n" for ln in chunk.rstrip("\n").split("\n"))

    for group, specs in groups.items():
        block(group, [_yaml_line(s.name, to_yaml_value(s, preset.values[s.name])) for s in specs])
    if extra:
        block("not parameters of this effect", [_yaml_line(n, plain_yaml(preset.values[n])) for n in extra])
    return "".join(parts)
