"""`fxlab check`: every effect loads, its graph compiles, its shaders build, its presets validate."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from typing import Any, TextIO


def check_effects(refs: Sequence[str], gl: bool, out: TextIO) -> bool:
    """Report every problem of every effect; True when there were none."""
    from fxlab.project import current_project

    targets = list(refs) or list(current_project().own_effects())
    ok = True
    for ref in targets:
        problems, notes = check_one(ref, gl)
        status = "ok" if not problems else f"{len(problems)} problem(s)"
        print(f"{ref}: {status}", file=out)
        for line in problems:
            print(f"  {line}".replace("\n", "\n  "), file=out)
        for line in notes:
            print(f"  note: {line}", file=out)
        ok = ok and not problems
    return ok


def check_one(ref: str, gl: bool) -> tuple[list[str], list[str]]:
    # Imported here, not at the top: every `fxlab` run imports this module to build its parser.
    from fxlab.app.opening import effect_presets, open_effect, read_preset
    from fxlab.effects import EffectError
    from fxlab.graph.compile import compile_plan
    from fxlab.graph.errors import GraphError
    from fxlab.presets.model import PresetError
    from fxlab.presets.store import shadowed_presets
    from fxlab.testing.settings import snapshot_problems

    problems: list[str] = []
    notes: list[str] = []
    try:
        effect = open_effect(ref).effect
    except EffectError as exc:
        return exc.messages, notes
    notes += effect.warnings
    try:
        compile_plan(effect.spec, effect.shader_interfaces(), effect.bool_params())
    except GraphError as exc:
        problems += [str(d) for d in exc.diagnostics]
    if gl:
        from fxlab.gl.context import GLUnavailable
        from fxlab.gl.program import ShaderBuildError, build_program
        from fxlab.runtime.render import shared_context

        try:
            ctx = shared_context()
            for name, ps in effect.sources.items():
                try:
                    build_program(ctx, ps.vertex, ps.fragment, ps.geometry).release()
                except ShaderBuildError as exc:
                    problems.append(f"pass '{name}':\n{exc}")
        except GLUnavailable as exc:
            problems.append(str(exc))
    problems += snapshot_problems(effect)
    presets = effect_presets(effect)
    problems += shadowed_presets(effect.name, effect.root, effect.preset_roots)
    if not presets:
        notes.append("no presets")
    for path in presets.values():
        try:
            _, _, issues = read_preset(effect, path, strict=True)
            problems += [str(i) for i in issues if i.severity == "error"]
            notes += [str(i) for i in issues if i.severity != "error"]
        except PresetError as exc:
            problems += [str(i) for i in exc.issues]
    return problems, notes


def cmd_check(args: argparse.Namespace) -> int:
    ok = check_effects(args.effects, gl=not args.no_gl, out=sys.stdout)
    return 0 if ok else 1


def register(sub: Any) -> None:
    """Add `fxlab check`."""
    text = "compile every shader and validate every preset"
    p = sub.add_parser("check", help=text, description=text)
    p.add_argument("effects", nargs="*", help="effects to check (default: all)")
    p.add_argument("--no-gl", action="store_true", help="validate without compiling")
    p.set_defaults(func=cmd_check)
