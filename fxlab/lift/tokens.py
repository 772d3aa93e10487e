"""A lossless GLSL tokenizer: joining the tokens' text gives back the source exactly.

`fxlab lift` rewrites a user's shader in place, so unlike the forgiving scanner behind the
parameter parser (fxlab.shaders.uniforms) it must keep every space, comment and directive
byte for byte and only swap the literals it lifts. Numbers follow the GLSL 4.x grammar with
maximal munch, so `1e-3`, `.5`, `2.f`, `1.5lf`, `0x1Fu` and `017` are single tokens and a
swizzle such as `v.xy` never starts a number.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Literal

__all__ = ["LiftError", "NumberInfo", "Token", "TokenKind", "number_info", "tokenize"]

TokenKind = Literal["ws", "nl", "comment", "directive", "num", "id", "op"]


class LiftError(Exception):
    """A shader that cannot be lifted (unterminated comment, unreadable file); names file:line."""


@dataclass(frozen=True)
class Token:
    kind: TokenKind
    text: str
    start: int  # offset in the source
    line: int  # 1-based line of the token's first character

    @property
    def code(self) -> bool:
        """True for tokens the grammar sees (not whitespace, comments or preprocessor lines)."""
        return self.kind in ("num", "id", "op")


_NUMBER = re.compile(
    r"""
      0[xX][0-9a-fA-F]+[uU]?                          # hex integer
    | (?:\d+\.\d*|\.\d+)(?:[eE][+-]?\d+)?(?:lf|LF|[fF])?  # fraction, optional exponent
    | \d+[eE][+-]?\d+(?:lf|LF|[fF])?                  # integer mantissa with exponent
    | \d+[uU]?                                        # decimal or octal integer
    """,
    re.VERBOSE,
)
_IDENT = re.compile(r"[A-Za-z_]\w*")
_SPACE = re.compile(r"[ \t\r\f\v]+")
_OPERATORS = ("<<=", ">>=", "++", "--", "<<", ">>", "<=", ">=", "==", "!=", "&&", "||", "^^",
              "+=", "-=", "*=", "/=", "%=", "&=", "|=", "^=")  # fmt: skip


def _directive_end(text: str, pos: int) -> int:
    """End of a preprocessor line starting at pos: up to a newline not escaped by `\\`.

    A block comment opened on the line runs on to its end, as the preprocessor sees it.
    """
    n = len(text)
    j = pos
    while j < n:
        if text.startswith("/*", j):
            k = text.find("*/", j + 2)
            j = n if k < 0 else k + 2
        elif text.startswith("//", j):
            k = text.find("\n", j)
            return n if k < 0 else k
        elif text[j] == "\n":
            if text[pos:j].rstrip("\r").endswith("\\"):
                j += 1
            else:
                return j
        else:
            j += 1
    return n


def tokenize(text: str, name: str = "<shader>") -> list[Token]:
    """Split GLSL source into tokens covering it exactly (see the module docstring)."""
    tokens: list[Token] = []
    pos, line, n = 0, 1, len(text)
    line_start = True  # only whitespace since the last newline: a '#' starts a directive
    while pos < n:
        ch = text[pos]
        kind: TokenKind
        if ch == "\n":
            end, kind = pos + 1, "nl"
        elif m := _SPACE.match(text, pos):
            end, kind = m.end(), "ws"
        elif text.startswith("//", pos):
            k = text.find("\n", pos)
            end, kind = (n if k < 0 else k), "comment"
        elif text.startswith("/*", pos):
            k = text.find("*/", pos + 2)
            if k < 0:
                raise LiftError(f"{name}:{line}: unterminated /* comment")
            end, kind = k + 2, "comment"
        elif ch == "#" and line_start:
            end, kind = _directive_end(text, pos), "directive"
        elif m := _NUMBER.match(text, pos):  # needs a digit first, so `.xy` is an operator and a name
            end, kind = m.end(), "num"
        elif m := _IDENT.match(text, pos):
            end, kind = m.end(), "id"
        else:
            op = next((o for o in _OPERATORS if text.startswith(o, pos)), ch)
            end, kind = pos + len(op), "op"
        tok = Token(kind, text[pos:end], pos, line)
        tokens.append(tok)
        line += tok.text.count("\n")
        if kind == "nl":
            line_start = True
        elif kind not in ("ws", "comment") or "\n" in tok.text:
            line_start = False  # a comment is one space to the preprocessor, newlines inside it too
        pos = end
    return tokens


@dataclass(frozen=True)
class NumberInfo:
    """What a number token is: only `is_float` literals (single precision) are ever lifted."""

    is_float: bool
    is_double: bool
    value: float
    plain: str  # the literal as a GLSL float initializer, suffix dropped


def number_info(text: str) -> NumberInfo:
    low = text.lower()
    if low.startswith("0x"):
        return NumberInfo(False, False, float(int(low.rstrip("u"), 16)), text)
    if low.endswith("lf"):
        return NumberInfo(False, True, float(low[:-2]), text)
    fractional = "." in low or "e" in low
    if not fractional:
        digits = low.rstrip("u")
        value = int(digits, 8) if len(digits) > 1 and digits.startswith("0") else int(digits)
        return NumberInfo(False, False, float(value), text)
    plain = text[:-1] if low.endswith("f") else text
    if plain.endswith("."):
        plain += "0"
    if plain.startswith("."):
        plain = "0" + plain
    return NumberInfo(True, False, float(plain), plain)
