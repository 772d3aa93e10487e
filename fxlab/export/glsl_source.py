"""Baking values into GLSL text: `uniform T name = ...;` becomes `const T name = <value>;`.

Once a look is final, a parameter is a constant: the compiler can fold it, drop dead
`if (mode == 1)` branches and unroll loops over it. This module rewrites one include-expanded
shader string. It tokenizes like fxlab.shaders.uniforms (comments and preprocessor lines are
not code; every `#if` branch is read), so a declaration in a disabled branch is baked too and
the text stays equivalent whatever the defines say. Built-in uniforms and samplers stay
uniforms; a sampler's `@texture` annotation is pointed at the exported texture. Line count is
kept, and `#line` markers become comments naming the original file and line.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass

from fxlab.export.common import ExportError, float32_text
from fxlab.params.spec import GLSL_TYPES, GlslType, ParamSpec, Value
from fxlab.shaders.builtins import is_builtin
from fxlab.shaders.glsl_scan import tokenize

_LINE_DIRECTIVE = re.compile(r"^[ \t]*#[ \t]*line[ \t]+(\d+)(?:[ \t]+(\d+))?[ \t]*$", re.MULTILINE)
_TEXTURE_NOTE = re.compile(r"""@texture\s*\(\s*(?:"[^"\n]*"|'[^'\n]*'|[^)\n]*)\s*\)""")
_PRECISION = ("highp", "mediump", "lowp")
_QUALIFIERS = frozenset(
    {"const", "precise", "invariant", "flat", "smooth", "noperspective", "centroid", *_PRECISION}
)
INT32_MIN = -(2**31)


@dataclass(frozen=True)
class _Tok:
    text: str
    kind: str
    start: int
    end: int
    line: int


@dataclass(frozen=True)
class _Comment:
    text: str
    start: int
    end: int
    line: int


def _scan(text: str) -> tuple[list[_Tok], list[_Comment]]:
    """Code tokens (preprocessor lines skipped, with their continuations) and comments, lines 0-based."""
    tokens: list[_Tok] = []
    comments: list[_Comment] = []
    for t in tokenize(text):
        end = t.start + len(t.text)
        if t.kind == "comment":
            comments.append(_Comment(t.text, t.start, end, t.line - 1))
        elif t.code:
            tokens.append(_Tok(t.text, "p" if t.kind == "op" else t.kind, t.start, end, t.line - 1))
    return tokens, comments


def _matching(tokens: list[_Tok], i: int, open_: str, close: str) -> int:
    """Index of the token closing the bracket opened at i (or the last index)."""
    depth = 0
    for k in range(i, len(tokens)):
        if tokens[k].text == open_:
            depth += 1
        elif tokens[k].text == close:
            depth -= 1
            if depth == 0:
                return k
    return len(tokens) - 1


def _statements(tokens: list[_Tok]) -> list[tuple[list[_Tok], _Tok]]:
    """Global-scope statements ending in ';' (function bodies, structs and blocks skipped)."""
    out: list[tuple[list[_Tok], _Tok]] = []
    cur: list[_Tok] = []
    i = 0
    while i < len(tokens):
        t = tokens[i]
        if t.text == "{" and not any(c.text == "=" for c in cur):
            i = _matching(tokens, i, "{", "}") + 1
            if "uniform" in (c.text for c in cur):  # a uniform block: skip its instance name and ';'
                while i < len(tokens) and tokens[i].text not in (";", "{", "}"):
                    i += 1
                i += 1
            cur = []
            continue
        if t.text == "{":  # an initializer list: part of the statement
            close = _matching(tokens, i, "{", "}")
            cur.extend(tokens[i : close + 1])
            i = close + 1
            continue
        if t.text == ";":
            out.append((cur, t))
            cur = []
        elif t.text == "}":
            cur = []
        else:
            cur.append(t)
        i += 1
    return out


def _split(tokens: list[_Tok]) -> list[list[_Tok]]:
    parts: list[list[_Tok]] = [[]]
    depth = 0
    for t in tokens:
        if t.text in "([{":
            depth += 1
        elif t.text in ")]}":
            depth -= 1
        if t.text == "," and depth == 0:
            parts.append([])
        else:
            parts[-1].append(t)
    return parts


# -- literals ---------------------------------------------------------------------------------


def _scalar(base: str, x: Value) -> str:
    if base == "bool":
        return "true" if x else "false"
    if base == "uint":
        return f"{int(x)}u"  # type: ignore[arg-type]
    if base == "int":
        return "(-2147483647 - 1)" if x == INT32_MIN else str(int(x))  # type: ignore[arg-type]
    assert isinstance(x, int | float)
    return float32_text(float(x))


def _element(t: GlslType, value: Value) -> str:
    if t.components == 1:
        return _scalar(t.base, value)
    assert isinstance(value, tuple)
    return f"{t.name}({', '.join(_scalar(t.base, c) for c in value)})"


def glsl_literal(spec: ParamSpec, value: Value) -> str:
    """A GLSL constant expression for a canonical value of `spec` (arrays as T[N](...))."""
    t = spec.glsl
    if spec.array_size is not None:
        assert isinstance(value, tuple)
        items = ", ".join(_element(t, v) for v in value)
        return f"{t.name}[{spec.array_size}]({items})"
    return _element(t, value)


# -- the rewrite ------------------------------------------------------------------------------


@dataclass
class _Edit:
    start: int
    end: int
    text: str


class _Baker:
    def __init__(
        self,
        text: str,
        params: Mapping[str, ParamSpec],
        values: Mapping[str, Value],
        textures: Mapping[str, str | None],
        where: str,
    ) -> None:
        self.text = text
        self.params = params
        self.values = values
        self.textures = textures
        self.where = where
        self.tokens, self.comments = _scan(text)
        self.edits: list[_Edit] = []
        self.errors: list[str] = []

    def run(self) -> str:
        for toks, end in _statements(self.tokens):
            self.statement(toks, end)
        if self.errors:
            raise ExportError(self.errors)
        out = self.text
        for e in sorted(self.edits, key=lambda e: e.start, reverse=True):
            out = out[: e.start] + e.text + out[e.end :]
        return out

    def statement(self, toks: list[_Tok], end: _Tok) -> None:
        quals: list[str] = []
        i = 0
        while i < len(toks):
            if toks[i].text == "layout" and i + 1 < len(toks) and toks[i + 1].text == "(":
                i = _matching(toks, i + 1, "(", ")") + 1
            elif toks[i].text == "uniform" or toks[i].text in _QUALIFIERS:
                quals.append(toks[i].text)
                i += 1
            else:
                break
        if "uniform" not in quals or i >= len(toks) or toks[i].text not in GLSL_TYPES:
            return
        t = GLSL_TYPES[toks[i].text]
        head_end = i + 1
        if head_end < len(toks) and toks[head_end].text == "[":
            head_end = _matching(toks, head_end, "[", "]") + 1
        if t.is_sampler:
            for part in _split(toks[head_end:]):
                if part and part[0].text in self.textures:
                    self.retarget(toks[0], end, part[0].text)
            return
        precision = "".join(f"{q} " for q in quals if q in _PRECISION)
        head = self.text[toks[0].start : toks[head_end - 1].end]
        pieces: list[str] = []
        baked = False
        for part in _split(toks[head_end:]):
            if not part:
                continue
            name = part[0].text
            spec = self.params.get(name)
            if spec is None or is_builtin(name) or spec.glsl.is_sampler:
                arr = self.text[part[1].start : part[-1].end] if len(part) > 1 else ""
                arr = arr.split("=", 1)[0].rstrip()
                pieces.append(f"{head} {name}{arr};")
                continue
            if spec.type != t.name:
                self.errors.append(f"{self.where}: '{name}' is declared as {t.name} here but the parameter "
                                   f"is a {spec.type}; cannot bake it")  # fmt: skip
                return
            value = self.values.get(name, spec.default)
            size = f"[{spec.array_size}]" if spec.array_size is not None else ""
            note = f" /* {spec.choices[value]} */" if spec.choices and isinstance(value, int) else ""
            pieces.append(f"const {precision}{t.name} {name}{size} = {glsl_literal(spec, value)}{note};")
            baked = True
        if baked:
            span = self.text[toks[0].start : end.end]
            self.edits.append(_Edit(toks[0].start, end.end, "\n" * span.count("\n") + " ".join(pieces)))

    def retarget(self, first: _Tok, end: _Tok, name: str) -> None:
        """Point the sampler's @texture annotation (wherever it is written) at its exported file."""
        path = self.textures[name]
        new = f'@texture("{path}")' if path else ""
        mine = [c for c in self.comments
                if first.start < c.start < end.start or (c.line == end.line and c.start > end.end)]  # fmt: skip
        line = first.line - 1
        above = {c.line: c for c in self.comments if c.text.startswith("///")}
        while line in above:
            mine.append(above[line])
            line -= 1
        found = False
        for c in mine:
            if _TEXTURE_NOTE.search(c.text):
                found = True
                text = _TEXTURE_NOTE.sub(new, c.text) if new else re.sub(_TEXTURE_NOTE.pattern + r"[ \t]*", "", c.text)
                self.edits.append(_Edit(c.start, c.end, text))
        if found or not path:
            return
        trailing = [c for c in mine if c.line == end.line and c.start > end.end and c.text.startswith("//")]
        if trailing:
            c = trailing[0]
            self.edits.append(_Edit(c.end, c.end, f" {new}"))
        else:
            self.edits.append(_Edit(end.end, end.end, f"  // {new}"))


def bake_text(
    text: str,
    params: Mapping[str, ParamSpec],
    values: Mapping[str, Value],
    textures: Mapping[str, str | None],
    where: str = "<shader>",
    locate: Callable[[int, int], str] | None = None,
) -> str:
    """`text` with every parameter uniform a constant of its value, and `#line` markers as comments.

    `textures` maps sampler names to their texture path in the export (None: none). `locate`
    turns a `#line N S` marker into "file:line" for the comment that replaces it.
    """
    baked = _Baker(text, params, values, textures, where).run()

    def line_comment(m: re.Match[str]) -> str:
        line, source = int(m.group(1)), int(m.group(2) or 0)
        name = locate(source, line) if locate else f"source {source}, line {line}"
        return f"// fxlab: from {name}"

    return _LINE_DIRECTIVE.sub(line_comment, baked)
