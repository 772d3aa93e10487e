"""`fxlab check`: every effect loads, its graph compiles, its shaders build, its presets validate."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TextIO

from fxlab.effects import EffectError, list_effects, load_effect, repo_presets_dir
from fxlab.gl.context import GLUnavailable
from fxlab.graph.compile import compile_plan
from fxlab.graph.errors import GraphError
from fxlab.presets.model import PresetError, load_preset
from fxlab.presets.store import list_presets, shadowed_presets
from fxlab.testing.settings import snapshot_problems


def check_effects(refs: Sequence[str], gl: bool, out: TextIO) -> bool:
    """Report every problem of every effect; True when there were none."""
    targets = list(refs) or list(list_effects())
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
    problems: list[str] = []
    notes: list[str] = []
    try:
        effect = load_effect(ref)
    except EffectError as exc:
        return exc.messages, notes
    notes += effect.warnings
    try:
        compile_plan(effect.spec, effect.shader_interfaces(), effect.bool_params())
    except GraphError as exc:
        problems += [str(d) for d in exc.diagnostics]
    if gl:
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
    presets = list_presets(effect.name, effect.root, repo_presets_dir())
    problems += shadowed_presets(effect.name, effect.root, repo_presets_dir())
    if not presets:
        notes.append("no presets")
    for path in presets.values():
        try:
            _, issues = load_preset(path, effect.params, effect.name, strict=True)
            problems += [str(i) for i in issues if i.severity == "error"]
            notes += [str(i) for i in issues if i.severity != "error"]
        except PresetError as exc:
            problems += [str(i) for i in exc.issues]
    return problems, notes
