"""Turn parsed uniform declarations into ParamSpecs: widget, default, range, labels.

Every non-built-in uniform becomes a parameter, annotated or not, because the workflow is
"every constant a slider at start-up" (TECHNIQUES.md §4). Without @range a range is inferred
from the default. Program introspection only marks parameters active or not (`mark_active`);
it never adds or removes them. The rules are documented in docs/annotations.md.
"""

from __future__ import annotations

import functools
import re
from collections.abc import Collection, Sequence
from dataclasses import replace

from fxlab.params.spec import GLSL_TYPES, GlslType, ParamSpec, SourceLocation, Value, Widget
from fxlab.shaders.annotations import COMMENT, Annotation, ParseWarning
from fxlab.shaders.builtins import BUILTINS, is_builtin
from fxlab.shaders.uniforms import UniformDecl

__all__ = ["DEFAULT_GROUP", "build_params", "humanize", "infer_range", "mark_active", "merge_params"]

DEFAULT_GROUP = "Parameters"
INT_MIN_SPAN = 10
"""Inferred integer ranges reach at least this far from 0: small counts need room to grow."""

_BUILTIN_TYPES = {b.name: (b.type, b.array_size) for b in BUILTINS}
_BUILTIN_ALSO = {b.name: b.also for b in BUILTINS}

_WORD = re.compile(r"[A-Z]+(?=[A-Z][a-z])|[A-Z]?[a-z]+\d*|[A-Z]+\d*|\d+")


def humanize(name: str) -> str:
    """A label from an identifier: "specExp" and "u_spec_exp" -> "Spec Exp", "HDRScale" -> "HDR Scale"."""
    stripped = re.sub(r"^(?:u_|u(?=[A-Z]))", "", name) or name
    words = _WORD.findall(stripped)
    if not words:
        return name
    return " ".join(w[0].upper() + w[1:] for w in words)


def _components(value: Value) -> list[float]:
    """All numeric components of a value (vectors, matrices, arrays flattened)."""
    if isinstance(value, tuple):
        return [c for v in value for c in _components(v)]
    if isinstance(value, bool) or value is None or isinstance(value, str):
        return []
    return [float(value)]


def infer_range(t: GlslType, default: Value, color: bool = False) -> tuple[float, float] | None:
    """The range guessed for a parameter without @range; None where a range makes no sense.

    Scalars: d > 0 -> [0, 2d], d < 0 -> [2d, 0], 0 -> [0, 1]. Vectors and arrays use the
    largest |component| m: [0, 2m] when no component is negative, else [-2m, 2m]. Colours are
    [0, 1], widened to the largest component for HDR defaults. Integer types round outwards
    and span at least INT_MIN_SPAN.
    """
    if t.base in ("bool", "sampler") or t.is_matrix:
        return None
    comps = _components(default)
    if color:
        return (0.0, max([1.0, *comps]))
    integer = t.base in ("int", "uint")
    m = max((abs(c) for c in comps), default=0.0)
    negative = any(c < 0 for c in comps)
    if t.components == 1 and len(comps) == 1:  # a plain scalar: the TECHNIQUES §4 rule
        lo, hi = (2 * comps[0], 0.0) if negative else (0.0, 2 * comps[0])
    else:
        lo, hi = (-2 * m, 2 * m) if negative else (0.0, 2 * m)
    if integer:
        span = max(INT_MIN_SPAN, int(2 * m))
        return (-span if lo < 0 else 0, span if hi > 0 or lo == 0 else 0)
    if lo == hi:
        return (0.0, 1.0)
    return (lo, hi)


def _zero(t: GlslType) -> Value:
    """The default of a uniform without (usable) initializer: zeros, identity for matrices."""
    if t.is_sampler:
        return None
    if t.is_matrix:
        rows = t.components // t.columns
        return tuple(1.0 if c == r else 0.0 for c in range(t.columns) for r in range(rows))
    scalar: Value = {"float": 0.0, "int": 0, "uint": 0, "bool": False}[t.base]
    return scalar if t.components == 1 else (scalar,) * t.components


def _element_widget(t: GlslType, notes: dict[str, Annotation]) -> Widget:
    if t.is_sampler:
        return Widget.TEXTURE
    if t.base == "bool":
        if t.components == 1 and "button" in notes:
            return Widget.BUTTON
        return Widget.CHECKBOX if t.components == 1 else Widget.VECTOR
    if t.is_matrix:
        return Widget.MATRIX
    if "enum" in notes:
        return Widget.COMBO
    if "color" in notes:
        return Widget.COLOR
    if t.is_vector:
        return Widget.VECTOR
    return Widget.DRAG if "soft" in notes else Widget.SLIDER


class _Builder:
    def __init__(self, warnings: list[ParseWarning] | None, pass_name: str) -> None:
        self.warnings = warnings
        self.passes = (pass_name,) if pass_name else ()

    def warn(self, where: SourceLocation, message: str) -> None:
        if self.warnings is not None:
            self.warnings.append(ParseWarning(where, message))

    def drop(self, notes: dict[str, Annotation], name: str, why: str) -> None:
        note = notes.pop(name, None)
        if note is not None:
            self.warn(note.location, f"@{name} {why}; ignored")

    def check_builtin(self, decl: UniformDecl) -> None:
        want = _BUILTIN_TYPES[decl.name]
        also = decl.array_size is None and decl.type in _BUILTIN_ALSO[decl.name]  # u_mouse as a vec2
        if (decl.type, decl.array_size) != want and not also:
            shape = want[0] + (f"[{want[1]}]" if want[1] is not None else "")
            self.warn(decl.location, f"built-in '{decl.name}' is a {shape}; the runtime may not feed it")

    def build(self, decl: UniformDecl) -> ParamSpec | None:
        t = GLSL_TYPES.get(decl.type)
        if t is None:
            self.warn(decl.location, f"'{decl.name}' has unknown type {decl.type}; skipped")
            return None
        notes = {a.name: a for a in decl.annotations}
        numeric = t.base in ("float", "int", "uint")
        if not (t.base in ("int", "uint") and t.components == 1):
            self.drop(notes, "enum", f"needs an int or uint, '{decl.name}' is a {t.name}")
        if not (t.base == "float" and t.components in (3, 4) and not t.is_matrix):
            self.drop(notes, "color", f"needs a vec3 or vec4, '{decl.name}' is a {t.name}")
        if "direction" in notes and (t.name != "vec3" or "color" in notes):
            self.drop(notes, "direction", f"needs a vec3 that is not a colour, '{decl.name}' is a {t.name}")
        if "hdr" in notes and "color" not in notes:
            self.drop(notes, "hdr", f"needs @color ('{decl.name}' is not a colour)")
        if not (t.base == "bool" and t.components == 1 and decl.array_size is None):
            self.drop(notes, "button", f"needs a bool, '{decl.name}' is a {t.name}")
        if not numeric:
            for key in ("range", "step", "log", "soft"):
                self.drop(notes, key, f"does not apply to {t.name} '{decl.name}'")
        if not t.is_sampler:
            self.drop(notes, "texture", f"needs a sampler, '{decl.name}' is a {t.name}")
        if t.name != "sampler2D" or decl.array_size is not None:
            self.drop(notes, "audio", f"needs a sampler2D, '{decl.name}' is a {t.name}")
        if "enum" in notes:
            self.drop(notes, "range", "does not apply to an @enum (its range is the choices)")
            self.drop(notes, "log", "does not apply to an @enum")

        color = "color" in notes
        hdr_note = notes["hdr"].args[0] if "hdr" in notes else None
        hdr = float(hdr_note) if isinstance(hdr_note, int | float) else None
        texture = str(notes["texture"].args[0]) if "texture" in notes else None
        element_default: Value
        if t.is_sampler:
            element_default = texture
        elif color:
            element_default = (1.0,) * t.components
        else:
            element_default = _zero(t)
        default: Value = decl.default
        if default is None:
            default = element_default if decl.array_size is None else (element_default,) * decl.array_size

        widget = _element_widget(t, notes)
        if decl.array_size is not None and widget in (Widget.SLIDER, Widget.DRAG, Widget.CHECKBOX):
            widget = Widget.VECTOR

        minimum: float | None = None
        maximum: float | None = None
        inferred = False
        choices: tuple[str, ...] = ()
        step: float | None = None
        if "enum" in notes:
            choices = tuple(str(c) for c in notes["enum"].args)
            minimum, maximum = 0, len(choices) - 1
            default = self.clamp_enum(decl, default, len(choices))
        elif "range" in notes:
            lo, hi = notes["range"].args
            assert isinstance(lo, int | float) and isinstance(hi, int | float)
            if t.base == "float":
                lo, hi = float(lo), float(hi)
            minimum, maximum = lo, hi
            outside = [c for c in _components(default) if not lo <= c <= hi]
            if outside:
                self.warn(decl.location, f"default of '{decl.name}' lies outside @range({lo}, {hi})")
        elif "direction" in notes:  # a unit vector: each component in -1..1
            minimum, maximum = -1.0, 1.0
        elif hdr is not None:  # linear colour x intensity: each component runs to the top intensity
            minimum, maximum = 0.0, max(hdr, *(abs(c) for c in _components(default)))
        else:
            guessed = infer_range(t, default, color)
            if guessed is not None:
                minimum, maximum = guessed
                inferred = True
        if "step" in notes:
            s = notes["step"].args[0]
            assert isinstance(s, int | float)
            step = float(s) if t.base == "float" else s
        elif numeric and t.base != "float" and not t.is_matrix:
            step = 1
        log = "log" in notes
        if log and (minimum is None or minimum <= 0):
            self.drop(notes, "log", f"needs a range with min > 0 (add @range to '{decl.name}')")
            log = False

        hidden = "hidden" in notes
        if hidden:
            widget = Widget.NONE
        tip = notes["tip"].args[0] if "tip" in notes else notes[COMMENT].args[0] if COMMENT in notes else ""
        return ParamSpec(
            name=decl.name,
            type=t.name,
            default=default,
            widget=widget,
            array_size=decl.array_size,
            minimum=minimum,
            maximum=maximum,
            step=step,
            log=log,
            range_inferred=inferred,
            choices=choices,
            group=str(notes["group"].args[0]) if "group" in notes else DEFAULT_GROUP,
            label=str(notes["label"].args[0]) if "label" in notes else humanize(decl.name),
            tip=str(tip),
            texture=texture,
            hidden=hidden,
            location=decl.location,
            passes=self.passes,
            hdr=hdr,
            direction="direction" in notes,
            order=float(o) if "order" in notes and isinstance(o := notes["order"].args[0], int | float) else None,
            audio=str(notes["audio"].args[0]) if "audio" in notes else "",
        )

    def clamp_enum(self, decl: UniformDecl, default: Value, n: int) -> Value:
        def fix(v: Value) -> Value:
            if isinstance(v, int) and not isinstance(v, bool) and not 0 <= v < n:
                self.warn(
                    decl.location, f"default {v} of '{decl.name}' is not one of its {n} choices; using 0"
                )
                return 0
            return v

        return tuple(fix(v) for v in default) if isinstance(default, tuple) else fix(default)


def build_params(
    decls: Sequence[UniformDecl], warnings: list[ParseWarning] | None = None, pass_name: str = ""
) -> list[ParamSpec]:
    """ParamSpecs for every declaration that is not a built-in, in declaration order.

    `decls` may hold several stages of one pass: a name seen again is the same uniform, so
    the first declaration wins (a different type is reported).

    Problems (misplaced annotations, defaults outside their range) are appended to
    `warnings` when given; they never raise. The result is a pure function of the declarations
    and is kept for those seen last: a reload builds every pass again, an edit changes one.
    """
    # which entries are the same object (one seen twice is built twice, an equal copy is not)
    first: dict[int, int] = {}
    same = tuple(first.setdefault(id(d), i) for i, d in enumerate(decls))
    try:
        specs, found = _build_kept(tuple(decls), same, pass_name)
    except TypeError:  # an unhashable annotation argument: build without keeping
        specs, found = _build(decls, pass_name)
    if warnings is not None:
        warnings.extend(found)
    return list(specs)


@functools.lru_cache(maxsize=256)
def _build_kept(
    decls: tuple[UniformDecl, ...], same: tuple[int, ...], pass_name: str
) -> tuple[tuple[ParamSpec, ...], tuple[ParseWarning, ...]]:
    return _build(decls, pass_name)


def _build(decls: Sequence[UniformDecl], pass_name: str) -> tuple[tuple[ParamSpec, ...], tuple[ParseWarning, ...]]:
    warnings: list[ParseWarning] = []
    builder = _Builder(warnings, pass_name)
    out: list[ParamSpec] = []
    seen: dict[str, UniformDecl] = {}
    for decl in decls:
        if is_builtin(decl.name):
            builder.check_builtin(decl)
            continue
        first = seen.setdefault(decl.name, decl)
        if first is not decl:  # the same uniform in another stage of the pass: one value
            if (first.type, first.array_size) != (decl.type, decl.array_size):
                builder.warn(
                    decl.location,
                    f"'{decl.name}' is a {decl.type} here but a {first.type} at {first.location}; "
                    "the first declaration wins",
                )
            continue
        spec = builder.build(decl)
        if spec is not None:
            out.append(spec)
    return tuple(out), tuple(warnings)


def merge_params(
    per_pass: Sequence[Sequence[ParamSpec]], warnings: list[ParseWarning] | None = None
) -> list[ParamSpec]:
    """One parameter per name across passes: the first declaration wins, passes accumulate.

    A uniform of the same name is one value for the whole effect. A later declaration of a
    different type or array size is reported in `warnings` and otherwise ignored.
    """
    merged: dict[str, ParamSpec] = {}
    for specs in per_pass:
        for spec in specs:
            first = merged.get(spec.name)
            if first is None:
                merged[spec.name] = spec
                continue
            if (first.type, first.array_size) != (spec.type, spec.array_size) and warnings is not None:
                where = spec.location or first.location or SourceLocation("<effect>", 0)
                warnings.append(
                    ParseWarning(
                        where,
                        f"'{spec.name}' is a {spec.type} here but a {first.type} in "
                        f"{', '.join(first.passes) or 'an earlier pass'}"
                        f"{f' ({first.location})' if first.location else ''}; the first declaration wins",
                    )
                )
            passes = first.passes + tuple(p for p in spec.passes if p not in first.passes)
            active = first.active or spec.active
            merged[spec.name] = replace(
                first,
                passes=passes,
                active=active,
                inactive_reason="" if active else first.inactive_reason,
            )
    return list(merged.values())


def mark_active(
    params: Sequence[ParamSpec],
    active_names: Collection[str],
    reason: str = "optimised out by the shader compiler",
) -> list[ParamSpec]:
    """Flag parameters the linked program does not use; they keep their widget (greyed out).

    Array uniforms count as active under either introspection spelling, `w` or `w[0]`.
    """
    out: list[ParamSpec] = []
    for p in params:
        active = p.name in active_names or f"{p.name}[0]" in active_names
        out.append(replace(p, active=active, inactive_reason="" if active else reason))
    return out
