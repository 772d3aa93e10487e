"""Read every `uniform` declaration of GLSL source, with its default and annotations.

The UI is driven from source, not from program introspection: the compiler drops unused
uniforms and a slider must not vanish because a branch is temporarily dead (DESIGN.md,
"Uniforms become parameters"). So this is a small, forgiving scanner, not a compiler: it
strips comments, skips preprocessor lines (all `#if` branches are read), keeps track of
`#line N S` so every result points into the original file, and turns problems into
warnings. Rules for users are in docs/annotations.md.
"""

from __future__ import annotations

import bisect
import math
import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from fxlab.params.spec import GLSL_TYPES, GlslType, SourceLocation, Value
from fxlab.shaders.annotations import COMMENT, Annotation, ParseWarning, parse_annotations

__all__ = ["Annotation", "ParseWarning", "UniformDecl", "parse_uniforms"]


@dataclass(frozen=True)
class UniformDecl:
    """One declared uniform name. `default` is None when there is no usable initializer."""

    name: str
    type: str
    array_size: int | None
    default: Value | None
    annotations: tuple[Annotation, ...]
    location: SourceLocation


# --------------------------------------------------------------------------- scanning

_TOKEN = re.compile(
    r"""
     (?P<nl>\n)
    |(?P<ws>[ \t\r\f\v]+)
    |(?P<lc>//[^\n]*)
    |(?P<bc>/\*.*?\*/)
    |(?P<bcu>/\*)
    |(?P<num>0[xX][0-9a-fA-F]*[uU]?|(?:\d+\.\d*|\.\d+|\d+)(?:[eE][+-]?\d+)?(?:lf|LF|[fFuU])?)
    |(?P<id>[A-Za-z_]\w*)
    |(?P<p>.)
    """,
    re.VERBOSE | re.DOTALL,
)


@dataclass(frozen=True)
class _Tok:
    text: str
    kind: str  # "id", "num" or "p" (punctuation)
    line: int  # physical line, 0-based
    pos: int  # offset in the text
    index: int = 0  # position in the token list


@dataclass(frozen=True)
class _Comment:
    text: str  # without the // or /* */ markers
    line: int
    pos: int
    doc: bool  # a `///` line comment


LINE_STRIDE_MIN = 100_000
"""Smallest stride of the `#line S * stride + n S` encoding written by fxlab.shaders.source."""


class _Scan:
    """Tokens, comments and directives of a text, plus the physical-line to file mapping."""

    def __init__(self, text: str, files: Sequence[str], line_stride: int | None) -> None:
        self.files = files
        self.line_stride = line_stride
        self.legacy = False  # '#version' below 330 (desktop): the line after '#line N' is N + 1
        self.tokens: list[_Tok] = []
        self.comments: list[_Comment] = []
        self.code_lines: set[int] = set()
        self.doc_lines: dict[int, _Comment] = {}
        self.defines: dict[str, list[_Tok]] = {}
        self.warnings: list[ParseWarning] = []
        self._line_starts: list[int] = [0]  # physical lines where a #line mapping starts
        self._line_map: list[tuple[int, int]] = [(1, 0)]  # (line number, source) at that start
        self._run(text)
        self.comment_pos = [c.pos for c in self.comments]

    def locate(self, physical: int) -> SourceLocation:
        k = bisect.bisect_right(self._line_starts, physical) - 1
        line, source = self._line_map[k]
        path = self.files[source] if 0 <= source < len(self.files) else f"<source {source}>"
        return SourceLocation(path, line + physical - self._line_starts[k])

    def _run(self, text: str) -> None:
        line = 0
        line_start = True
        pos = 0
        n = len(text)
        while pos < n:
            if line_start and text[pos] == "#":
                pos, line = self._directive(text, pos, line)
                continue
            m = _TOKEN.match(text, pos)
            assert m is not None  # the last alternative matches any character
            kind = m.lastgroup
            value = m.group()
            if kind == "nl":
                line += 1
                line_start = True
            elif kind == "ws":
                pass
            elif kind == "lc":
                body = value[2:].rstrip("\r")
                doc = value.startswith("///") and not value.startswith("////")
                comment = _Comment(body, line, pos, doc)
                self.comments.append(comment)
                if doc and line not in self.code_lines:
                    self.doc_lines[line] = comment
            elif kind in ("bc", "bcu"):
                if kind == "bcu":
                    value = text[pos:]
                    self.warnings.append(ParseWarning(self.locate(line), "unterminated /* comment"))
                    body = value[2:]
                else:
                    body = value[2:-2]
                self.comments.append(_Comment(body, line, pos, False))
                line += value.count("\n")
            else:
                assert kind is not None
                self.tokens.append(_Tok(value, kind, line, pos, len(self.tokens)))
                self.code_lines.add(line)
                self.doc_lines.pop(line, None)
                line_start = False
            pos = m.end()

    def _directive(self, text: str, pos: int, line: int) -> tuple[int, int]:
        """Consume one preprocessor line (with `\\` continuations); note #line and #define."""
        j = pos
        n = len(text)
        while j < n:
            if text.startswith("/*", j):
                k = text.find("*/", j + 2)
                j = n if k < 0 else k + 2
            elif text.startswith("//", j):
                k = text.find("\n", j)
                j = n if k < 0 else k
            elif text[j] == "\n":
                if text[pos:j].rstrip("\r").endswith("\\"):
                    j += 1
                else:
                    break
            else:
                j += 1
        raw = text[pos:j]
        first = line
        line += raw.count("\n")
        for ln in range(first, line + 1):
            self.code_lines.add(ln)
            self.doc_lines.pop(ln, None)
        body = re.sub(r"/\*.*?\*/|//[^\n]*", " ", raw, flags=re.DOTALL)
        body = re.sub(r"\\\r?\n", " ", body)
        m = re.match(r"#\s*(\w+)\s*(.*)", body, re.DOTALL)
        if m is not None:
            word, rest = m.group(1), m.group(2).strip()
            if word == "line":
                self._line(rest, first, line)
            elif word == "define":
                self._define(rest)
            elif word == "version":
                v = re.fullmatch(r"(\d+)\s*(\w*)", rest)
                if v is not None:  # ES (and ES 1.00, written 100) always counts the modern way
                    number = int(v.group(1))
                    self.legacy = v.group(2) != "es" and number != 100 and number < 330
        return j, line

    def _line(self, rest: str, first: int, last: int) -> None:
        m = re.fullmatch(r"(\d+)(?:\s+(\d+))?", rest)
        if m is None:
            self.warnings.append(ParseWarning(self.locate(first), f"cannot read '#line {rest}'; ignored"))
            return
        source = int(m.group(2)) if m.group(2) is not None else self._line_map[-1][1]
        number = int(m.group(1)) + (1 if self.legacy else 0)
        if source > 0:  # fxlab's expander also encodes S into N as S * stride + n
            stride = self.line_stride or LINE_STRIDE_MIN
            while self.line_stride is None and number // stride > source:
                stride *= 10
            if number // stride == source:
                number %= stride
        self._line_starts.append(last + 1)
        self._line_map.append((number, source))

    def _define(self, rest: str) -> None:
        """Keep object-like macros so `float w[N]` and `= PI * 2.0` can be evaluated."""
        m = re.match(r"([A-Za-z_]\w*)(\(?)(.*)", rest, re.DOTALL)
        if m is None or m.group(2) or m.group(1) in self.defines:
            return  # function-like, or already defined in an earlier #if branch: first wins
        self.defines[m.group(1)] = _lex(m.group(3))


def _lex(text: str) -> list[_Tok]:
    """Tokens of a comment-free snippet (a macro body)."""
    out: list[_Tok] = []
    for m in _TOKEN.finditer(text):
        kind = m.lastgroup
        if kind in ("num", "id", "p"):
            assert kind is not None
            out.append(_Tok(m.group(), kind, 0, m.start(), len(out)))
    return out


# ------------------------------------------------------------------------ evaluation

Scalar = bool | int | float


@dataclass(frozen=True)
class _Const:
    """A constant value during evaluation: flattened components, or array elements."""

    type: GlslType
    comps: tuple[Scalar, ...] = ()
    elements: tuple[_Const, ...] | None = None


class _NotConst(Exception):
    """The initializer is beyond this evaluator; the message says why."""


_VEC_PREFIX = {"float": "vec", "int": "ivec", "uint": "uvec", "bool": "bvec"}


def _type_with_base(t: GlslType, base: str) -> GlslType:
    if t.components == 1:
        return GLSL_TYPES[base]
    if t.is_matrix:
        if base != "float":
            raise _NotConst("integer matrices do not exist")
        return t
    return GLSL_TYPES[f"{_VEC_PREFIX[base]}{t.components}"]


def _convert(value: Scalar, base: str) -> Scalar:
    if base == "float":
        return float(value)
    if base == "int":
        return int(value)
    if base == "uint":
        return int(value) % 2**32
    return bool(value)


def _promote(a: str, b: str) -> str:
    if "bool" in (a, b):
        raise _NotConst("arithmetic on bool")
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
        raise _NotConst("division by zero")
    elif base == "float":
        r = x / y if op == "/" else math.fmod(x, y)
    elif op == "/":
        r = int(x / y)  # GLSL integer division truncates toward zero
    else:
        r = int(math.fmod(x, y))
    return _convert(r, base)


def _binop(op: str, a: _Const, b: _Const) -> _Const:
    if a.elements is not None or b.elements is not None:
        raise _NotConst("arithmetic on arrays")
    base = _promote(a.type.base, b.type.base)
    if a.type.components == 1 and b.type.components == 1:
        t = GLSL_TYPES[base]
        xs, ys = a.comps, b.comps
    elif a.type.components == 1:
        t = _type_with_base(b.type, base)
        xs, ys = a.comps * b.type.components, b.comps
    elif b.type.components == 1:
        t = _type_with_base(a.type, base)
        xs, ys = a.comps, b.comps * a.type.components
    else:
        if (a.type.components, a.type.is_matrix) != (b.type.components, b.type.is_matrix):
            raise _NotConst(f"{a.type.name} {op} {b.type.name}")
        if op == "*" and a.type.is_matrix:
            raise _NotConst("matrix products are not evaluated")
        t = _type_with_base(a.type, base)
        xs, ys = a.comps, b.comps
    if op == "%" and base == "float":
        raise _NotConst("% on float")
    return _Const(
        t, tuple(_arith(op, _convert(x, base), _convert(y, base), base) for x, y in zip(xs, ys, strict=True))
    )


def _construct(t: GlslType, args: list[_Const]) -> _Const:
    if t.is_sampler:
        raise _NotConst("samplers have no constructor")
    if not args:
        raise _NotConst(f"{t.name}() needs arguments")
    if any(a.elements is not None for a in args):
        raise _NotConst(f"array argument to {t.name}()")
    n = t.components
    if n == 1:
        return _Const(t, (_convert(args[0].comps[0], t.base),))
    if t.is_matrix:
        cols, rows = t.columns, n // t.columns
        if len(args) == 1 and args[0].type.components == 1:
            s = float(args[0].comps[0])
            return _Const(t, tuple(s if c == r else 0.0 for c in range(cols) for r in range(rows)))
        if len(args) == 1 and args[0].type.is_matrix:
            src = args[0].type
            scols, srows = src.columns, src.components // src.columns
            out = [1.0 if c == r else 0.0 for c in range(cols) for r in range(rows)]
            for c in range(min(cols, scols)):
                for r in range(min(rows, srows)):
                    out[c * rows + r] = float(args[0].comps[c * srows + r])
            return _Const(t, tuple(out))
    elif len(args) == 1 and args[0].type.components == 1:
        return _Const(t, (_convert(args[0].comps[0], t.base),) * n)
    flat = [c for a in args for c in a.comps]
    if len(flat) < n:
        raise _NotConst(f"{t.name}() needs {n} components, got {len(flat)}")
    return _Const(t, tuple(_convert(c, t.base) for c in flat[:n]))


def _map1(f: Callable[[float], float]) -> Callable[[list[_Const]], _Const]:
    def apply(args: list[_Const]) -> _Const:
        if len(args) != 1 or args[0].elements is not None:
            raise _NotConst("wrong arguments")
        t = _type_with_base(args[0].type, "float")
        return _Const(t, tuple(f(float(c)) for c in args[0].comps))

    return apply


def _mapn(f: Callable[..., float], arity: int) -> Callable[[list[_Const]], _Const]:
    def apply(args: list[_Const]) -> _Const:
        if len(args) != arity or any(a.elements is not None for a in args):
            raise _NotConst("wrong arguments")
        size = max(a.type.components for a in args)
        shape = next(a.type for a in args if a.type.components == size)
        cols = []
        for a in args:
            if a.type.components not in (1, size):
                raise _NotConst("mismatched argument sizes")
            cols.append([float(c) for c in a.comps] * (size if a.type.components == 1 else 1))
        t = _type_with_base(shape, "float")
        return _Const(t, tuple(f(*vals) for vals in zip(*cols, strict=True)))

    return apply


def _normalize(args: list[_Const]) -> _Const:
    if len(args) != 1 or args[0].elements is not None:
        raise _NotConst("wrong arguments")
    length = math.sqrt(sum(float(c) ** 2 for c in args[0].comps))
    if length == 0:
        raise _NotConst("normalize of a zero vector")
    t = _type_with_base(args[0].type, "float")
    return _Const(t, tuple(float(c) / length for c in args[0].comps))


def _length(args: list[_Const]) -> _Const:
    if len(args) != 1 or args[0].elements is not None:
        raise _NotConst("wrong arguments")
    return _Const(GLSL_TYPES["float"], (math.sqrt(sum(float(c) ** 2 for c in args[0].comps)),))


_FUNCTIONS: dict[str, Callable[[list[_Const]], _Const]] = {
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


def _literal(text: str) -> _Const:
    low = text.lower()
    if low.startswith("0x"):
        digits = low[2:].rstrip("u")
        if not digits:
            raise _NotConst(f"bad literal {text}")
        base = "uint" if low.endswith("u") else "int"
        return _Const(GLSL_TYPES[base], (_convert(int(digits, 16), base),))
    if low.endswith("u"):
        return _Const(GLSL_TYPES["uint"], (_convert(_int_literal(low[:-1]), "uint"),))
    if re.fullmatch(r"\d+", low):
        return _Const(GLSL_TYPES["int"], (_int_literal(low),))
    return _Const(GLSL_TYPES["float"], (float(re.sub(r"(lf|f)$", "", low)),))


def _int_literal(digits: str) -> int:
    if len(digits) > 1 and digits.startswith("0"):
        if not re.fullmatch(r"[0-7]+", digits):
            raise _NotConst(f"bad octal literal {digits}")
        return int(digits, 8)
    return int(digits)


class _Evaluator:
    """Recursive descent over one constant expression: literals, constructors, + - * /."""

    def __init__(self, tokens: Sequence[_Tok], scope: _Scope) -> None:
        self.toks = tokens
        self.i = 0
        self.scope = scope

    def run(self) -> _Const:
        if not self.toks:
            raise _NotConst("empty expression")
        value = self.expr()
        if self.i != len(self.toks):
            if self.peek() == ".":
                raise _NotConst("swizzles and member access are not evaluated")
            raise _NotConst(f"unexpected '{self.toks[self.i].text}'")
        return value

    def peek(self) -> str:
        return self.toks[self.i].text if self.i < len(self.toks) else ""

    def take(self, expected: str | None = None) -> _Tok:
        if self.i >= len(self.toks):
            raise _NotConst("unexpected end of expression")
        tok = self.toks[self.i]
        if expected is not None and tok.text != expected:
            raise _NotConst(f"expected '{expected}', got '{tok.text}'")
        self.i += 1
        return tok

    def expr(self) -> _Const:
        value = self.term()
        while self.peek() in ("+", "-"):
            op = self.take().text
            value = _binop(op, value, self.term())
        return value

    def term(self) -> _Const:
        value = self.unary()
        while self.peek() in ("*", "/", "%"):
            op = self.take().text
            value = _binop(op, value, self.unary())
        return value

    def unary(self) -> _Const:
        if self.peek() == "-":
            self.take()
            return _binop("*", _Const(GLSL_TYPES["int"], (-1,)), self.unary())
        if self.peek() == "+":
            self.take()
            return self.unary()
        return self.primary()

    def args(self) -> list[_Const]:
        self.take("(")
        out: list[_Const] = []
        if self.peek() == ")":
            self.take()
            return out
        while True:
            out.append(self.expr())
            tok = self.take()
            if tok.text == ")":
                return out
            if tok.text != ",":
                raise _NotConst(f"unexpected '{tok.text}'")

    def primary(self) -> _Const:
        tok = self.take()
        if tok.kind == "num":
            return _literal(tok.text)
        if tok.text in ("true", "false"):
            return _Const(GLSL_TYPES["bool"], (tok.text == "true",))
        if tok.text == "(":
            value = self.expr()
            self.take(")")
            return value
        if tok.kind != "id":
            raise _NotConst(f"unexpected '{tok.text}'")
        if tok.text in GLSL_TYPES:
            t = GLSL_TYPES[tok.text]
            if self.peek() == "[":
                self.take()
                size: int | None = None
                if self.peek() != "]":
                    size = _as_size(self.expr())
                self.take("]")
                elements = tuple(_construct(t, [a]) if a.type != t else a for a in self.args())
                if size is not None and size != len(elements):
                    raise _NotConst(f"{t.name}[{size}] given {len(elements)} elements")
                return _Const(t, (), elements)
            return _construct(t, self.args())
        if tok.text in _FUNCTIONS and self.peek() == "(":
            try:
                return _FUNCTIONS[tok.text](self.args())
            except (ValueError, OverflowError, ZeroDivisionError) as exc:
                raise _NotConst(f"{tok.text}(): {exc}") from None
        if self.peek() in ("(", "."):
            raise _NotConst(f"'{tok.text}{self.peek()}' is not evaluated")
        return self.scope.lookup(tok.text)


def _as_size(value: _Const) -> int:
    if value.elements is not None or value.type.components != 1 or value.type.base not in ("int", "uint"):
        raise _NotConst("array size must be an integer")
    size = int(value.comps[0])
    if size <= 0:
        raise _NotConst(f"array size must be positive, got {size}")
    return size


class _Scope:
    """Names usable in initializers: earlier global `const`s and object-like `#define`s."""

    def __init__(self, defines: dict[str, list[_Tok]]) -> None:
        self.defines = defines
        self.consts: dict[str, _Const] = {}
        self._expanding: set[str] = set()

    def lookup(self, name: str) -> _Const:
        if name in self.consts:
            return self.consts[name]
        if name in self.defines and name not in self._expanding:
            self._expanding.add(name)
            try:
                return _Evaluator(self.defines[name], self).run()
            finally:
                self._expanding.discard(name)
        raise _NotConst(f"'{name}' is not a known constant")

    def evaluate(self, tokens: Sequence[_Tok]) -> _Const:
        try:
            return _Evaluator(tokens, self).run()
        except RecursionError:
            raise _NotConst("expression nested too deeply") from None
        except OverflowError:
            raise _NotConst("number out of range") from None


def _to_value(c: _Const, t: GlslType, array_size: int | None) -> Value:
    """Convert an evaluated initializer to the declared type, as GLSL's implicit rules allow."""
    if array_size is not None:
        if c.elements is None:
            raise _NotConst(f"an array needs an array initializer, got {c.type.name}")
        if len(c.elements) != array_size:
            raise _NotConst(f"array of {array_size} given {len(c.elements)} elements")
        return tuple(_to_value(e, t, None) for e in c.elements)
    if c.elements is not None:
        raise _NotConst(f"array initializer for a {t.name}")
    if (c.type.components, c.type.columns, c.type.is_matrix) != (t.components, t.columns, t.is_matrix):
        raise _NotConst(f"cannot initialise a {t.name} with a {c.type.name}")
    src, dst = c.type.base, t.base
    if src != dst and (src, dst) not in (("int", "uint"), ("int", "float"), ("uint", "float")):
        raise _NotConst(f"no implicit conversion from {c.type.name} to {t.name}")
    comps = tuple(_convert(x, dst) for x in c.comps)
    if any(isinstance(x, float) and not math.isfinite(x) for x in comps):
        raise _NotConst("value is not finite")
    return comps[0] if t.components == 1 else comps


# --------------------------------------------------------------------------- parsing

_QUALIFIERS = frozenset(
    {
        *("const", "highp", "mediump", "lowp", "precise", "invariant", "flat", "smooth"),
        *("noperspective", "centroid", "coherent", "volatile", "restrict", "readonly", "writeonly"),
    }
)


def _split_top(tokens: Sequence[_Tok], sep: str) -> list[list[_Tok]]:
    """Split at `sep` tokens outside parentheses and brackets."""
    parts: list[list[_Tok]] = [[]]
    depth = 0
    for t in tokens:
        if t.text in "([":
            depth += 1
        elif t.text in ")]":
            depth -= 1
        if t.text == sep and depth == 0:
            parts.append([])
        else:
            parts[-1].append(t)
    return parts


def _skip_parens(tokens: Sequence[_Tok], i: int) -> int:
    """Index after the `)` matching the `(` at i (or the end)."""
    depth = 0
    while i < len(tokens):
        if tokens[i].text == "(":
            depth += 1
        elif tokens[i].text == ")":
            depth -= 1
            if depth == 0:
                return i + 1
        i += 1
    return i


def _qualifiers(tokens: Sequence[_Tok]) -> tuple[set[str], int]:
    """Leading qualifiers of a statement (layout(...) skipped) and the index after them."""
    found: set[str] = set()
    i = 0
    while i < len(tokens):
        text = tokens[i].text
        if text == "layout" and i + 1 < len(tokens) and tokens[i + 1].text == "(":
            i = _skip_parens(tokens, i + 1)
        elif text == "uniform" or text in _QUALIFIERS:
            found.add(text)
            i += 1
        else:
            break
    return found, i


class _Parser:
    def __init__(self, text: str, files: Sequence[str], line_stride: int | None) -> None:
        self.scan = _Scan(text, files, line_stride)
        self.warnings = self.scan.warnings
        self.scope = _Scope(self.scan.defines)
        self.decls: dict[str, UniformDecl] = {}

    def warn(self, tok: _Tok, message: str) -> None:
        self.warnings.append(ParseWarning(self.scan.locate(tok.line), message))

    def run(self) -> list[UniformDecl]:
        toks = self.scan.tokens
        cur: list[_Tok] = []
        i = 0
        while i < len(toks):
            t = toks[i]
            if t.text == "{":
                quals, after = _qualifiers(cur)
                block = "uniform" in quals
                if block:
                    name = cur[after].text if after < len(cur) else "?"
                    self.warn(t, f"uniform block '{name}' skipped: its members do not become parameters")
                depth = 0
                while i < len(toks):
                    if toks[i].text == "{":
                        depth += 1
                    elif toks[i].text == "}":
                        depth -= 1
                        if depth == 0:
                            break
                    i += 1
                i += 1
                if block:  # the instance name and ';' of the block
                    while i < len(toks) and toks[i].text not in (";", "{", "}"):
                        i += 1
                    if i < len(toks) and toks[i].text == ";":
                        i += 1
                cur = []
                continue
            if t.text == "}":
                cur = []
            elif t.text == ";":
                self.statement(cur, t)
                cur = []
            else:
                cur.append(t)
            i += 1
        if cur and "uniform" in _qualifiers(cur)[0]:
            self.warn(cur[0], "declaration is missing its ';' and was skipped")
        return list(self.decls.values())

    def statement(self, toks: list[_Tok], end: _Tok) -> None:
        quals, i = _qualifiers(toks)
        is_uniform = "uniform" in quals
        if not is_uniform and "const" not in quals:
            return
        if i >= len(toks):
            return
        type_tok = toks[i]
        if type_tok.text not in GLSL_TYPES:
            if is_uniform:
                self.warn(type_tok, f"uniform of type '{type_tok.text}' cannot become a parameter; skipped")
            return
        t = GLSL_TYPES[type_tok.text]
        i += 1
        type_array: int | None = None
        if i < len(toks) and toks[i].text == "[":
            close = next((k for k in range(i, len(toks)) if toks[k].text == "]"), len(toks))
            type_array = self.array_size(toks[i + 1 : close], toks[i]) if close > i + 1 else -1
            if type_array is None:
                if is_uniform:
                    self.warn(type_tok, "declaration skipped: its array size is unknown")
                return
            i = close + 1
        annotations = self.annotations(toks, end) if is_uniform else ()
        for part in _split_top(toks[i:], ","):
            self.declarator(part, t, type_array, annotations, is_uniform, type_tok)

    def array_size(self, tokens: Sequence[_Tok], at: _Tok) -> int | None:
        try:
            return _as_size(self.scope.evaluate(tokens))
        except _NotConst as exc:
            self.warn(at, f"cannot evaluate array size: {exc}")
            return None

    def declarator(
        self,
        part: list[_Tok],
        t: GlslType,
        type_array: int | None,
        annotations: tuple[Annotation, ...],
        is_uniform: bool,
        type_tok: _Tok,
    ) -> None:
        if not part or part[0].kind != "id":
            if is_uniform:
                self.warn(part[0] if part else type_tok, "cannot read a uniform name here; skipped")
            return
        name_tok = part[0]
        name = name_tok.text
        j = 1
        size = type_array  # -1: implicit size, None: not an array
        if j < len(part) and part[j].text == "[":
            if type_array is not None:
                if is_uniform:
                    self.warn(name_tok, f"arrays of arrays are not supported; '{name}' skipped")
                return
            close = next((k for k in range(j, len(part)) if part[k].text == "]"), len(part))
            size = self.array_size(part[j + 1 : close], part[j]) if close > j + 1 else -1
            if size is None:  # unreadable size: a wrong shape is worse than a warning
                if is_uniform:
                    self.warn(name_tok, f"'{name}' skipped: its array size is unknown")
                return
            j = close + 1
        if j < len(part) and part[j].text == "[":
            if is_uniform:
                self.warn(name_tok, f"arrays of arrays are not supported; '{name}' skipped")
            return
        init = part[j + 1 :] if j < len(part) and part[j].text == "=" else None
        if init is None and j < len(part):
            if is_uniform:
                self.warn(part[j], f"unexpected '{part[j].text}' after '{name}'; declaration skipped")
            return
        default: Value | None = None
        if init is not None:
            try:
                c = self.scope.evaluate(init)
                if size == -1 and c.elements is not None:
                    size = len(c.elements)
                default = _to_value(c, t, size)
                if not is_uniform:
                    self.scope.consts.setdefault(name, _construct(t, [c]) if c.elements is None else c)
            except _NotConst as exc:
                if is_uniform:
                    self.warn(
                        name_tok, f"default of '{name}' not evaluated ({exc}); using the type's default"
                    )
        if not is_uniform:
            return
        if t.is_sampler and default is not None:
            default = None
        if size == -1:
            self.warn(name_tok, f"'{name}' is an unsized array; skipped")
            return
        decl = UniformDecl(name, t.name, size, default, annotations, self.scan.locate(name_tok.line))
        self.add(decl)

    def add(self, decl: UniformDecl) -> None:
        first = self.decls.get(decl.name)
        if first is None:
            self.decls[decl.name] = decl
            return
        if (first.type, first.array_size, first.default) == (decl.type, decl.array_size, decl.default):
            return  # the same declaration in another #if branch
        shape = decl.type + (f"[{decl.array_size}]" if decl.array_size is not None else "")
        self.warnings.append(
            ParseWarning(
                decl.location,
                f"'{decl.name}' declared again as {shape} with default {decl.default!r} "
                f"(first at {first.location}); keeping the first declaration",
            )
        )

    def annotations(self, toks: list[_Tok], end: _Tok) -> tuple[Annotation, ...]:
        """Annotations of a statement: `///` lines above, comments inside, comment after `;`."""
        scan = self.scan
        start = toks[0] if toks else end
        chosen: list[_Comment] = []
        prev = scan.tokens[start.index - 1] if start.index > 0 else None
        if prev is None or prev.line != start.line:
            above: list[_Comment] = []
            ln = start.line - 1
            while ln in scan.doc_lines:
                above.append(scan.doc_lines[ln])
                ln -= 1
            chosen.extend(reversed(above))
        nxt = scan.tokens[end.index + 1] if end.index + 1 < len(scan.tokens) else None
        lo = bisect.bisect_left(scan.comment_pos, start.pos)
        hi = bisect.bisect_left(scan.comment_pos, nxt.pos if nxt is not None else math.inf)
        for c in scan.comments[lo:hi]:
            if c.pos < end.pos or c.line == end.line:
                chosen.append(c)
        found: dict[str, Annotation] = {}
        prose: list[str] = []
        prose_loc: SourceLocation | None = None
        for c in chosen:
            loc = scan.locate(c.line)
            result = parse_annotations(c.text, loc)
            self.warnings.extend(result.warnings)
            for a in result.annotations:
                if a.name in found:
                    if found[a.name].args != a.args:
                        self.warnings.append(ParseWarning(loc, f"@{a.name} given twice; the last one wins"))
                    del found[a.name]
                found[a.name] = a
            if result.text:
                prose.append(result.text)
                prose_loc = prose_loc or loc
        out = list(found.values())
        if prose and prose_loc is not None:
            out.append(Annotation(COMMENT, (" ".join(prose),), prose_loc))
        return tuple(out)


def parse_uniforms(
    text: str, files: Sequence[str] = ("<source>",), *, line_stride: int | None = None
) -> tuple[list[UniformDecl], list[ParseWarning]]:
    """Every uniform declared in `text` (include-expanded, with `#line N S` markers).

    `files[S]` is the path of source string S. The line after `#line N S` is line N (N + 1
    under a desktop `#version` below 330, as those compilers count). A source S >= 1 whose N
    is written as `S * line_stride + n` (fxlab.shaders.source does this) means line n; the
    stride is found by itself unless given. Never raises on bad input: problems come back as
    warnings. Built-in uniforms are returned too; the parameter builder drops them.
    """
    parser = _Parser(text, files, line_stride)
    try:
        decls = parser.run()
    except RecursionError:  # absurdly nested input; keep what was read
        parser.warnings.append(
            ParseWarning(
                SourceLocation(files[0] if files else "<source>", 1),
                "input nested too deeply; parsing stopped",
            )
        )
        decls = list(parser.decls.values())
    return decls, parser.warnings
