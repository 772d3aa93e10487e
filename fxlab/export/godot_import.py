"""Reading a Godot ShaderMaterial (.tres) back into preset values.

A small parser for Godot's text resource format (sections, `key = value` entries and the
value syntax: numbers, strings, bools, null, `Type(args)` constructors, arrays, dictionaries,
typed arrays `Array[T]([...])`). It keeps the line of every entry so a refusal names it.
Each `shader_parameter/NAME` is turned back from Godot's types into an fxlab value (the
inverse of fxlab.export.godot), then checked against the effect like any preset.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from fxlab.effects import Effect
from fxlab.export.common import (
    ExportError,
    ImportResult,
    read_import_file,
    relative_inside,
    unslot_file,
    validate_imported,
)
from fxlab.export.godot import unsupported
from fxlab.params.spec import ParamSpec

MAX_TRES_BYTES = 4_000_000
MAX_DEPTH = 64
_TOKEN = re.compile(
    r"""(?P<ws>[ \t\r\n]+)|(?P<comment>;[^\n]*)|(?P<str>[&^]?"(?:[^"\\]|\\.)*")
    |(?P<num>[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?(?![\w.]))|(?P<word>[A-Za-z_][\w/:.]*|-?inf(?:_neg)?|nan)
    |(?P<p>[\[\](){},:=])""",
    re.VERBOSE,
)
_ESCAPES = {"n": "\n", "t": "\t", "r": "\r", '"': '"', "\\": "\\"}


@dataclass(frozen=True)
class GdObject:
    """A constructor value such as Vector3(1, 2, 3) or ExtResource("1_x")."""

    name: str
    args: tuple[Any, ...]


@dataclass
class Section:
    name: str
    attributes: dict[str, Any] = field(default_factory=dict)
    entries: dict[str, Any] = field(default_factory=dict)
    lines: dict[str, int] = field(default_factory=dict)


class _Parser:
    def __init__(self, text: str, source: str) -> None:
        self.source = source
        self.toks: list[tuple[str, str, int]] = []
        line, pos = 1, 0
        while pos < len(text):
            m = _TOKEN.match(text, pos)
            if m is None:
                raise ExportError([f"{source}:{line}: unexpected character {text[pos]!r}"])
            kind = m.lastgroup or ""
            if kind not in ("ws", "comment"):
                self.toks.append((kind, m.group(), line))
            line += m.group().count("\n")
            pos = m.end()
        self.i = 0

    def fail(self, message: str) -> ExportError:
        line = self.toks[min(self.i, len(self.toks) - 1)][2] if self.toks else 1
        return ExportError([f"{self.source}:{line}: {message}"])

    def peek(self) -> str:
        return self.toks[self.i][1] if self.i < len(self.toks) else ""

    def take(self, expected: str | None = None) -> tuple[str, str, int]:
        if self.i >= len(self.toks):
            raise self.fail("unexpected end of file")
        tok = self.toks[self.i]
        if expected is not None and tok[1] != expected:
            raise self.fail(f"expected '{expected}', found '{tok[1]}'")
        self.i += 1
        return tok

    def sections(self) -> list[Section]:
        out: list[Section] = []
        while self.i < len(self.toks):
            if self.peek() == "[":
                self.take("[")
                kind, name, _ = self.take()
                if kind != "word":
                    raise self.fail(f"expected a section name, found '{name}'")
                section = Section(name)
                while self.peek() != "]":
                    key = self.take()[1]
                    self.take("=")
                    section.attributes[key] = self.value(0)
                self.take("]")
                out.append(section)
                continue
            if not out:
                raise self.fail("expected a [section] first")
            kind, key, line = self.take()
            if kind == "str":
                key = _unquote(key)
            self.take("=")
            out[-1].entries[key] = self.value(0)
            out[-1].lines[key] = line
        return out

    def value(self, depth: int) -> Any:
        if depth > MAX_DEPTH:
            raise self.fail("value nested too deeply")
        kind, text, _ = self.take()
        if kind == "str":
            return _unquote(text)
        if kind == "num":
            return float(text) if any(c in text for c in ".eE") else int(text)
        if text == "[":
            return self.items("]", depth)
        if text == "{":
            out: dict[Any, Any] = {}
            while self.peek() != "}":
                key = self.value(depth + 1)
                self.take(":")
                out[key] = self.value(depth + 1)
                if self.peek() == ",":
                    self.take(",")
            self.take("}")
            return out
        if kind != "word":
            raise self.fail(f"unexpected '{text}'")
        if text in ("true", "false"):
            return text == "true"
        if text == "null":
            return None
        if text in ("inf", "-inf", "inf_neg", "nan"):
            raise self.fail(f"'{text}' is not a finite number")
        if self.peek() == "[":  # Array[float]([...]): the element type is not needed
            self.take("[")
            self.take()
            self.take("]")
        self.take("(")
        return GdObject(text, tuple(self.items(")", depth)))

    def items(self, close: str, depth: int) -> list[Any]:
        out: list[Any] = []
        while self.peek() != close:
            out.append(self.value(depth + 1))
            if self.peek() == ",":
                self.take(",")
            elif not self.peek():
                raise self.fail("unexpected end of file")
            elif self.peek() != close:
                raise self.fail(f"expected ',' or '{close}', found '{self.peek()}'")
        self.take(close)
        return out


def _unquote(text: str) -> str:
    body = text.lstrip("&^")[1:-1]
    return re.sub(r"\\(.)", lambda m: _ESCAPES.get(m.group(1), m.group(1)), body)


def parse_tres(text: str, source: str) -> list[Section]:
    return _Parser(text, source).sections()


def _numbers(obj: GdObject, where: str) -> list[float | int]:
    if not all(isinstance(a, int | float) and not isinstance(a, bool) for a in obj.args):
        raise ExportError([f"{where}: {obj.name}(...) must hold numbers"])
    return list(obj.args)


def to_fxlab(spec: ParamSpec, value: Any, ext: dict[str, str], folder: str, where: str) -> object:
    """A Godot value as the raw fxlab value `spec` expects (coerce_value checks it afterwards)."""
    t = spec.glsl
    if t.is_sampler:
        if value is None:
            return None
        if isinstance(value, GdObject) and value.name == "ExtResource" and value.args:
            path = ext.get(str(value.args[0]))
            if path is None:
                raise ExportError([f"{where}: ExtResource({value.args[0]!r}) is not declared in the file"])
            return relative_inside(path, folder)
        raise ExportError([f"{where}: expected a texture (ExtResource), got {value!r}"])
    if not isinstance(value, GdObject):
        return value
    nums = _numbers(value, where)
    if spec.array_size is not None:
        n = t.components
        return nums if n == 1 else [nums[i : i + n] for i in range(0, len(nums), n)]
    if value.name == "Color":
        return nums[: t.components]
    if value.name == "Transform2D":
        return nums[:4]
    if value.name == "Basis" and len(nums) == 9:  # rows -> column-major
        return [nums[r * 3 + c] for c in range(3) for r in range(3)]
    return nums


def read_tres(path: Path, effect: Effect) -> ImportResult:
    """Values of a Godot ShaderMaterial for `effect`."""
    source = str(path)
    text = read_import_file(path, MAX_TRES_BYTES)
    sections = parse_tres(text, source)
    if not sections or sections[0].name != "gd_resource" or sections[0].attributes.get("type") != "ShaderMaterial":
        raise ExportError([f"{source}: not a Godot ShaderMaterial resource ([gd_resource type=\"ShaderMaterial\"])"])
    ext = {str(s.attributes.get("id")): str(s.attributes.get("path", "")) for s in sections if s.name == "ext_resource"}
    resource = next((s for s in sections if s.name == "resource"), None)
    if resource is None:
        raise ExportError([f"{source}: no [resource] section"])
    specs = {p.name: p for p in effect.params}
    raw: dict[str, object] = {}
    result = ImportResult(description=f"imported from Godot material {path.name}")
    for key, value in resource.entries.items():
        if not key.startswith("shader_parameter/"):
            continue
        name = key.removeprefix("shader_parameter/")
        where = f"{source}:{resource.lines[key]}: '{name}'"
        spec = specs.get(name)
        raw[name] = to_fxlab(spec, value, ext, path.parent.name, where) if spec is not None else value
    unslot_file(effect, raw)
    result.values = validate_imported(effect, raw, source, result.warnings)
    unheld = [p.name for p in effect.params if unsupported(p) is not None]
    missing = [p.name for p in effect.params if p.name not in result.values and p.name not in unheld]
    if unheld:
        result.warnings.append(f"{source}: a Godot material cannot hold {', '.join(unheld)}; left at defaults")
    if missing:
        result.warnings.append(f"{source}: not in the material, left at their defaults: {', '.join(missing)}")
    return result
