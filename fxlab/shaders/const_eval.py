"""Evaluate the constant expression of a GLSL initializer or array size, from scanner tokens.

A uniform's default is its initializer, so `= vec3(PI * 0.5, radians(30.0), 1)` has to be
computed without a compiler. This is a small recursive-descent evaluator over literals,
constructors, `+ - * / %`, a few pure built-in functions, earlier global `const`s and
object-like `#define`s (the `Scope`). What it cannot evaluate raises `NotConst`; it never
guesses a value.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Sequence

from fxlab.params.spec import GLSL_TYPES
from fxlab.shaders.const_values import Const, NotConst, as_size, binop, construct, convert, type_with_base
from fxlab.shaders.glsl_scan import Tok

__all__ = ["Scope"]


def _map1(f: Callable[[float], float]) -> Callable[[list[Const]], Const]:
    def apply(args: list[Const]) -> Const:
        if len(args) != 1 or args[0].elements is not None:
            raise NotConst("wrong arguments")
        t = type_with_base(args[0].type, "float")
        return Const(t, tuple(f(float(c)) for c in args[0].comps))

    return apply


def _mapn(f: Callable[..., float], arity: int) -> Callable[[list[Const]], Const]:
    def apply(args: list[Const]) -> Const:
        if len(args) != arity or any(a.elements is not None for a in args):
            raise NotConst("wrong arguments")
        size = max(a.type.components for a in args)
        shape = next(a.type for a in args if a.type.components == size)
        cols = []
        for a in args:
            if a.type.components not in (1, size):
                raise NotConst("mismatched argument sizes")
            cols.append([float(c) for c in a.comps] * (size if a.type.components == 1 else 1))
        t = type_with_base(shape, "float")
        return Const(t, tuple(f(*vals) for vals in zip(*cols, strict=True)))

    return apply


def _normalize(args: list[Const]) -> Const:
    if len(args) != 1 or args[0].elements is not None:
        raise NotConst("wrong arguments")
    length = math.sqrt(sum(float(c) ** 2 for c in args[0].comps))
    if length == 0:
        raise NotConst("normalize of a zero vector")
    t = type_with_base(args[0].type, "float")
    return Const(t, tuple(float(c) / length for c in args[0].comps))


def _length(args: list[Const]) -> Const:
    if len(args) != 1 or args[0].elements is not None:
        raise NotConst("wrong arguments")
    return Const(GLSL_TYPES["float"], (math.sqrt(sum(float(c) ** 2 for c in args[0].comps)),))


_FUNCTIONS: dict[str, Callable[[list[Const]], Const]] = {
    "radians": _map1(math.radians),
    "degrees": _map1(math.degrees),
    "sin": _map1(math.sin),
    "cos": _map1(math.cos),
    "tan": _map1(math.tan),
    "sqrt": _map1(math.sqrt),
    "exp": _map1(math.exp),
    "exp2": _map1(lambda x: 2.0**x),
    "log": _map1(math.log),
    "log2": _map1(math.log2),
    "abs": _map1(abs),
    "floor": _map1(math.floor),
    "ceil": _map1(math.ceil),
    "fract": _map1(lambda x: x - math.floor(x)),
    "pow": _mapn(math.pow, 2),
    "min": _mapn(min, 2),
    "max": _mapn(max, 2),
    "clamp": _mapn(lambda x, lo, hi: min(max(x, lo), hi), 3),
    "mix": _mapn(lambda x, y, a: x * (1 - a) + y * a, 3),
    "normalize": _normalize,
    "length": _length,
}


def _literal(text: str) -> Const:
    low = text.lower()
    if low.startswith("0x"):
        digits = low[2:].rstrip("u")
        if not digits:
            raise NotConst(f"bad literal {text}")
        base = "uint" if low.endswith("u") else "int"
        return Const(GLSL_TYPES[base], (convert(int(digits, 16), base),))
    if low.endswith("u"):
        return Const(GLSL_TYPES["uint"], (convert(_int_literal(low[:-1]), "uint"),))
    if re.fullmatch(r"\d+", low):
        return Const(GLSL_TYPES["int"], (_int_literal(low),))
    try:
        return Const(GLSL_TYPES["float"], (float(re.sub(r"(lf|f)$", "", low)),))
    except ValueError:
        raise NotConst(f"bad literal {text}") from None


def _int_literal(digits: str) -> int:
    if not re.fullmatch(r"\d+", digits):
        raise NotConst(f"bad integer literal {digits}")  # e.g. `2.0u`: the driver will say more
    if len(digits) > 1 and digits.startswith("0"):
        if not re.fullmatch(r"[0-7]+", digits):
            raise NotConst(f"bad octal literal {digits}")
        return int(digits, 8)
    return int(digits)


class _Evaluator:
    """Recursive descent over one constant expression: literals, constructors, + - * /."""

    def __init__(self, tokens: Sequence[Tok], scope: Scope) -> None:
        self.toks = tokens
        self.i = 0
        self.scope = scope

    def run(self) -> Const:
        if not self.toks:
            raise NotConst("empty expression")
        value = self.expr()
        if self.i != len(self.toks):
            if self.peek() == ".":
                raise NotConst("swizzles and member access are not evaluated")
            raise NotConst(f"unexpected '{self.toks[self.i].text}'")
        return value

    def peek(self) -> str:
        return self.toks[self.i].text if self.i < len(self.toks) else ""

    def take(self, expected: str | None = None) -> Tok:
        if self.i >= len(self.toks):
            raise NotConst("unexpected end of expression")
        tok = self.toks[self.i]
        if expected is not None and tok.text != expected:
            raise NotConst(f"expected '{expected}', got '{tok.text}'")
        self.i += 1
        return tok

    def expr(self) -> Const:
        value = self.term()
        while self.peek() in ("+", "-"):
            op = self.take().text
            value = binop(op, value, self.term())
        return value

    def term(self) -> Const:
        value = self.unary()
        while self.peek() in ("*", "/", "%"):
            op = self.take().text
            value = binop(op, value, self.unary())
        return value

    def unary(self) -> Const:
        if self.peek() == "-":
            self.take()
            return binop("*", Const(GLSL_TYPES["int"], (-1,)), self.unary())
        if self.peek() == "+":
            self.take()
            return self.unary()
        return self.primary()

    def args(self) -> list[Const]:
        self.take("(")
        out: list[Const] = []
        if self.peek() == ")":
            self.take()
            return out
        while True:
            out.append(self.expr())
            tok = self.take()
            if tok.text == ")":
                return out
            if tok.text != ",":
                raise NotConst(f"unexpected '{tok.text}'")

    def primary(self) -> Const:
        tok = self.take()
        if tok.kind == "num":
            return _literal(tok.text)
        if tok.text in ("true", "false"):
            return Const(GLSL_TYPES["bool"], (tok.text == "true",))
        if tok.text == "(":
            value = self.expr()
            self.take(")")
            return value
        if tok.kind != "id":
            raise NotConst(f"unexpected '{tok.text}'")
        if tok.text in GLSL_TYPES:
            t = GLSL_TYPES[tok.text]
            if self.peek() == "[":
                self.take()
                size: int | None = None
                if self.peek() != "]":
                    size = as_size(self.expr())
                self.take("]")
                elements = tuple(construct(t, [a]) if a.type != t else a for a in self.args())
                if size is not None and size != len(elements):
                    raise NotConst(f"{t.name}[{size}] given {len(elements)} elements")
                return Const(t, (), elements)
            return construct(t, self.args())
        if tok.text in _FUNCTIONS and self.peek() == "(":
            try:
                return _FUNCTIONS[tok.text](self.args())
            except (ValueError, OverflowError, ZeroDivisionError) as exc:
                raise NotConst(f"{tok.text}(): {exc}") from None
        if self.peek() in ("(", "."):
            raise NotConst(f"'{tok.text}{self.peek()}' is not evaluated")
        return self.scope.lookup(tok.text)


class Scope:
    """Names usable in initializers: earlier global `const`s and object-like `#define`s."""

    def __init__(self, defines: dict[str, list[Tok]]) -> None:
        self.defines = defines
        self.consts: dict[str, Const] = {}
        self._expanding: set[str] = set()

    def lookup(self, name: str) -> Const:
        if name in self.consts:
            return self.consts[name]
        if name in self.defines and name not in self._expanding:
            self._expanding.add(name)
            try:
                return _Evaluator(self.defines[name], self).run()
            finally:
                self._expanding.discard(name)
        raise NotConst(f"'{name}' is not a known constant")

    def evaluate(self, tokens: Sequence[Tok]) -> Const:
        try:
            return _Evaluator(tokens, self).run()
        except RecursionError:
            raise NotConst("expression nested too deeply") from None
        except OverflowError:
            raise NotConst("number out of range") from None
