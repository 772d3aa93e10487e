"""`fxlab lift SHADER.glsl [--out FILE]`: a slider for every constant of a plain shader (fxlab.lift)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any


def _cmd_lift(args: argparse.Namespace) -> int:
    from fxlab.lift import LiftError, lift_file, summary  # the GLSL scanner loads only when lift runs

    try:
        if not args.prefix.isidentifier() or args.prefix.startswith("gl_"):
            raise LiftError(f"--prefix must be a GLSL identifier, got '{args.prefix}'")
        result = lift_file(args.shader, lift_all=args.all, prefix=args.prefix)
        cap = 0 if args.all else args.max
        if cap < 0:
            raise LiftError(f"--max must be 0 (no cap) or more, got {args.max}")
        checked = None
        if not args.no_render or (cap and len(result.lifted) > cap):
            from fxlab.lift.check import fit_lift

            result, checked, ranked = fit_lift(Path(args.shader), result, cap, not args.no_render,
                                               lift_all=args.all, prefix=args.prefix)  # fmt: skip
            if ranked:
                print(f"fxlab lift: {ranked}", file=sys.stderr)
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
    line = summary(result) + (f"; wrote {args.out}" if args.out else "")
    if checked is not None and checked.identical:
        line += f"; renders identically at the defaults ({checked_size()} render compared)"
    elif checked is not None and checked.identical is False:
        line += f"; WARNING: renders differently at the defaults ({checked.differing} pixels differ)"
    elif checked is not None and checked.note:
        line += f"; not render-checked: {checked.note}"
    print(line, file=sys.stderr)
    return 0


def checked_size() -> str:
    from fxlab.lift.check import SIZE

    return f"{SIZE[0]}x{SIZE[1]}"


def register(subparsers: Any) -> None:
    """Add `fxlab lift` to the command line ."""
    help_text = "rewrite the float constants of a shader as annotated uniforms (a slider each)"
    p = subparsers.add_parser("lift", help=help_text, description=help_text)
    p.add_argument("shader", metavar="SHADER.glsl")
    p.add_argument("--out", metavar="FILE", help="write here instead of stdout")
    p.add_argument("--force", action="store_true", help="allow --out to replace the shader itself")
    p.add_argument("--all", action="store_true", help="also lift 0, 1 and mathematical constants such as pi")
    p.add_argument("--max", type=int, default=24, metavar="N",
                   help="lift at most N literals: those with the largest visual effect when fxlab can render the "
                        "shader, else the first N (default 24; 0: no cap; --all has none)")  # fmt: skip
    p.add_argument("--no-render", action="store_true",
                   help="do not render (no ranking by effect, no identity check at the defaults)")
    p.add_argument("--prefix", default="k", help="first word of generated names (default k)")
    p.add_argument("-v", "--verbose", action="store_true", help="list every literal lifted or kept")
    p.set_defaults(func=_cmd_lift)
