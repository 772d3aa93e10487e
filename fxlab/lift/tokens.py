"""`fxlab lift`'s view of GLSL tokens: the shared lossless tokenizer, strict about comments.

`fxlab lift` rewrites a user's shader in place, so it works on fxlab.shaders.glsl_scan's
lossless tokens (joining their text gives back the source exactly) and only swaps the literals
it lifts. Here an unterminated `/*` is an error naming file:line, and `number_info` says what
a number token is.
"""

from __future__ import annotations

from dataclasses import dataclass

from fxlab.shaders.glsl_scan import Token, TokenKind
from fxlab.shaders.glsl_scan import tokenize as scan_tokens

__all__ = ["LiftError", "NumberInfo", "Token", "TokenKind", "number_info", "tokenize"]


class LiftError(Exception):
    """A shader that cannot be lifted (unterminated comment, unreadable file); names file:line."""


def tokenize(text: str, name: str = "<shader>") -> list[Token]:
    """Split GLSL source into tokens covering it exactly; an unterminated /* comment raises LiftError."""
    tokens = scan_tokens(text)
    for tok in tokens:
        if tok.unterminated:
            raise LiftError(f"{name}:{tok.line}: unterminated /* comment")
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
