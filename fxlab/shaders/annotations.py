"""Parameter annotations written in GLSL comments: `// @range(0, 1) @log @group("Skin")`.

Annotations live in comments so the shader stays valid GLSL for every other tool. This module
only reads the text of one comment; which comments belong to which uniform is decided by
`fxlab.shaders.uniforms`. Bad annotations become warnings, never exceptions: a typo in a
comment must not stop a shader from loading. The vocabulary is documented in
docs/annotations.md.
"""

from __future__ import annotations

import difflib
import functools
import re
from collections.abc import Callable
from dataclasses import dataclass, field

from fxlab.params.spec import SourceLocation

__all__ = [
    "COMMENT",
    "KNOWN_ANNOTATIONS",
    "Annotation",
    "AnnotationParse",
    "ParseWarning",
    "parse_annotations",
]

COMMENT = "comment"
"""Name of the synthetic annotation carrying a comment's plain text (the fallback tooltip).

It is not part of the written vocabulary: `@comment` in a shader is an unknown annotation.
"""


@dataclass(frozen=True)
class Annotation:
    """One `@name(args)` found in a comment, with where it was written (for warnings)."""

    name: str
    args: tuple[object, ...]
    location: SourceLocation


@dataclass(frozen=True)
class ParseWarning:
    """A problem in shader source that fxlab worked around; shown as `path:line: warning: ...`."""

    location: SourceLocation
    message: str

    def __str__(self) -> str:
        return f"{self.location}: warning: {self.message}"


@dataclass(frozen=True)
class AnnotationParse:
    """Result of reading one comment: its annotations, its leftover prose and the problems."""

    annotations: tuple[Annotation, ...] = ()
    text: str = ""
    warnings: tuple[ParseWarning, ...] = field(default=())


class _BadArgs(ValueError):
    """Arguments that do not fit an annotation; the message becomes the warning."""


_NUMBER = re.compile(r"[+-]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][+-]?\d+)?[fF]?")


def _split_args(raw: str) -> list[str]:
    """Split an argument list at commas that are not inside quotes."""
    parts: list[str] = []
    cur: list[str] = []
    quote = ""
    i = 0
    while i < len(raw):
        ch = raw[i]
        if quote:
            cur.append(ch)
            if ch == "\\" and i + 1 < len(raw):
                cur.append(raw[i + 1])
                i += 1
            elif ch == quote:
                quote = ""
        elif ch in "\"'":
            quote = ch
            cur.append(ch)
        elif ch == ",":
            parts.append("".join(cur).strip())
            cur = []
        else:
            cur.append(ch)
        i += 1
    parts.append("".join(cur).strip())
    return parts


def _unquote(piece: str) -> str | None:
    """The value of a quoted string, or None if `piece` is not exactly one quoted string."""
    if len(piece) >= 2 and piece[0] in "\"'" and piece[-1] == piece[0]:
        body = piece[1:-1]
        out: list[str] = []
        i = 0
        while i < len(body):
            ch = body[i]
            if ch == "\\" and i + 1 < len(body):
                out.append(body[i + 1])
                i += 2
                continue
            if ch == piece[0]:
                return None  # an unescaped quote inside: two strings, not one
            out.append(ch)
            i += 1
        return "".join(out)
    return None


def _number(piece: str) -> int | float:
    if not _NUMBER.fullmatch(piece):
        raise _BadArgs(f"expected a number, got {piece!r}")
    text = piece.rstrip("fF")
    if re.fullmatch(r"[+-]?\d+", text):
        return int(text)
    return float(text)


def _text_piece(piece: str) -> str:
    value = _unquote(piece)
    return piece if value is None else value


def _no_args(raw: str | None) -> tuple[object, ...]:
    if raw is not None and raw.strip():
        raise _BadArgs("takes no arguments (ignored)")
    return ()


def _audio(raw: str | None) -> tuple[object, ...]:
    """@audio (the waveform) or @audio(fft) (the spectrum)."""
    kind = (_unquote(raw.strip()) or raw.strip()) if raw is not None and raw.strip() else "wave"
    if kind not in ("wave", "fft"):
        raise _BadArgs(f"takes wave or fft, got {kind!r}")
    return (kind,)


def _range(raw: str | None) -> tuple[object, ...]:
    if raw is None:
        raise _BadArgs("needs two numbers: @range(min, max)")
    parts = _split_args(raw)
    if len(parts) != 2:
        raise _BadArgs(f"needs two numbers: @range(min, max), got {len(parts)} argument(s)")
    lo, hi = _number(parts[0]), _number(parts[1])
    if not lo < hi:
        raise _BadArgs(f"min must be less than max, got @range({parts[0]}, {parts[1]})")
    return (lo, hi)


def _step(raw: str | None) -> tuple[object, ...]:
    if raw is None:
        raise _BadArgs("needs one number: @step(s)")
    parts = _split_args(raw)
    if len(parts) != 1:
        raise _BadArgs(f"needs one number: @step(s), got {len(parts)} arguments")
    step = _number(parts[0])
    if step <= 0:
        raise _BadArgs(f"step must be positive, got {parts[0]}")
    return (step,)


def _enum(raw: str | None) -> tuple[object, ...]:
    if raw is None or not raw.strip():
        raise _BadArgs("needs at least one choice: @enum(A, B, ...)")
    choices = tuple(_text_piece(p) for p in _split_args(raw))
    if any(not c for c in choices):
        raise _BadArgs("has an empty choice")
    return choices


def _text(raw: str | None) -> tuple[object, ...]:
    """One string: quoted (may hold commas) or bare text, taken as written."""
    if raw is None or not raw.strip():
        raise _BadArgs('needs a text argument, e.g. ("text")')
    raw = raw.strip()
    value = _unquote(raw)
    return (raw if value is None else value,)


def _order(raw: str | None) -> tuple[object, ...]:
    if raw is None:
        raise _BadArgs("needs one number: @order(n)")
    parts = _split_args(raw)
    if len(parts) != 1:
        raise _BadArgs(f"needs one number: @order(n), got {len(parts)} arguments")
    return (_number(parts[0]),)


def _hdr(raw: str | None) -> tuple[object, ...]:
    """@hdr or @hdr(max): an HDR colour, its intensity slider running to max (default 16)."""
    if raw is None:
        return (HDR_DEFAULT_MAX,)
    parts = _split_args(raw)
    if len(parts) != 1:
        raise _BadArgs(f"takes at most one number: @hdr(max intensity), got {len(parts)} arguments")
    top = _number(parts[0])
    if top <= 0:
        raise _BadArgs(f"max intensity must be positive, got {parts[0]}")
    return (float(top),)


_Checker = Callable[[str | None], tuple[object, ...]]

KNOWN_ANNOTATIONS: dict[str, _Checker] = {
    "range": _range,
    "step": _step,
    "log": _no_args,
    "soft": _no_args,
    "color": _no_args,
    "button": _no_args,
    "hidden": _no_args,
    "enum": _enum,
    "group": _text,
    "label": _text,
    "tip": _text,
    "texture": _text,
    "audio": _audio,
    "order": _order,
    "hdr": _hdr,
    "direction": _no_args,
}
"""The written vocabulary, each with the function that checks and converts its arguments."""

HDR_DEFAULT_MAX = 16.0
"""The top of an @hdr colour's intensity slider when @hdr gives none."""

_AT = re.compile(r"(?<![\w@])@([A-Za-z_]\w*)")


def _closing_paren(text: str, start: int) -> int:
    """Index of the `)` matching the `(` at `start`, skipping quoted text; -1 if unclosed."""
    depth = 0
    quote = ""
    i = start
    while i < len(text):
        ch = text[i]
        if quote:
            if ch == "\\":
                i += 1
            elif ch == quote:
                quote = ""
        elif ch in "\"'":
            quote = ch
        elif ch == "(":
            depth += 1
        elif ch == ")":
            depth -= 1
            if depth == 0:
                return i
        i += 1
    return -1


def _clean_prose(text: str) -> str:
    """Comment prose without doc-comment markers (`///<`, `//!`, leading `*`) or extra spaces."""
    lines = [re.sub(r"^\s*[*/!<]+", "", ln) for ln in text.splitlines()]
    return " ".join(" ".join(lines).split())


@functools.lru_cache(maxsize=4096)
def parse_annotations(comment: str, location: SourceLocation) -> AnnotationParse:
    """Read the annotations of one comment (text without its `//` or `/* */` markers).

    Never raises: unknown names and malformed arguments produce warnings at `location`
    and the annotation is dropped (a flag annotation given arguments is kept). What is
    left once the annotations are cut out is returned as `text`. A pure function of its
    arguments with an immutable result, so results are kept: a reload re-reads every comment
    of the edited stage and most are unchanged.
    """
    annotations: list[Annotation] = []
    warnings: list[ParseWarning] = []
    prose: list[str] = []
    pos = 0
    while True:
        m = _AT.search(comment, pos)
        if m is None:
            prose.append(comment[pos:])
            break
        prose.append(comment[pos : m.start()])
        name = m.group(1)
        end = m.end()
        raw: str | None = None
        j = end
        while j < len(comment) and comment[j] in " \t":
            j += 1
        if j < len(comment) and comment[j] == "(":
            close = _closing_paren(comment, j)
            if close < 0:
                warnings.append(ParseWarning(location, f"@{name}: unclosed parenthesis"))
                pos = j + 1
                continue
            raw = comment[j + 1 : close]
            end = close + 1
        pos = end
        checker = KNOWN_ANNOTATIONS.get(name)
        if checker is None:
            close_names = difflib.get_close_matches(name, list(KNOWN_ANNOTATIONS), n=1)
            hint = f"; did you mean @{close_names[0]}?" if close_names else ""
            known = ", ".join(f"@{k}" for k in sorted(KNOWN_ANNOTATIONS))
            warnings.append(ParseWarning(location, f"unknown annotation @{name}{hint} (known: {known})"))
            continue
        try:
            args = checker(raw)
        except _BadArgs as exc:
            warnings.append(ParseWarning(location, f"@{name} {exc}"))
            if checker is _no_args:
                annotations.append(Annotation(name, (), location))
            continue
        annotations.append(Annotation(name, args, location))
    return AnnotationParse(tuple(annotations), _clean_prose("".join(prose)), tuple(warnings))
