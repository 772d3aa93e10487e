"""Where the literals of a shader are, and which of them are tunable constants.

The scan walks the code tokens once, tracking braces (which function a literal is in),
parentheses (the call it is an argument of, or a `for`/`while` header), brackets (array
indices), the statement (`const`, `uniform`, the variable being assigned) and global
statements (so that `const float NAME = 0.5;` can become a uniform when nothing needs NAME as a
constant expression). The result is a list of candidates and the literals left alone, each
with its reason; fxlab.lift.rewrite names them and edits the text.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

from fxlab.lift.tokens import Token, number_info, tokenize

__all__ = ["Candidate", "Scan", "Skipped", "VECTORS", "scan"]

VECTORS = {"vec2": 2, "vec3": 3, "vec4": 4}
_FLOAT_TYPES = {"float": 1, **VECTORS}
_LOOPS = {"for", "while"}
_CONDITIONS = {"if", "switch"}
_KEYWORDS = _LOOPS | _CONDITIONS | {"return", "layout", "else", "do", "case"}
COLOR_WORDS = re.compile(r"col|tint|albedo|rgb|diffuse|emissi|fog|sky", re.IGNORECASE)
_MATH_CONSTANTS = (math.pi, 2 * math.pi, math.pi / 2, math.pi / 4, 1 / math.pi, 1 / (2 * math.pi),
                   math.e, math.sqrt(2), math.sqrt(3), 1 / math.sqrt(2), math.log(2))  # fmt: skip
_ASSIGN = {"=", "+=", "-=", "*=", "/="}
_STRUCTURAL = (0.0, 1.0, -1.0)  # clamps, complements, remaps: structure rather than look
HASH_FUNCTION = re.compile(r"hash|rand|hachage", re.IGNORECASE)
"""Functions named like a hash: their literals are bit patterns of noise, not looks."""
HASH_SCALE = 1000.0  # fract(x * 43758.5453): a literal this large inside fract() magnifies every ulp


@dataclass(frozen=True)
class Skipped:
    """A float literal left as it is, and why (for the summary and `fxlab lift -v`)."""

    line: int
    text: str
    reason: str  # loop bound, array index, const, global initializer, uniform default, 0, 1 or -1, ...


@dataclass
class _Frame:
    kind: str  # call, ctor, loop, cond, group
    callee: str | None
    literals: list[tuple[int, int]] | None = None  # ctor with literal-only args: (first, last) code index


@dataclass
class Candidate:
    """A literal (or literal-only vector constructor, or global const) to become a uniform."""

    first: int  # code index of the first replaced token
    last: int
    value: tuple[float, ...]
    initializer: str
    function: str | None
    target: str | None
    callee: str | None
    line: int
    const_name: str | None = None  # a global const converted in place


def is_math_constant(v: float) -> bool:
    return any(abs(abs(v) - c) < 1e-4 * c for c in _MATH_CONSTANTS)


class Scan:
    """One pass over a tokenized shader; see the module docstring."""

    def __init__(self, tokens: list[Token], lift_all: bool) -> None:
        self.tokens = tokens
        self.code = [t for t in tokens if t.code]
        self.lift_all = lift_all
        self.candidates: list[Candidate] = []
        self.skipped: list[Skipped] = []
        self.consumed: set[int] = set()
        self.globals: list[tuple[int, int]] = []  # code ranges of global statements
        self.consts: list[tuple[int, int]] = []  # code ranges of every const declaration
        self.skipped_at: list[int] = []  # code index of each skipped literal (parallel to skipped)
        self.position = [i for i, t in enumerate(tokens) if t.code]  # code index -> token index
        self.noise = self.hash_regions()  # code indices inside fract(sin(..) * 43758.5453)-style hashes

    # -- helpers ------------------------------------------------------------------------------

    def text(self, k: int) -> str:
        return self.code[k].text if 0 <= k < len(self.code) else ""

    def signed_literal(self, k: int) -> tuple[int, int, float, str] | None:
        """A number at k, with a unary minus before it absorbed: (first, last, value, text)."""
        tok = self.code[k]
        if tok.kind != "num" or tok.text.lower().startswith("0x"):
            return None
        info = number_info(tok.text)
        if info.is_double:
            return None
        first, sign = k, ""
        if self.text(k - 1) == "-" and (
            k < 2 or self.text(k - 2) == "return"
            or (self.code[k - 2].kind == "op" and self.text(k - 2) not in (")", "]", "++", "--"))
        ):  # a unary minus belongs to the value
            first, sign = k - 1, "-"
        value = -info.value if sign else info.value
        return first, k, value, sign + (info.plain if info.is_float else f"{info.value:.1f}")

    def literal_args(self, open_k: int) -> tuple[list[tuple[int, int]], int] | None:
        """Argument spans of `(` at open_k when every argument is a plain (signed) number."""
        spans: list[tuple[int, int]] = []
        k = open_k + 1
        while True:
            if self.text(k) == "-" and k + 1 < len(self.code) and self.code[k + 1].kind == "num":
                first, k = k, k + 1
            else:
                first = k
            if k >= len(self.code) or self.signed_literal(k) is None:
                return None
            spans.append((first, k))
            k += 1
            if self.text(k) == ")":
                return spans, k
            if self.text(k) != ",":
                return None
            k += 1

    def hash_regions(self) -> set[int]:
        """Code indices inside a `fract(...)` holding sin/cos or a literal >= HASH_SCALE: hash noise.

        Lifting such a literal changes nothing visible at its default in exact arithmetic, but a
        uniform is not folded or fused by the compiler as the constant was, and the hash magnifies
        the last-bit difference into different noise; so these stay as written."""
        out: set[int] = set()
        for k, tok in enumerate(self.code):
            if tok.text != "fract" or self.text(k + 1) != "(":
                continue
            depth, end = 0, k + 1
            for end in range(k + 1, len(self.code)):
                depth += self.code[end].text == "("
                depth -= self.code[end].text == ")"
                if depth == 0:
                    break
            inner = self.code[k + 2 : end]
            big = any(t.kind == "num" and not t.text.lower().startswith("0x")
                      and abs(number_info(t.text).value) >= HASH_SCALE for t in inner)  # fmt: skip
            if big or any(t.text in ("sin", "cos") for t in inner):
                out.update(range(k, end + 1))
        return out

    # -- the walk -----------------------------------------------------------------------------

    def run(self) -> None:
        brace = bracket = 0
        func: str | None = None
        pending: str | None = None
        frames: list[_Frame] = []
        stmt_start = 0
        const = uniform = False
        lhs: list[tuple[str, bool]] = []
        target: str | None = None
        for k, tok in enumerate(self.code):
            t = tok.text
            depth = len(frames)
            if t == "{":
                if brace == 0:
                    self.globals.append((stmt_start, k))
                    func = pending if self.text(k - 1) == ")" else func
                brace += 1
            elif t == "}":
                brace = max(brace - 1, 0)
                func = None if brace == 0 else func
            elif t == ";" and depth == 0 and brace == 0:
                self.globals.append((stmt_start, k))
                pending = None
            if t in ("{", "}") or (t == ";" and depth == 0):
                if const:
                    self.consts.append((stmt_start, k))
                stmt_start, const, uniform, lhs, target = k + 1, False, False, [], None
                continue
            if t == "(":
                prev = self.code[k - 1] if k else None
                name = prev.text if prev is not None and prev.kind == "id" else None
                if name in _LOOPS:
                    frames.append(_Frame("loop", name))
                elif name in _CONDITIONS:
                    frames.append(_Frame("cond", name))
                elif name in VECTORS:
                    found = self.literal_args(k)
                    ok = found is not None and len(found[0]) in (1, VECTORS[name])
                    frames.append(_Frame("ctor", name, found[0] if ok and found else None))
                elif name is not None and name not in _KEYWORDS:
                    if brace == 0 and depth == 0:
                        pending = name
                    frames.append(_Frame("call", name))
                else:
                    frames.append(_Frame("call" if self.text(k - 1) == "]" else "group", None))
            elif t == ")":
                if frames:
                    frames.pop()
            elif t == "[":
                bracket += 1
            elif t == "]":
                bracket = max(bracket - 1, 0)
            elif tok.kind == "id" and depth == 0 and bracket == 0:
                if t == "const":
                    const = True
                elif t == "uniform":
                    uniform = True
                lhs.append((t, self.text(k - 1) == "."))
            elif t in _ASSIGN and depth == 0 and bracket == 0:
                names = [n for n, dotted in lhs if not dotted and n not in _KEYWORDS]
                target = names[-1] if names else None
            elif t == "," and depth == 0 and bracket == 0:
                lhs, target = [], None
            elif tok.kind == "num" and k not in self.consumed:
                self.literal(k, func, brace, bracket, frames, const, uniform, target)

    def skip(self, k: int, reason: str) -> None:
        self.skipped.append(Skipped(self.code[k].line, self.code[k].text, reason))
        self.skipped_at.append(k)

    def literal(self, k: int, func: str | None, brace: int, bracket: int, frames: list[_Frame],
                const: bool, uniform: bool, target: str | None) -> None:  # fmt: skip
        info = number_info(self.code[k].text)
        if info.is_double:
            self.skip(k, "double")
            return
        if not info.is_float:
            return  # integers are counts, indices and sizes: never lifted
        if k in self.noise or (func is not None and HASH_FUNCTION.search(func)):
            self.skip(k, "hash noise")
            return
        if func is None or brace == 0:
            self.skip(k, "uniform default" if uniform else "global initializer")
            return
        if any(f.kind == "loop" for f in frames):
            self.skip(k, "loop bound")
            return
        if bracket:
            self.skip(k, "array index")
            return
        if const:
            self.skip(k, "const")
            return
        inner = frames[-1] if frames else None
        if inner is not None and inner.kind == "ctor" and inner.literals is not None:
            self.vector(k, inner, func, target, frames)
            return
        found = self.signed_literal(k)
        assert found is not None
        first, last, value, text = found
        if not self.tunable((value,)):
            self.skip(k, "0, 1 or -1" if value in _STRUCTURAL else "math constant")
            return
        callee = next((f.callee for f in reversed(frames) if f.callee and f.kind != "loop"), None)
        self.candidates.append(Candidate(first, last, (value,), text, func, target, callee, self.code[k].line))

    def tunable(self, values: tuple[float, ...]) -> bool:
        if self.lift_all:
            return True
        if all(v in _STRUCTURAL for v in values):
            return False
        return not any(is_math_constant(v) for v in values)

    def vector(self, k: int, frame: _Frame, func: str, target: str | None, frames: list[_Frame]) -> None:
        assert frame.literals is not None and frame.callee is not None
        for first, last in frame.literals:
            self.consumed.update(range(first, last + 1))
        parts = [self.signed_literal(last) for _, last in frame.literals]
        values = tuple(p[2] for p in parts if p is not None)
        texts = ", ".join(p[3] for p in parts if p is not None)
        dim = VECTORS[frame.callee]
        if len(values) == 1:
            values = values * dim
        if not self.tunable(values):
            self.skip(k, "0, 1 or -1" if all(v in _STRUCTURAL for v in values) else "math constant")
            return
        open_k = frame.literals[0][0] - 1
        close_k = frame.literals[-1][1] + 1
        outer = next((f.callee for f in reversed(frames[:-1]) if f.callee and f.kind != "loop"), None)
        self.candidates.append(Candidate(open_k - 1, close_k, values, f"{frame.callee}({texts})", func, target,
                                          outer, self.code[k].line))  # fmt: skip

    # -- global consts ------------------------------------------------------------------------

    def global_consts(self) -> None:
        """`const float NAME = 0.5;` (or vecN of literals) at global scope -> `uniform` in place."""
        for start, end in self.globals:
            words = [self.text(k) for k in range(start, min(start + 4, end))]
            if len(words) < 4 or words[0] != "const" or words[1] not in _FLOAT_TYPES or words[3] != "=":
                continue
            name, init = words[2], start + 4
            found = self.signed_literal(end - 1) if end - 1 >= init else None
            if self.text(init) in VECTORS and self.text(init) == words[1] and self.text(init + 1) == "(":
                args = self.literal_args(init + 1)
                if args is None or args[1] != end - 1 or len(args[0]) not in (1, VECTORS[words[1]]):
                    continue
                parts = [self.signed_literal(last) for _, last in args[0]]
                values = tuple(p[2] for p in parts if p is not None) * (VECTORS[words[1]] if len(args[0]) == 1 else 1)
                text = f"{words[1]}({', '.join(p[3] for p in parts if p is not None)})"
            elif words[1] == "float" and found is not None and found[0] == init and found[1] == end - 1:
                values, text = (found[2],), found[3]
            else:
                continue
            if not self.tunable(values):
                continue
            if self.needed_as_constant(name, (start, end)):
                self.skipped.append(Skipped(self.code[start].line, name, "const used in a constant expression"))
                self.skipped_at.append(start)
                continue
            keep = [i for i, k in enumerate(self.skipped_at) if not start <= k < end]
            self.skipped = [self.skipped[i] for i in keep]
            self.skipped_at = [self.skipped_at[i] for i in keep]
            self.candidates.append(Candidate(start, start, values, text, None, name, None,
                                              self.code[start].line, const_name=name))  # fmt: skip

    def needed_as_constant(self, name: str, own: tuple[int, int]) -> bool:
        """NAME appears where GLSL demands a constant: array sizes, other global initializers, #if."""
        word = re.compile(rf"\b{re.escape(name)}\b")
        if any(t.kind == "directive" and word.search(t.text) for t in self.tokens):
            return True
        for start, end in [*self.globals, *self.consts]:
            if (start, end) == own:
                continue
            after_eq = False
            for k in range(start, end):
                after_eq = after_eq or self.text(k) == "="
                if self.text(k) == name and (after_eq or self.text(k - 1) == "["):
                    return True
        depth = 0
        for k, tok in enumerate(self.code):
            depth += tok.text == "["
            depth -= tok.text == "]"
            if tok.text == name and (depth > 0 or self.text(k - 1) == "case"):
                return True
        return False



def scan(tokens: list[Token], lift_all: bool = False) -> Scan:
    """Candidates for lifting (in source order) and the literals kept, for one tokenized shader."""
    s = Scan(tokens, lift_all)
    s.run()
    s.global_consts()
    for tok in tokens:  # literals inside macros stay: say so
        if tok.kind == "directive" and re.match(r"#\s*define\b", tok.text):
            for inner in tokenize(tok.text[1:]):
                if inner.kind == "num" and number_info(inner.text).is_float:
                    s.skipped.append(Skipped(tok.line, inner.text, "#define"))
    s.candidates.sort(key=lambda c: c.first)
    return s
