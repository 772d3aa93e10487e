"""Turning raw values (YAML, JSON, UI) into canonical values for a ParamSpec, and back.

Presets, the CLI and the workbench all hand fxlab loosely typed data; this module is the
one place that decides what is acceptable for each GLSL type, so that every entry point
rejects the same mistakes with the same words. Canonical values are the plain Python
shapes described in `fxlab.params.spec` (floats, ints, bools, str paths, tuples).

Decisions (see docs/presets.md): ints are accepted for floats, and floats with an
integral value for ints; bools are only `true`/`false`; a single number does not splat
to a vector; numbers beyond float32 range, NaN and infinities are refused.
"""

from __future__ import annotations

import difflib
import math
import re
from collections.abc import Iterable, Sequence

from .spec import GLSL_TYPES, GlslType, ParamSpec, Value, Widget

FLOAT32_MAX = 3.4028234663852886e38
INT32_MIN, INT32_MAX = -(2**31), 2**31 - 1
UINT32_MAX = 2**32 - 1

_HEX_COLOUR = re.compile(r"#(?:[0-9a-fA-F]{3,4}|[0-9a-fA-F]{6}|[0-9a-fA-F]{8})")
# YAML 1.1 (PyYAML) reads `1e3` as a string; accept that spelling of a number explicitly.
_NUMBER_TEXT = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")


class ParamValueError(Exception):
    """A raw value that does not fit a parameter; `expected` says what would have."""

    def __init__(self, message: str, expected: str, index: int | None = None) -> None:
        super().__init__(message)
        self.message = message
        self.expected = expected
        self.index = index  # position in the outermost list at fault, for line lookup


def closest_name(word: str, options: Iterable[str]) -> str | None:
    """The option a typo most likely meant: a case-insensitive match, else difflib's best."""
    opts = list(options)
    for opt in opts:
        if opt.lower() == word.lower():
            return opt
    lowered = {opt.lower(): opt for opt in reversed(opts)}
    found = difflib.get_close_matches(word.lower(), list(lowered), n=1, cutoff=0.6)
    return lowered[found[0]] if found else None


def describe(raw: object) -> str:
    """A short, user-facing description of a raw value, for error messages."""
    if raw is None:
        return "nothing (null)"
    if isinstance(raw, bool):
        return f"{'true' if raw else 'false'} (a boolean)"
    if isinstance(raw, int | float):
        return _num_text(raw)
    if isinstance(raw, str):
        text = raw if len(raw) <= 40 else raw[:37] + "..."
        return f"{text!r} (text)"
    if isinstance(raw, list | tuple):
        n = len(raw)
        return f"a list of {n} item{'' if n == 1 else 's'}"
    if isinstance(raw, dict):
        return "a mapping"
    return f"a {type(raw).__name__}"


def _num_text(x: float) -> str:
    return repr(x) if isinstance(x, float) else str(x)


def _compact(x: float) -> str:
    """Bounds as a user wrote them in @range: 1.0 -> '1', 0.25 -> '0.25'."""
    return str(int(x)) if float(x).is_integer() and abs(x) < 1e15 else repr(float(x))


def _base_words(base: str, plural: bool) -> str:
    s = "s" if plural else ""
    return {
        "float": f"number{s}",
        "int": f"whole number{s}",
        "uint": f"whole number{s} >= 0",
        "bool": "true/false values" if plural else "true or false",
        "sampler": f"texture path{s}",
    }[base]


def _element_text(spec: ParamSpec, t: GlslType) -> str:
    if spec.choices:
        return "one of " + ", ".join(spec.choices) + f" (or an index 0-{len(spec.choices) - 1})"
    if t.is_sampler:
        return "a texture path (text), or null for the effect's default"
    if t.is_matrix:
        rows = t.components // t.columns
        return (
            f"a list of {t.columns} columns of {rows} numbers, "
            f"or a flat list of {t.components} numbers in column-major order"
        )
    if t.components > 1:
        text = f"a list of {t.components} {_base_words(t.base, True)}"
        if _is_colour(spec, t):
            text += ' or a hex colour like "#ff8800"'
        return text
    return ("a " if t.base != "bool" else "") + _base_words(t.base, False)


def expected_text(spec: ParamSpec) -> str:
    """What a value for `spec` must look like, e.g. 'vec3: a list of 3 numbers'."""
    t = spec.glsl
    elem = _element_text(spec, t)
    if spec.array_size is not None:
        return f"{t.name}[{spec.array_size}]: a list of {spec.array_size} items, each {elem}"
    return f"{t.name}: {elem}"


def _scalar(base: str, raw: object, expected: str) -> bool | int | float:
    """One component of the given base kind."""
    if base == "bool":
        if isinstance(raw, bool):
            return raw
        raise ParamValueError(f"expected {expected}, got {describe(raw)}", expected)
    if isinstance(raw, bool) or not isinstance(raw, int | float | str):
        raise ParamValueError(f"expected {expected}, got {describe(raw)}", expected)
    if isinstance(raw, str):
        if base != "float" or not _NUMBER_TEXT.fullmatch(raw.strip()):
            raise ParamValueError(f"expected {expected}, got {describe(raw)}", expected)
        raw = float(raw.strip())
    if isinstance(raw, float) and not math.isfinite(raw):
        raise ParamValueError(f"expected {expected}, got {describe(raw)} (not a finite number)", expected)
    if base == "float":
        if abs(raw) > FLOAT32_MAX:
            raise ParamValueError(f"{_num_text(raw)} is beyond the range of a 32-bit float", expected)
        return float(raw)
    if isinstance(raw, float):
        if not raw.is_integer():
            raise ParamValueError(f"expected {expected}, got {describe(raw)} (not a whole number)", expected)
        raw = int(raw)
    lo, hi = (0, UINT32_MAX) if base == "uint" else (INT32_MIN, INT32_MAX)
    if not lo <= raw <= hi:
        raise ParamValueError(f"{raw} is outside the {base} range {lo}..{hi}", expected)
    return raw


def _hex_colour(text: str, n: int, expected: str) -> tuple[float, ...]:
    digits = text.strip()[1:]
    if len(digits) in (3, 4):
        digits = "".join(c * 2 for c in digits)
    comps = [int(digits[i : i + 2], 16) / 255.0 for i in range(0, len(digits), 2)]
    if len(comps) == 3 and n == 4:
        comps.append(1.0)
    if len(comps) != n:
        raise ParamValueError(f"hex colour {text!r} has an alpha, but a vec3 colour has none", expected)
    return tuple(comps)


def _sequence(raw: object) -> Sequence[object] | None:
    return raw if isinstance(raw, list | tuple) else None


def _is_colour(spec: ParamSpec, t: GlslType) -> bool:
    return spec.widget == Widget.COLOR and t.base == "float" and t.components in (3, 4) and not t.is_matrix


def _element(spec: ParamSpec, t: GlslType, raw: object, expected: str) -> Value:
    """One (non-array) value of `spec`'s type."""
    if spec.choices:
        return _enum(spec, raw, expected)
    if t.is_sampler:
        if raw is None:
            return None
        if isinstance(raw, str) and raw.strip():
            return raw
        raise ParamValueError(f"expected {expected}, got {describe(raw)}", expected)
    if t.components == 1:
        return _scalar(t.base, raw, expected)
    if isinstance(raw, str) and _is_colour(spec, t) and _HEX_COLOUR.fullmatch(raw.strip()):
        return _hex_colour(raw, t.components, expected)
    seq = _sequence(raw)
    if seq is None:
        raise ParamValueError(f"expected {expected}, got {describe(raw)}", expected)
    if t.is_matrix:
        rows = t.components // t.columns
        if len(seq) == t.columns and all(_sequence(c) is not None for c in seq):
            flat: list[object] = []
            for i, col in enumerate(seq):
                col_seq = _sequence(col)
                assert col_seq is not None
                if len(col_seq) != rows:
                    raise ParamValueError(f"column {i} has {len(col_seq)} numbers, not {rows}", expected, i)
                flat.extend(col_seq)
            seq = flat
        elif len(seq) != t.components:
            raise ParamValueError(f"expected {expected}, got {describe(raw)}", expected)
        return tuple(_component(t.base, c, expected, None) for c in seq)
    if len(seq) != t.components:
        raise ParamValueError(f"expected {expected}, got {describe(raw)}", expected)
    return tuple(_component(t.base, c, expected, i) for i, c in enumerate(seq))


def _component(base: str, raw: object, expected: str, index: int | None) -> bool | int | float:
    word = ("a " if base != "bool" else "") + _base_words(base, False)
    try:
        return _scalar(base, raw, word)
    except ParamValueError as exc:
        where = f"component {index}: " if index is not None else ""
        raise ParamValueError(f"{where}{exc.message}", expected, index) from None


def _enum(spec: ParamSpec, raw: object, expected: str) -> int:
    labels = spec.choices
    if isinstance(raw, str):
        if raw in labels:
            return labels.index(raw)
        folded = [i for i, label in enumerate(labels) if label.lower() == raw.strip().lower()]
        if len(folded) == 1:
            return folded[0]
        near = closest_name(raw, labels)
        hint = f"; did you mean {near!r}?" if near else ""
        raise ParamValueError(f"{raw!r} is not one of {', '.join(labels)}{hint}", expected)
    if isinstance(raw, int | float) and not isinstance(raw, bool):
        index = _scalar("int", raw, expected)
        assert isinstance(index, int)
        if 0 <= index < len(labels):
            return index
        raise ParamValueError(
            f"index {index} is out of range: {spec.name} has {len(labels)} choices (0-{len(labels) - 1})",
            expected,
        )
    raise ParamValueError(f"expected {expected}, got {describe(raw)}", expected)


def coerce_value(spec: ParamSpec, raw: object) -> Value:
    """Turn a raw value into the canonical Value for `spec`'s type, or raise ParamValueError."""
    t = GLSL_TYPES[spec.type]
    expected = expected_text(spec)
    if spec.array_size is None:
        return _element(spec, t, raw, expected)
    seq = _sequence(raw)
    if seq is None or len(seq) != spec.array_size:
        raise ParamValueError(f"expected {expected}, got {describe(raw)}", expected)
    items: list[Value] = []
    each = _element_text(spec, t)  # per-item words; the error still carries the full text
    for i, item in enumerate(seq):
        try:
            items.append(_element(spec, t, item, each))
        except ParamValueError as exc:
            raise ParamValueError(f"item {i}: {exc.message}", expected, i) from None
    return tuple(items)


def _numbers(value: Value) -> list[float]:
    """Every numeric component of a canonical value, flattened."""
    if isinstance(value, tuple):
        return [x for item in value for x in _numbers(item)]
    if isinstance(value, int | float) and not isinstance(value, bool):
        return [value]
    return []


def check_range(spec: ParamSpec, value: Value) -> str | None:
    """None if `value` is within the declared @range, else why not.

    Inferred ranges (from a default, no @range) are soft: dragging past them is fine, so
    they never produce a message. Vectors and arrays are checked per component.
    """
    t = spec.glsl
    if spec.range_inferred or spec.choices or t.base in ("bool", "sampler"):
        return None
    lo, hi = spec.minimum, spec.maximum
    if lo is None and hi is None:
        return None
    declared = f"@range({_compact(lo)}, {_compact(hi)})" if lo is not None and hi is not None else "the declared range"
    is_float = t.base == "float"
    bound = (lambda b: repr(float(b))) if is_float else _compact
    comps = _numbers(value)
    for i, x in enumerate(comps):
        where = f"component {i} ({_num_text(x)})" if len(comps) > 1 else _num_text(x)
        if lo is not None and x < lo:
            return f"{where} is below the minimum {bound(lo)} of {declared}"
        if hi is not None and x > hi:
            return f"{where} is above the maximum {bound(hi)} of {declared}"
    return None


def _yaml_element(spec: ParamSpec, t: GlslType, value: Value) -> object:
    if spec.choices and isinstance(value, int) and not isinstance(value, bool):
        return spec.choices[value] if 0 <= value < len(spec.choices) else value
    if t.is_matrix and isinstance(value, tuple):
        rows = t.components // t.columns
        return [list(value[c * rows : (c + 1) * rows]) for c in range(t.columns)]
    return plain_yaml(value)


def plain_yaml(value: Value) -> object:
    """A canonical value as plain YAML data without a spec: tuples become lists."""
    if isinstance(value, tuple):
        return [plain_yaml(v) for v in value]
    return value


def to_yaml_value(spec: ParamSpec, value: Value) -> object:
    """Canonical value -> plain YAML data: vectors as lists, enums as labels, matrices as columns."""
    t = spec.glsl
    if spec.array_size is not None and isinstance(value, tuple):
        return [_yaml_element(spec, t, v) for v in value]
    return _yaml_element(spec, t, value)
