"""Command-line helpers shared by the entry point and every command module.

Every user mistake ends as a message and an exit code, never a traceback: `CliError` carries
the code, `user_errors()` names the exceptions that are the user's input rather than a bug.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path
from typing import Any

from fxlab.params.values import FLOAT32_MAX


class CliError(Exception):
    """A user-facing failure: printed as is, exit code attached."""

    def __init__(self, message: str, code: int = 2) -> None:
        super().__init__(message)
        self.code = code


def user_errors() -> tuple[type[BaseException], ...]:
    """Exceptions caused by the user's files or arguments: printed as one message, exit code 2."""
    from fxlab.atomic import WriteError
    from fxlab.effects import EffectError
    from fxlab.gl.context import GLUnavailable
    from fxlab.graph.errors import GraphError
    from fxlab.presets.model import PresetError
    from fxlab.project import ProjectError
    from fxlab.runtime.executor import RenderError
    from fxlab.yamlio import YamlError

    return (EffectError, GLUnavailable, GraphError, PresetError, ProjectError, RenderError, YamlError, WriteError,
            CliError)


def parse_size(text: str) -> tuple[int, int]:
    """'512x512' or '512' -> (512, 512); an argparse type."""
    try:
        w, _, h = text.lower().partition("x")
        size = (int(w), int(h or w))
    except ValueError:
        raise argparse.ArgumentTypeError(f"size must look like 512x512, got '{text}'") from None
    if not (1 <= size[0] <= 16384 and 1 <= size[1] <= 16384):
        raise argparse.ArgumentTypeError(f"size {text} is outside 1..16384")
    return size


def finite_float(text: str) -> float:
    """A float that is a number (an argparse type): `nan` and `inf` have no place in a frame time."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got '{text}'") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"expected a finite number, got '{text}'")
    if abs(value) > FLOAT32_MAX:  # the shader gets a 32-bit float: beyond this it would be inf
        raise argparse.ArgumentTypeError(f"{text} is beyond the range of a 32-bit float (about ±3.4e38)")
    return value


MAX_FRAMES = 10_000
"""Frames one render may run (as many as a snapshot case may ask for)."""


def whole_number(lo: int, hi: int) -> Any:
    """An argparse type: a whole number in lo..hi."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a whole number, got '{text}'") from None
        if not lo <= value <= hi:
            raise argparse.ArgumentTypeError(f"must be {lo}..{hi}, got {value}")
        return value

    return parse


def note_stream(out: str | Path) -> Any:
    """Where to say 'wrote': stderr when the data itself went to stdout or a device."""
    import sys

    from fxlab.atomic import is_stream

    return sys.stderr if is_stream(out) else sys.stdout
