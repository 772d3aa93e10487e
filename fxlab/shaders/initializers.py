"""Removing uniform initializers, for asking the driver which uniforms a shader really uses.

Mesa keeps every uniform that has an initializer (`uniform float k = 2.0;`) in the linked
program even when nothing reads it, so introspection alone would call it active. Linking a
copy of the shader with the initializers removed gives the true set of live uniforms while
the line structure (and so every error location) stays exactly as it was.
"""

from __future__ import annotations

import functools
import re
from collections.abc import Collection

from fxlab.shaders.glsl_scan import directive_end

_UNIFORM = re.compile(r"\buniform\b")
_DECLARATOR = re.compile(r"(\w+)\s*(?:\[[^\]]*\]\s*)?$")
_NOT_NEWLINE = re.compile(r"[^\n]")


# The tokenizer's rules (fxlab.shaders.glsl_scan.tokenize) reduced to what blanking needs: code
# runs are skipped whole instead of token by token.
_BLANK_SCAN = re.compile(r"(?P<nl>\n)|(?P<ws>[ \t\r\f\v]+)|(?P<c>//[^\n]*|/\*.*?\*/|/\*.*)|(?P<hash>\#)"
                         r"|(?P<code>[^\n \t\r\f\v/#]+|/)", re.DOTALL)


def _blank_comments(text: str) -> str:
    """Comments and preprocessor lines as spaces (newlines kept), so offsets match `text`.

    The same split as `tokenize` (a `#` after nothing but blanks on its line starts a directive,
    a comment that spans lines ends the line start), without a token per word."""
    out: list[str] = []
    pos = done = 0
    n = len(text)
    line_start = True
    match = _BLANK_SCAN.match
    while pos < n:
        m = match(text, pos)
        assert m is not None  # `/` and every other character are code
        group, end = m.lastgroup, m.end()
        if group == "nl":
            line_start = True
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
    return "".join(out)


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
