"""What every exporter and importer shares: validated values, results, numbers, texture files.

An export starts from an effect and a preset's values. Those are checked here once, with
the same rules as `fxlab check` (coerce_value + check_range), so a value outside its range or
of the wrong type is refused with the parameter named, whatever the format. Importers hand
their raw values back through `validate_imported`, which applies the same rules.
"""

from __future__ import annotations

import os
import shutil
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from fxlab.effects import BUILTIN_SHADERS, Effect
from fxlab.params.spec import ParamSpec, Value
from fxlab.params.values import ParamValueError, check_range, closest_name, coerce_value

MARKER = ".fxlab-export"
"""File left in every exported folder, so a later export may replace the folder safely."""


class ExportError(Exception):
    """An export or import that cannot be done; every message names the key or file at fault."""

    def __init__(self, messages: Iterable[str]) -> None:
        self.messages = list(messages)
        super().__init__("\n".join(self.messages) or "export failed")


@dataclass(frozen=True)
class ExportJob:
    """One effect and a complete, validated set of values (defaults filled in) to export."""

    effect: Effect
    values: Mapping[str, Value]
    preset: str = "default"
    description: str = ""

    def params(self) -> list[ParamSpec]:
        return list(self.effect.params)

    @property
    def stem(self) -> str:
        return f"{self.effect.name}_{self.preset}"


@dataclass
class ExportResult:
    """Files written, values the format could not hold (by name), and softer notes."""

    files: list[Path] = field(default_factory=list)
    unsupported: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)


@dataclass
class ImportResult:
    """Values read back from an engine file, already validated, and what was skipped."""

    values: dict[str, Value] = field(default_factory=dict)
    warnings: list[str] = field(default_factory=list)
    description: str = ""


def _problem(spec: ParamSpec, raw: object) -> str | None:
    try:
        value = coerce_value(spec, raw)
    except ParamValueError as exc:
        text = exc.message
        if exc.expected not in text and not spec.choices:
            text += f" ({spec.name} is {exc.expected})"
        return text
    return check_range(spec, value)


def prepare(
    effect: Effect, values: Mapping[str, object], preset: str = "default", description: str = ""
) -> ExportJob:
    """Check `values` against the effect and fill in defaults; raises ExportError naming each bad key.

    A texture value of None means "the effect's default texture", so it becomes that path.
    """
    specs = {p.name: p for p in effect.params}
    errors: list[str] = []
    merged: dict[str, Value] = {p.name: _texture_default(p, p.default) for p in effect.params}
    for key, raw in values.items():
        spec = specs.get(key)
        if spec is None:
            near = closest_name(key, specs)
            hint = f"; did you mean {near!r}?" if near else ""
            errors.append(f"'{key}': not a parameter of effect '{effect.name}'{hint}")
            continue
        problem = _problem(spec, raw)
        if problem is not None:
            errors.append(f"'{key}': {problem}")
            continue
        merged[key] = _texture_default(spec, coerce_value(spec, raw))
    if errors:
        raise ExportError(errors)
    return ExportJob(effect, merged, preset, description)


def _texture_default(spec: ParamSpec, value: Value) -> Value:
    if spec.glsl.is_sampler and value is None:
        return spec.texture
    return value


def read_import_file(path: Path, limit: int) -> str:
    """The UTF-8 text of a file to import; ExportError naming the file when it is too big or unreadable."""
    try:
        if path.stat().st_size > limit:
            raise ExportError([f"{path}: over the {limit} byte limit"])
        return path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ExportError([f"{path}: cannot read ({exc})"]) from None


def validate_imported(
    effect: Effect, raw: Mapping[str, object], source: str, warnings: list[str]
) -> dict[str, Value]:
    """Coerce and range-check imported values; unknown names are warnings, bad values errors."""
    specs = {p.name: p for p in effect.params}
    out: dict[str, Value] = {}
    errors: list[str] = []
    for key, value in raw.items():
        spec = specs.get(key)
        if spec is None:
            near = closest_name(key, specs)
            hint = f" (closest is {near!r})" if near else ""
            warnings.append(f"{source}: skipped '{key}': no such parameter in effect '{effect.name}'{hint}")
            continue
        problem = _problem(spec, value)
        if problem is not None:
            errors.append(f"{source}: '{key}': {problem}")
            continue
        out[key] = coerce_value(spec, value)
    if errors:
        raise ExportError(errors)
    return out


# -- numbers ---------------------------------------------------------------------------------


def float32_text(x: float) -> str:
    """The shortest decimal that reads back as the same 32-bit float, always with '.' or 'e'."""
    text = str(np.float32(x))
    if not any(c in text for c in ".en"):  # 'n': inf/nan never reach here (values are finite)
        text += ".0"
    return text


def float_text(x: float) -> str:
    """A Python float written so that it reads back exactly (shortest round-trip repr)."""
    return repr(float(x))


def number_text(x: bool | int | float) -> str:
    """Ints as ints, bools as 0/1, floats exactly: for formats that store numbers only."""
    if isinstance(x, bool):
        return "1" if x else "0"
    if isinstance(x, int):
        return str(x)
    return float_text(x)


def flat(value: Value) -> list[bool | int | float]:
    """Every scalar component of a value, in order (vectors, column-major matrices, arrays)."""
    if isinstance(value, tuple):
        return [c for v in value for c in flat(v)]
    if isinstance(value, bool | int | float):
        return [value]
    return []


# -- files -----------------------------------------------------------------------------------


def display_path(effect: Effect, path: str | Path) -> str:
    """A shader file as a reader should see it: effect-relative, `fxlab/<name>` for built-ins."""
    p = Path(path).resolve()
    for base, prefix in ((effect.root.resolve(), ""), (BUILTIN_SHADERS.resolve(), "fxlab/")):
        try:
            return prefix + p.relative_to(base).as_posix()
        except ValueError:
            continue
    return p.name


def asset_target(effect: Effect, rel: str) -> tuple[Path, str]:
    """Source file of an effect-relative asset path, and where it goes in an exported folder.

    Paths inside the effect keep their place; anything else lands in `textures/<file name>`.
    """
    src = (effect.root / rel).resolve()
    try:
        inside = src.relative_to(effect.root.resolve()).as_posix()
    except ValueError:
        inside = f"textures/{src.name}"
    return src, inside


def copy_asset(src: Path, out_dir: Path, rel: str, result: ExportResult, what: str) -> bool:
    """Copy one asset into the export; a missing file becomes a note (the live renderer shows a
    placeholder for it too)."""
    if not src.is_file():
        result.notes.append(f"{what}: file '{src}' not found; exported without it")
        return False
    dest = out_dir / rel
    dest.parent.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(src, dest)
    if dest not in result.files:
        result.files.append(dest)
    return True


def texture_values(job: ExportJob) -> dict[str, str | None]:
    """Sampler parameter -> its texture path (effect-relative) in the job."""
    out: dict[str, str | None] = {}
    for p in job.effect.params:
        if p.glsl.is_sampler:
            v = job.values.get(p.name)
            out[p.name] = v if isinstance(v, str) else None
    return out


def graph_textures(effect: Effect) -> dict[str, str]:
    """Sampler -> file of the input resource a pass binds it to with `reads` (one-file resources).

    Such a sampler's parameter value is None (the graph feeds it), but an engine material still
    wants the file in its slot; importers map that file back to None.
    """
    out: dict[str, str] = {}
    for p in effect.spec.passes:
        for uniform, res in p.reads:
            r = effect.spec.resources.get(res)
            if r is not None and r.file is not None and len(r.file) == 1:
                out.setdefault(uniform, r.file[0])
    return out


def generated_slots(effect: Effect) -> dict[str, str]:
    """Sampler -> generated input resource (`generator:`) a pass binds it to: no file exists for it."""
    out: dict[str, str] = {}
    for p in effect.spec.passes:
        for uniform, res in p.reads:
            r = effect.spec.resources.get(res)
            if r is not None and r.generator is not None:
                out.setdefault(uniform, res)
    return out


def note_generated(effect: Effect, result: ExportResult) -> None:
    for sampler, res in generated_slots(effect).items():
        result.notes.append(f"texture '{sampler}' is made by the generator of resource '{res}' in fxlab; "
                            "no file to put in its slot")  # fmt: skip


def slot_file(effect: Effect, spec: ParamSpec, value: Value) -> str | None:
    """The texture file an engine slot should hold: the value, else the graph-bound file."""
    if isinstance(value, str):
        return value
    return graph_textures(effect).get(spec.name)


def unslot_file(effect: Effect, raw: dict[str, object]) -> None:
    """Inverse of slot_file on imported values: a graph-bound file means "fed by the graph"."""
    bound = graph_textures(effect)
    for p in effect.params:
        if p.glsl.is_sampler and p.texture is None and p.name in bound and raw.get(p.name) == bound[p.name]:
            raw[p.name] = None


def prepare_folder(out_dir: Path) -> None:
    """Make `out_dir` an empty export folder, refusing to clear a folder fxlab did not write."""
    if out_dir.exists():
        if not out_dir.is_dir():
            raise ExportError([f"{out_dir}: exists and is not a folder"])
        entries = list(out_dir.iterdir())
        if entries and not (out_dir / MARKER).is_file():
            raise ExportError(
                [f"{out_dir}: folder exists and is not an earlier fxlab export; choose another --out"]
            )
        shutil.rmtree(out_dir)
    out_dir.mkdir(parents=True)
    (out_dir / MARKER).write_text("written by fxlab export; the folder is replaced on the next export\n")


def relative_inside(path: str, folder_name: str) -> str:
    """An engine path ('res://folder/textures/a.png') as a path inside the exported folder."""
    rest = path.split("://", 1)[1] if "://" in path else path
    rest = rest.lstrip("/")
    head, _, tail = rest.partition("/")
    if head == folder_name and tail:
        rest = tail
    return os.path.normpath(rest).replace(os.sep, "/")
