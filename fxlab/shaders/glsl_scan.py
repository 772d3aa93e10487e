"""fxlab's GLSL scanner: a lossless tokenizer for rewriting, and the uniform parser's forgiving scan.

`tokenize` splits text into tokens that cover it exactly (whitespace, newlines, comments,
whole preprocessor lines, numbers, names, operators): `fxlab lift`, the GLSL baker of
`fxlab export` and the initializer stripper edit source through it byte for byte. Numbers
follow the GLSL 4.x grammar with maximal munch, so `1e-3`, `.5`, `2.f`, `1.5lf`, `0x1Fu` and
`017` are single tokens and a swizzle such as `v.xy` never starts a number. An unterminated
`/*` becomes one comment token to the end, marked `unterminated`; the callers decide whether
that is an error.

`Scan` is the view the uniform parser needs:

fxlab.shaders.uniforms reads declarations from include-expanded source, so it needs more than
tokens: the comments (annotations live there, `///` doc lines included), the object-like
`#define`s (initializers and array sizes use them) and a map from each physical line back to
the file and line it came from (`#line N S`, with fxlab.shaders.source's `S * stride + n`
encoding). Preprocessor lines are skipped, never evaluated, so every `#if` branch is read.
It drops whitespace, groups malformed numbers such as `1f` into one token (so the parser can
warn about them by name) and never raises; problems become warnings. Preprocessor lines end
where `directive_end` says, for both.
"""

from __future__ import annotations

import bisect
import itertools
import re
from collections.abc import Sequence
from typing import Literal, NamedTuple

from fxlab.params.spec import SourceLocation
from fxlab.shaders.annotations import ParseWarning

__all__ = [
    "LINE_STRIDE_MIN", "Comment", "Mark", "Scan", "Tok", "Token", "TokenKind", "blank_comments", "common_prefix",
    "directive_end", "lex",
    "tokenize",
]

TokenKind = Literal["ws", "nl", "comment", "directive", "num", "id", "op"]


class Token(NamedTuple):
    kind: TokenKind
    text: str
    start: int  # offset in the source
    line: int  # 1-based line of the token's first character
    unterminated: bool = False  # a /* comment that runs to the end of the text

    @property
    def code(self) -> bool:
        """True for tokens the grammar sees (not whitespace, comments or preprocessor lines)."""
        return self.kind in ("num", "id", "op")


_NUMBER = r"""
      0[xX][0-9a-fA-F]+[uU]?                          # hex integer
    | (?:\d+\.\d*|\.\d+)(?:[eE][+-]?\d+)?(?:lf|LF|[fF])?  # fraction, optional exponent
    | \d+[eE][+-]?\d+(?:lf|LF|[fF])?                  # integer mantissa with exponent
    | \d+[uU]?                                        # decimal or octal integer
"""
# The uniform parser's numbers: also `1f`, `0x`, `2.0u` as one token, so a malformed literal is
# reported by name instead of read as a number and a stray identifier.
_FORGIVING_NUMBER = r"0[xX][0-9a-fA-F]*[uU]?|(?:\d+\.\d*|\.\d+|\d+)(?:[eE][+-]?\d+)?(?:lf|LF|[fFuU])?"
_OPERATORS = r"<<=|>>=|\+\+|--|<<|>>|<=|>=|==|!=|&&|\|\||\^\^|\+=|-=|\*=|/=|%=|&=|\|=|\^="


def _master(number: str, operators: str | None) -> re.Pattern[str]:
    """One pattern for every token kind but directives (which need the line-start rule)."""
    ops = f"(?P<op>{operators})|" if operators else ""
    return re.compile(
        rf"""(?P<nl>\n)|(?P<ws>[ \t\r\f\v]+)|(?P<lc>//[^\n]*)|(?P<bc>/\*.*?\*/)|(?P<open>/\*.*)
        |(?P<hash>\#)|(?P<num>{number})|(?P<id>[A-Za-z_]\w*)|{ops}(?P<ch>.)""",
        re.VERBOSE | re.DOTALL,
    )


_STRICT = _master(_NUMBER, _OPERATORS)
_SCAN_KIND = {"num": "num", "id": "id"}  # Scan's kind of a code token by its group; every other is "p"
_FORGIVING = _master(_FORGIVING_NUMBER, None)
_KIND: dict[str, TokenKind] = {"nl": "nl", "ws": "ws", "lc": "comment", "bc": "comment", "open": "comment",
                               "num": "num", "id": "id", "op": "op", "ch": "op", "hash": "op"}


def directive_end(text: str, pos: int) -> int:
    """End of a preprocessor line starting at pos: up to a newline not escaped by `\\`.

    A block comment opened on the line runs on to its end, as the preprocessor sees it; a
    backslash ending a `//` comment splices the next line too (splicing comes first in GLSL's
    preprocessor, as in C's).
    """
    n = len(text)
    j = pos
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
                return j
        else:
            j += 1
    return n


# A quoted name (`#include "a//b.glsl"`) first, so a `//` inside it is not a comment; then the
# tokenizer's own comment rules.
_QUOTED_OR_COMMENT = re.compile(r'"[^"\n]*"|//[^\n]*|/\*.*?\*/|/\*.*', re.DOTALL)


def blank_comments(text: str) -> str:
    """The text with every comment replaced by spaces and its newlines kept, so lines and columns
    still match the source: the include expander's view of a file (its directives, includes
    inside comments) and the peer-format translators' (declarations outside comments)."""

    def blank(m: re.Match[str]) -> str:
        value = m.group()
        return value if value.startswith('"') else re.sub(r"[^\n]", " ", value)

    return _QUOTED_OR_COMMENT.sub(blank, text)


def tokenize(text: str, *, forgiving: bool = False, directives: bool = True) -> list[Token]:
    """Split GLSL source into tokens covering it exactly (see the module docstring).

    `forgiving` is the uniform parser's mode: malformed numbers stay one token and every
    operator is one character. Without `directives` a `#` is an operator (macro bodies).
    """
    pattern = _FORGIVING if forgiving else _STRICT
    tokens: list[Token] = []
    append = tokens.append
    pos, line, n = 0, 1, len(text)
    line_start = True  # only whitespace since the last newline: a '#' starts a directive
    match, kinds = pattern.match, _KIND
    while pos < n:
        m = match(text, pos)
        assert m is not None  # the last alternative matches any character
        group = m.lastgroup or "ch"
        end = m.end()
        if group == "hash" and line_start and directives:
            end = directive_end(text, pos)
            kind: TokenKind = "directive"
        else:
            kind = kinds[group]
        value = m.group() if end == m.end() else text[pos:end]
        append(Token(kind, value, pos, line, group == "open"))
        if kind == "nl":
            line += 1
            line_start = True
        elif kind == "ws":
            pass
        elif kind == "comment" or kind == "directive":
            newlines = value.count("\n")
            line += newlines
            if kind == "directive" or newlines:
                line_start = False  # a comment is one space to the preprocessor, newlines inside it too
        else:
            line_start = False
        pos = end
    return tokens


class Tok(NamedTuple):
    """A code token of `Scan` (a tuple: thousands are made per stage, and a frozen dataclass costs 3x)."""

    text: str
    kind: str  # "id", "num" or "p" (punctuation)
    line: int  # physical line, 0-based
    pos: int  # offset in the text
    order: int = 0  # position in the token list (`index` is a tuple method)


class Comment(NamedTuple):
    text: str  # without the // or /* */ markers
    line: int
    pos: int
    doc: bool  # a `///` line comment


class Mark(NamedTuple):
    """What a `Scan` held right after a newline outside comments and directives (list lengths)."""

    pos: int  # offset after the newline
    line: int  # the physical line that starts there
    legacy: bool
    tokens: int
    comments: int
    defines: int
    warnings: int
    line_starts: int


LINE_STRIDE_MIN = 100_000
"""Smallest stride of the `#line S * stride + n S` encoding written by fxlab.shaders.source."""


class Scan:
    """Tokens, comments and directives of a text, plus the physical-line to file mapping."""

    def __init__(
        self, text: str, files: Sequence[str], line_stride: int | None, *, resume: tuple[Scan, Mark] | None = None
    ) -> None:
        """Scan `text`; with `resume=(scan, mark)`, take `scan`'s state at `mark` and scan on from there.

        The caller guarantees that `text` starts with the text `scan` read up to `mark.pos`
        (the offset after a newline outside comments and directives): every token before such
        a newline is decided by the characters before it, so the state there is the same.
        """
        self.files = files
        self.line_stride = line_stride
        self.legacy = False  # '#version' below 330 (desktop): the line after '#line N' is N + 1
        self.tokens: list[Tok] = []
        self.comments: list[Comment] = []
        self.code_lines: set[int] = set()
        self.doc_lines: dict[int, Comment] = {}
        self.defines: dict[str, list[Tok]] = {}
        self.warnings: list[ParseWarning] = []
        self.marks: list[Mark] = []  # the state after each newline, for a later scan to resume from
        self._line_starts: list[int] = [0]  # physical lines where a #line mapping starts
        self._line_map: list[tuple[int, int]] = [(1, 0)]  # (line number, source) at that start
        pos = line = 0
        if resume is not None:
            old, mark = resume
            pos, line, self.legacy = mark.pos, mark.line, mark.legacy
            self.tokens = old.tokens[: mark.tokens]
            self.comments = old.comments[: mark.comments]
            self.code_lines = {ln for ln in old.code_lines if ln < line}
            self.doc_lines = {ln: c for ln, c in old.doc_lines.items() if ln < line}
            self.defines = dict(itertools.islice(old.defines.items(), mark.defines))
            self.warnings = old.warnings[: mark.warnings]
            self.marks = old.marks[: bisect.bisect_right(old.marks, mark.pos, key=lambda m: m.pos)]
            self._line_starts = old._line_starts[: mark.line_starts]
            self._line_map = old._line_map[: mark.line_starts]
        self._run(text, pos, line)
        self.comment_pos = [c.pos for c in self.comments]

    def locate(self, physical: int) -> SourceLocation:
        k = bisect.bisect_right(self._line_starts, physical) - 1
        line, source = self._line_map[k]
        path = self.files[source] if 0 <= source < len(self.files) else f"<source {source}>"
        return SourceLocation(path, line + physical - self._line_starts[k])

    def _run(self, text: str, pos: int, line: int) -> None:
        """`tokenize(text, forgiving=True)` read in the same loop (no Token for every blank: this scan
        runs on every edited stage of a reload), from `pos` on physical (0-based) `line`."""
        n = len(text)
        line_start = True  # as in tokenize: only blanks since the last newline, so '#' starts a directive
        match = _FORGIVING.match
        tokens, comments, code_lines, doc_lines = self.tokens, self.comments, self.code_lines, self.doc_lines
        marks, defines, warnings, line_starts = self.marks, self.defines, self.warnings, self._line_starts
        while pos < n:
            m = match(text, pos)
            assert m is not None  # the last alternative matches any character
            group = m.lastgroup or "ch"
            end = m.end()
            if group == "nl":
                line += 1
                line_start = True
                marks.append(Mark(end, line, self.legacy, len(tokens), len(comments), len(defines),
                                  len(warnings), len(line_starts)))  # fmt: skip
            elif group == "ws":
                pass
            elif group == "hash" and line_start:
                end = directive_end(text, pos)
                line = self._directive(text[pos:end], line)
                line_start = False
            elif group == "lc":
                value = m.group()
                body = value[2:].rstrip("\r")
                doc = value.startswith("///") and not value.startswith("////")
                comment = Comment(body, line, pos, doc)
                comments.append(comment)
                if doc and line not in code_lines:
                    doc_lines[line] = comment
            elif group == "bc" or group == "open":
                value = m.group()
                unterminated = group == "open"
                if unterminated:
                    self.warnings.append(ParseWarning(self.locate(line), "unterminated /* comment"))
                comments.append(Comment(value[2:] if unterminated else value[2:-2], line, pos, False))
                newlines = value.count("\n")
                if newlines:
                    line += newlines
                    line_start = False
            else:
                tokens.append(Tok(m.group(), _SCAN_KIND.get(group, "p"), line, pos, len(tokens)))
                code_lines.add(line)
                doc_lines.pop(line, None)
                line_start = False
            pos = end

    def _directive(self, raw: str, line: int) -> int:
        """One preprocessor line (with `\\` continuations) starting on `line`: note #line and #define."""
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
        return line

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
        self.defines[m.group(1)] = lex(m.group(3))


def common_prefix(a: str, b: str) -> int:
    """Length of the longest common prefix of two texts (slices compared in C, halving the range):
    how much of an edited stage a scan kept from before can stand for."""
    lo, hi = 0, min(len(a), len(b))
    while lo < hi:
        mid = (lo + hi + 1) // 2
        if a[lo:mid] == b[lo:mid]:
            lo = mid
        else:
            hi = mid - 1
    return lo


def lex(text: str) -> list[Tok]:
    """Tokens of a comment-free snippet (a macro body)."""
    out: list[Tok] = []
    for t in tokenize(text, forgiving=True, directives=False):
        if t.code:
            out.append(Tok(t.text, "p" if t.kind == "op" else t.kind, 0, t.start, len(out)))
    return out
