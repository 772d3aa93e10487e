"""Read every `uniform` declaration of GLSL source, with its default and annotations.

The UI is driven from source, not from program introspection: the compiler drops unused
uniforms and a slider must not vanish because a branch is temporarily dead (DESIGN.md,
"Uniforms become parameters"). So this is a small, forgiving reader, not a compiler: it
strips comments, skips preprocessor lines (all `#if` branches are read), keeps track of
`#line N S` so every result points into the original file, and turns problems into
warnings. Rules for users are in docs/annotations.md.

This module parses declarations and attaches their annotations; the text is scanned by
fxlab.shaders.glsl_scan and initializers are computed by fxlab.shaders.const_eval (on the
value rules of fxlab.shaders.const_values).
"""

from __future__ import annotations

import bisect
import functools
import itertools
import math
import threading
from collections import OrderedDict
from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

from fxlab import limits
from fxlab.params.spec import GLSL_TYPES, GlslType, SourceLocation, Value
from fxlab.shaders.annotations import COMMENT, Annotation, ParseWarning, parse_annotations
from fxlab.shaders.const_eval import Scope
from fxlab.shaders.const_values import NotConst, as_size, construct, to_value
from fxlab.shaders.const_values import Scalar as Scalar  # re-exported: it lived here before the split
from fxlab.shaders.glsl_scan import LINE_STRIDE_MIN as LINE_STRIDE_MIN  # re-exported, likewise
from fxlab.shaders.glsl_scan import Comment, Mark, Scan, Tok, common_prefix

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


_QUALIFIERS = frozenset(
    {
        *("const", "highp", "mediump", "lowp", "precise", "invariant", "flat", "smooth"),
        *("noperspective", "centroid", "coherent", "volatile", "restrict", "readonly", "writeonly"),
    }
)


def _split_top(tokens: Sequence[Tok], sep: str) -> list[list[Tok]]:
    """Split at `sep` tokens outside parentheses and brackets."""
    parts: list[list[Tok]] = [[]]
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


def _skip_parens(tokens: Sequence[Tok], i: int) -> int:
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


def _qualifiers(tokens: Sequence[Tok]) -> tuple[set[str], int]:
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


class _Step(NamedTuple):
    """The parser's state after a `;` statement or a closed `{}` block: the next token and how
    much had been found. Nothing before it depends on a token after it."""

    token: int
    decls: int
    consts: int
    warnings: int  # the parser's own, after the scan's


class _Parser:
    """One parse. Given the parse of an earlier text, it scans and parses on from the last
    statement the two texts share: the result is the same as a whole parse (a reload's edit
    changes one part of a stage; what comes before it is read once)."""

    def __init__(
        self, text: str, files: Sequence[str], line_stride: int | None, prior: _Parser | None = None
    ) -> None:
        self.text = text
        self.steps: list[_Step] = []
        self.start = 0
        self.decls: dict[str, UniformDecl] = {}
        self.scan: Scan
        step: _Step | None = None
        by_tokens: dict[int, Mark] = {}
        if prior is not None:
            shared = common_prefix(prior.text, text)
            marks = prior.scan.marks
            k = bisect.bisect_right(marks, shared, key=lambda m: m.pos) - 1  # last mark inside it
            by_tokens = {m.tokens: m for m in marks[: k + 1]}
            step = next((st for st in reversed(prior.steps) if st.token in by_tokens), None)
        if prior is None or step is None:
            self.scan = Scan(text, files, line_stride)
        else:
            self.scan = Scan(text, files, line_stride, resume=(prior.scan, by_tokens[step.token]))
            if self.scan.defines != prior.scan.defines:  # initializers use every #define of the text
                step = None
        self.scan_warnings = len(self.scan.warnings)
        self.warnings = self.scan.warnings
        self.scope = Scope(self.scan.defines)
        if prior is not None and step is not None:
            self.start = step.token
            self.decls = dict(itertools.islice(prior.decls.items(), step.decls))
            self.scope.consts = dict(itertools.islice(prior.scope.consts.items(), step.consts))
            first = prior.scan_warnings
            self.warnings.extend(prior.warnings[first : first + step.warnings])
        self.steps = [st for st in prior.steps if st.token <= self.start] if step is not None and prior else []

    def warn(self, tok: Tok, message: str) -> None:
        self.warnings.append(ParseWarning(self.scan.locate(tok.line), message))

    def run(self) -> list[UniformDecl]:
        toks = self.scan.tokens
        cur: list[Tok] = []
        i = self.start
        steps, decls, consts, warnings = self.steps, self.decls, self.scope.consts, self.warnings
        base = self.scan_warnings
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
                closed = i < len(toks)  # else the block ran to the end: no step, a later '}' ends it
                i += 1
                if block:  # the instance name and ';' of the block
                    while i < len(toks) and toks[i].text not in (";", "{", "}"):
                        i += 1
                    closed = closed and i < len(toks) and toks[i].text == ";"  # else read one token on
                    if i < len(toks) and toks[i].text == ";":
                        i += 1
                if closed:
                    steps.append(_Step(i, len(decls), len(consts), len(warnings) - base))
                cur = []
                continue
            if t.text == "}":
                cur = []
            elif t.text == ";":
                self.statement(cur, t)
                cur = []
                steps.append(_Step(i + 1, len(decls), len(consts), len(warnings) - base))
            else:
                cur.append(t)
            i += 1
        if cur and "uniform" in _qualifiers(cur)[0]:
            self.warn(cur[0], "declaration is missing its ';' and was skipped")
        return list(self.decls.values())

    def statement(self, toks: list[Tok], end: Tok) -> None:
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
                    self.warn(type_tok, "declaration skipped: its array size is unknown or over the limit")
                return
            i = close + 1
        annotations = self.annotations(toks, end) if is_uniform else ()
        for part in _split_top(toks[i:], ","):
            self.declarator(part, t, type_array, annotations, is_uniform, type_tok)

    def array_size(self, tokens: Sequence[Tok], at: Tok) -> int | None:
        try:
            n = as_size(self.scope.evaluate(tokens))
        except NotConst as exc:
            self.warn(at, f"cannot evaluate array size: {exc}")
            return None
        limit = limits.UNIFORM_ARRAY_ELEMENTS  # its defaults would be built element by element
        if n > limit.value:
            self.warn(at, limit.message("the uniform array", n))
            return None
        return n

    def declarator(
        self,
        part: list[Tok],
        t: GlslType,
        type_array: int | None,
        annotations: tuple[Annotation, ...],
        is_uniform: bool,
        type_tok: Tok,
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
                    self.warn(name_tok, f"'{name}' skipped: its array size is unknown or over the limit")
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
                default = to_value(c, t, size)
                if not is_uniform:
                    self.scope.consts.setdefault(name, construct(t, [c]) if c.elements is None else c)
            except NotConst as exc:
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

    def annotations(self, toks: list[Tok], end: Tok) -> tuple[Annotation, ...]:
        """Annotations of a statement: `///` lines above, comments inside, comment after `;`."""
        scan = self.scan
        start = toks[0] if toks else end
        chosen: list[Comment] = []
        prev = scan.tokens[start.order - 1] if start.order > 0 else None
        if prev is None or prev.line != start.line:
            above: list[Comment] = []
            ln = start.line - 1
            while ln in scan.doc_lines:
                above.append(scan.doc_lines[ln])
                ln -= 1
            chosen.extend(reversed(above))
        nxt = scan.tokens[end.order + 1] if end.order + 1 < len(scan.tokens) else None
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

    The result is a pure function of the arguments (and the array-size limit) and is kept for
    the texts seen last: a reload re-reads every pass, but an edit changes one of them. A text
    that starts like one parsed recently is read on from the last statement they share.
    """
    decls, warnings = _parse_uniforms(text, tuple(files), line_stride, limits.UNIFORM_ARRAY_ELEMENTS.value)
    return list(decls), list(warnings)


_RECENT: OrderedDict[tuple[tuple[str, ...], int | None, int], list[_Parser]] = OrderedDict()
_RECENT_KEYS, _RECENT_PER_KEY = 32, 2  # (files, stride, limit) seen last; parses kept for each
_RECENT_LOCK = threading.Lock()


@functools.lru_cache(maxsize=128)
def _parse_uniforms(
    text: str, files: tuple[str, ...], line_stride: int | None, array_limit: int
) -> tuple[tuple[UniformDecl, ...], tuple[ParseWarning, ...]]:
    key = (files, line_stride, array_limit)
    with _RECENT_LOCK:
        kept = list(_RECENT.get(key, ()))
    prior = max(kept, key=lambda p: common_prefix(p.text, text), default=None)
    parser = _Parser(text, files, line_stride, prior)
    try:
        decls = parser.run()
        with _RECENT_LOCK:
            same = _RECENT.setdefault(key, [])
            same.append(parser)
            del same[:-_RECENT_PER_KEY]
            _RECENT.move_to_end(key)
            while len(_RECENT) > _RECENT_KEYS:
                _RECENT.popitem(last=False)
    except RecursionError:  # absurdly nested input; keep what was read
        parser.warnings.append(
            ParseWarning(
                SourceLocation(files[0] if files else "<source>", 1),
                "input nested too deeply; parsing stopped",
            )
        )
        decls = list(parser.decls.values())
    return tuple(decls), tuple(parser.warnings)
