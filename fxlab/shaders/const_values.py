"""Constant values of GLSL initializers and the language's rules for combining them.

The initializer evaluator (fxlab.shaders.const_eval) builds `Const` values; this module holds
what GLSL itself says about them, independent of any syntax: implicit conversions, scalar and
component-wise arithmetic, constructors, array sizes and the final conversion of a result to
the declared type of a uniform. Anything outside that subset raises `NotConst`, which the
parser turns into a warning.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from fxlab.params.spec import GLSL_TYPES, GlslType, Value

__all__ = ["Const", "NotConst", "Scalar", "as_size", "binop", "construct", "convert", "to_value", "type_with_base"]


Scalar = bool | int | float


@dataclass(frozen=True)
class Const:
    """A constant value during evaluation: flattened components, or array elements."""

    type: GlslType
    comps: tuple[Scalar, ...] = ()
    elements: tuple[Const, ...] | None = None


class NotConst(Exception):
    """The initializer is beyond this evaluator; the message says why."""


_VEC_PREFIX = {"float": "vec", "int": "ivec", "uint": "uvec", "bool": "bvec"}


def type_with_base(t: GlslType, base: str) -> GlslType:
    if t.components == 1:
        return GLSL_TYPES[base]
    if t.is_matrix:
        if base != "float":
            raise NotConst("integer matrices do not exist")
        return t
    return GLSL_TYPES[f"{_VEC_PREFIX[base]}{t.components}"]


def convert(value: Scalar, base: str) -> Scalar:
    if base == "float":
        return float(value)
    if base == "int":
        return int(value)
    if base == "uint":
        return int(value) % 2**32
    return bool(value)


def _promote(a: str, b: str) -> str:
    if "bool" in (a, b):
        raise NotConst("arithmetic on bool")
    if "float" in (a, b):
        return "float"
    return "uint" if "uint" in (a, b) else "int"


def _arith(op: str, x: Scalar, y: Scalar, base: str) -> Scalar:
    if op == "+":
        r: Scalar = x + y
    elif op == "-":
        r = x - y
    elif op == "*":
        r = x * y
    elif y == 0:
        raise NotConst("division by zero")
    elif base == "float":
        r = x / y if op == "/" else math.fmod(x, y)
    elif op == "/":
        r = int(x / y)  # GLSL integer division truncates toward zero
    else:
        r = int(math.fmod(x, y))
    return convert(r, base)


def binop(op: str, a: Const, b: Const) -> Const:
    if a.elements is not None or b.elements is not None:
        raise NotConst("arithmetic on arrays")
    base = _promote(a.type.base, b.type.base)
    if a.type.components == 1 and b.type.components == 1:
        t = GLSL_TYPES[base]
        xs, ys = a.comps, b.comps
    elif a.type.components == 1:
        t = type_with_base(b.type, base)
        xs, ys = a.comps * b.type.components, b.comps
    elif b.type.components == 1:
        t = type_with_base(a.type, base)
        xs, ys = a.comps, b.comps * a.type.components
    else:
        if (a.type.components, a.type.is_matrix) != (b.type.components, b.type.is_matrix):
            raise NotConst(f"{a.type.name} {op} {b.type.name}")
        if op == "*" and a.type.is_matrix:
            raise NotConst("matrix products are not evaluated")
        t = type_with_base(a.type, base)
        xs, ys = a.comps, b.comps
    if op == "%" and base == "float":
        raise NotConst("% on float")
    return Const(
        t, tuple(_arith(op, convert(x, base), convert(y, base), base) for x, y in zip(xs, ys, strict=True))
    )


def construct(t: GlslType, args: list[Const]) -> Const:
    if t.is_sampler:
        raise NotConst("samplers have no constructor")
    if not args:
        raise NotConst(f"{t.name}() needs arguments")
    if any(a.elements is not None for a in args):
        raise NotConst(f"array argument to {t.name}()")
    n = t.components
    if n == 1:
        return Const(t, (convert(args[0].comps[0], t.base),))
    if t.is_matrix:
        cols, rows = t.columns, n // t.columns
        if len(args) == 1 and args[0].type.components == 1:
            s = float(args[0].comps[0])
            return Const(t, tuple(s if c == r else 0.0 for c in range(cols) for r in range(rows)))
        if len(args) == 1 and args[0].type.is_matrix:
            src = args[0].type
            scols, srows = src.columns, src.components // src.columns
            out = [1.0 if c == r else 0.0 for c in range(cols) for r in range(rows)]
            for c in range(min(cols, scols)):
                for r in range(min(rows, srows)):
                    out[c * rows + r] = float(args[0].comps[c * srows + r])
            return Const(t, tuple(out))
    elif len(args) == 1 and args[0].type.components == 1:
        return Const(t, (convert(args[0].comps[0], t.base),) * n)
    flat = [c for a in args for c in a.comps]
    if len(flat) < n:
        raise NotConst(f"{t.name}() needs {n} components, got {len(flat)}")
    return Const(t, tuple(convert(c, t.base) for c in flat[:n]))


def as_size(value: Const) -> int:
    if value.elements is not None or value.type.components != 1 or value.type.base not in ("int", "uint"):
        raise NotConst("array size must be an integer")
    size = int(value.comps[0])
    if size <= 0:
        raise NotConst(f"array size must be positive, got {size}")
    return size


def to_value(c: Const, t: GlslType, array_size: int | None) -> Value:
    """Convert an evaluated initializer to the declared type, as GLSL's implicit rules allow."""
    if array_size is not None:
        if c.elements is None:
            raise NotConst(f"an array needs an array initializer, got {c.type.name}")
        if len(c.elements) != array_size:
            raise NotConst(f"array of {array_size} given {len(c.elements)} elements")
        return tuple(to_value(e, t, None) for e in c.elements)
    if c.elements is not None:
        raise NotConst(f"array initializer for a {t.name}")
    if (c.type.components, c.type.columns, c.type.is_matrix) != (t.components, t.columns, t.is_matrix):
        raise NotConst(f"cannot initialise a {t.name} with a {c.type.name}")
    src, dst = c.type.base, t.base
    if src != dst and (src, dst) not in (("int", "uint"), ("int", "float"), ("uint", "float")):
        raise NotConst(f"no implicit conversion from {c.type.name} to {t.name}")
    comps = tuple(convert(x, dst) for x in c.comps)
    if any(isinstance(x, float) and not math.isfinite(x) for x in comps):
        raise NotConst("value is not finite")
    return comps[0] if t.components == 1 else comps
