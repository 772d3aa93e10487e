"""`fxlab lift SHADER.glsl [--out FILE]`: a slider for every constant of a plain shader.

The talk's workflow (TECHNIQUES §4) is to give every constant of a general shader a slider at
start-up and let the designer find the look. fxlab already turns uniforms into sliders; `lift`
does the rest for a shader a user brings: each tunable float literal becomes a named uniform
with an inferred @range, defaulting to the literal as written, so the lifted shader renders
the same image until a slider moves. See fxlab.lift.rewrite for what counts as tunable.
"""

from __future__ import annotations

import argparse
import sys
from collections import Counter
from pathlib import Path
from typing import Any

from fxlab import limits
from fxlab.lift.rewrite import Lifted, LiftResult, Skipped, lift_source
from fxlab.lift.tokens import LiftError

__all__ = ["LiftError", "LiftResult", "Lifted", "Skipped", "lift_file", "lift_source", "register"]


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


def _cmd_lift(args: argparse.Namespace) -> int:
    try:
        if not args.prefix.isidentifier() or args.prefix.startswith("gl_"):
            raise LiftError(f"--prefix must be a GLSL identifier, got '{args.prefix}'")
        result = lift_file(args.shader, lift_all=args.all, prefix=args.prefix)
        if args.out:
            from fxlab.atomic import atomic_write_text, is_stream

            out = Path(args.out)
            if not is_stream(out) and out.exists() and out.resolve() == Path(args.shader).resolve() and not args.force:
                raise LiftError(f"{out}: is the shader being lifted; pass --force to replace it")
            atomic_write_text(out, result.text)
        else:
            sys.stdout.write(result.text)
    except LiftError as exc:
        print(f"fxlab lift: {exc}", file=sys.stderr)
        return 2
    if args.verbose:
        for item in result.lifted:
            print(f"{args.shader}:{item.line}: {item.name} = {item.initializer}", file=sys.stderr)
        for s in result.skipped:
            print(f"{args.shader}:{s.line}: kept {s.text} ({s.reason})", file=sys.stderr)
    print(summary(result) + (f"; wrote {args.out}" if args.out else ""), file=sys.stderr)
    return 0


def register(subparsers: Any) -> None:
    """Add `fxlab lift` to the command line (called by fxlab.cli)."""
    help_text = "rewrite the float constants of a shader as annotated uniforms (a slider each)"
    p = subparsers.add_parser("lift", help=help_text, description=help_text)
    p.add_argument("shader", metavar="SHADER.glsl")
    p.add_argument("--out", metavar="FILE", help="write here instead of stdout")
    p.add_argument("--force", action="store_true", help="allow --out to replace the shader itself")
    p.add_argument("--all", action="store_true", help="also lift 0, 1 and mathematical constants such as pi")
    p.add_argument("--prefix", default="k", help="first word of generated names (default k)")
    p.add_argument("-v", "--verbose", action="store_true", help="list every literal lifted or kept")
    p.set_defaults(func=_cmd_lift)
