"""`fxlab lift SHADER.glsl [--out FILE]`: a slider for every constant of a plain shader.

The talk's workflow (TECHNIQUES §4) is to give every constant of a general shader a slider at
start-up and let the designer find the look. fxlab already turns uniforms into sliders; `lift`
does the rest for a shader a user brings: each tunable float literal becomes a named uniform
with an inferred @range, defaulting to the literal as written, so the lifted shader renders
the same image until a slider moves. See fxlab.lift.rewrite for what counts as tunable.
"""

from __future__ import annotations

from collections import Counter
from pathlib import Path

from fxlab import limits
from fxlab.lift.rewrite import Lifted, LiftResult, Skipped, lift_source
from fxlab.lift.tokens import LiftError

__all__ = ["LiftError", "LiftResult", "Lifted", "Skipped", "lift_file", "lift_source", "summary"]


def lift_file(path: str | Path, lift_all: bool = False, prefix: str = "k") -> LiftResult:
    """Read and lift one shader file; unreadable files raise LiftError naming the path."""
    p = Path(path)
    limit = limits.TEXT_INPUT_BYTES
    try:
        with open(p, "rb") as f:
            data = f.read(limit.value + 1)  # bounded: /dev/zero or a huge file must not fill memory
        if len(data) > limit.value:
            raise LiftError(f"{p}: file is over the limit of {limit.value:,} bytes (set {limit.env} to raise it)")
        text = data.decode("utf-8")
    except FileNotFoundError:
        raise LiftError(f"{p}: no such file") from None
    except IsADirectoryError:
        raise LiftError(f"{p}: is a folder, not a shader file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise LiftError(f"{p}: cannot read ({exc})") from None
    return lift_source(text, p.name, lift_all=lift_all, prefix=prefix)


def summary(result: LiftResult) -> str:
    """One line for stderr: what became a uniform and why the rest stayed."""
    moved = sum(1 for x in result.lifted if x.function is not None)
    consts = len(result.lifted) - moved
    reasons = Counter(s.reason for s in result.skipped)
    kept = ", ".join(f"{n} {r}" for r, n in sorted(reasons.items()))
    text = f"lifted {moved} literal(s) to uniforms"
    if consts:
        text += f" and turned {consts} global const(s) into uniforms"
    return text + (f"; left alone: {kept}" if kept else "")
