"""Removing uniform initializers, for asking the driver which uniforms a shader really uses.

Mesa keeps every uniform that has an initializer (`uniform float k = 2.0;`) in the linked
program even when nothing reads it, so introspection alone would call it active. Linking a
copy of the shader with the initializers removed gives the true set of live uniforms while
the line structure (and so every error location) stays exactly as it was.
"""

from __future__ import annotations

import bisect
import functools
import re
import threading
from collections.abc import Collection

from fxlab.shaders.glsl_scan import common_prefix, directive_end

_UNIFORM = re.compile(r"\buniform\b")
_DECLARATOR = re.compile(r"(\w+)\s*(?:\[[^\]]*\]\s*)?$")
_NOT_NEWLINE = re.compile(r"[^\n]")


# The tokenizer's rules (fxlab.shaders.glsl_scan.tokenize) reduced to what blanking needs: code
# runs are skipped whole instead of token by token.
_BLANK_SCAN = re.compile(r"(?P<nl>\n)|(?P<ws>[ \t\r\f\v]+)|(?P<c>//[^\n]*|/\*.*?\*/|/\*.*)|(?P<hash>\#)"
                         r"|(?P<code>[^\n \t\r\f\v/#]+|/)", re.DOTALL)


_BLANKED: list[tuple[str, str, list[int]]] = []  # (text, blanked, offsets after its newlines): the last two
_BLANKED_LOCK = threading.Lock()


def _blank_comments(text: str) -> str:
    """Comments and preprocessor lines as spaces (newlines kept), so offsets match `text`.

    The same split as `tokenize` (a `#` after nothing but blanks on its line starts a directive,
    a comment that spans lines ends the line start), without a token per word. What comes before
    a newline outside comments and directives is decided by the text before it, so a text that
    starts like one blanked recently takes that part of its result and blanks on from there."""
    with _BLANKED_LOCK:
        kept = list(_BLANKED)
    out: list[str] = []
    newlines: list[int] = []
    pos = done = 0
    best = max(kept, key=lambda k: common_prefix(k[0], text), default=None)
    if best is not None:
        old_text, old_blank, old_newlines = best
        k = bisect.bisect_right(old_newlines, common_prefix(old_text, text)) - 1
        if k >= 0:
            pos = done = old_newlines[k]
            out.append(old_blank[:pos])
            newlines = old_newlines[: k + 1]
    n = len(text)
    line_start = True
    match = _BLANK_SCAN.match
    while pos < n:
        m = match(text, pos)
        assert m is not None  # `/` and every other character are code
        group, end = m.lastgroup, m.end()
        if group == "nl":
            line_start = True
            newlines.append(end)
        elif group == "c" or (group == "hash" and line_start):
            if group == "hash":
                end = directive_end(text, pos)
                line_start = False
            elif "\n" in m.group():
                line_start = False
            out.append(text[done:pos])
            out.append(_NOT_NEWLINE.sub(" ", text[pos:end]))
            done = end
        elif group != "ws":
            line_start = False
        pos = end
    out.append(text[done:])
    blanked = "".join(out)
    with _BLANKED_LOCK:
        _BLANKED.append((text, blanked, newlines))
        del _BLANKED[:-2]
    return blanked


def strip_uniform_initializers(text: str, names: Collection[str] | None = None) -> str:
    """`uniform float a = 1.0, b, c = vec2(1, 2).x;` -> `uniform float a, b, c;` (newlines kept).

    With `names`, only those uniforms lose their initializers (the ones whose values the
    renderer writes every frame anyway); the others keep them. Kept for the texts seen last:
    every rebuild strips every pass, an edit changes one.
    """
    return _strip(text, None if names is None else frozenset(names))


@functools.lru_cache(maxsize=128)
def _strip(text: str, names: frozenset[str] | None) -> str:
    scan = _blank_comments(text)
    out: list[str] = []
    pos = 0
    for m in _UNIFORM.finditer(scan):
        if m.start() < pos:
            continue
        depth = 0
        i = m.end()
        cut_from: int | None = None
        pieces: list[str] = [text[pos:m.end()]]
        seg_start = m.end()
        while i < len(scan):
            ch = scan[i]
            if ch in "([{":
                depth += 1
            elif ch in ")]}":
                depth -= 1
                if depth < 0:  # a block declaration `uniform Name { ... }`: leave it alone
                    break
            elif ch == "{" and depth == 0:
                break
            elif ch == "=" and depth == 0 and cut_from is None and _wanted(scan[seg_start:i], names):
                pieces.append(text[seg_start:i].rstrip(" \t"))
                cut_from = i
            elif ch in ",;" and depth == 0:
                if cut_from is not None:
                    # keep only the newlines of the removed initializer so lines stay aligned
                    pieces.append("\n" * text.count("\n", cut_from, i))
                    cut_from = None
                else:
                    pieces.append(text[seg_start:i])
                pieces.append(ch)
                seg_start = i + 1
                if ch == ";":
                    break
            i += 1
        else:
            break
        if scan[i:i + 1] != ";":
            continue  # not a plain declaration: copy through untouched
        out.extend(pieces)
        pos = i + 1
    out.append(text[pos:])
    return "".join(out)


def _wanted(declarator: str, names: Collection[str] | None) -> bool:
    if names is None:
        return True
    m = _DECLARATOR.search(declarator.strip())
    return m is not None and m.group(1) in names
