"""Which parameters survive compilation: the GL half of the parameter list.

The source text decides which parameters exist (sliders must not vanish when a branch is
dead); the linked programs decide which are active, so the workbench can grey the rest.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

from fxlab.effects import Effect
from fxlab.gl.context import GLUnavailable
from fxlab.gl.program import ShaderBuildError, build_program
from fxlab.params.build import mark_active
from fxlab.params.spec import ParamSpec
from fxlab.shaders.initializers import strip_uniform_initializers
from fxlab.shaders.source import ExpandedSource


def _without_initializers(src: ExpandedSource) -> ExpandedSource:
    return replace(src, text=strip_uniform_initializers(src.text))


def active_uniform_names(effect: Effect, ctx: Any) -> set[str]:
    """Uniforms some linked program reads (linked without initializers: Mesa keeps initialized ones)."""
    names: set[str] = set()
    for ps in effect.sources.values():
        geometry = _without_initializers(ps.geometry) if ps.geometry else None
        prog = build_program(ctx, _without_initializers(ps.vertex), _without_initializers(ps.fragment), geometry)
        names |= set(prog.active_uniforms())
        prog.release()
    return names | graph_read_params(effect)


def graph_read_params(effect: Effect) -> set[str]:
    """Parameters the executor reads for pass state (origins, polygon offsets, seamless filtering):
    active even when no shader uses them, so the workbench never greys a slider that works."""
    names: set[str] = set()
    for p in effect.spec.passes:
        names.update(p.polygon_offset_params or ())
        names.update(n for n in (p.cube_origin_param, p.seamless_param) if n is not None)
    return names


def mark_effect_active(effect: Effect, ctx: Any = None) -> tuple[list[ParamSpec], str]:
    """Params with `active` set from the drivers' introspection; a note says when that was impossible."""
    from fxlab.runtime.render import shared_context

    try:
        ctx = ctx or shared_context()
        active = active_uniform_names(effect, ctx)
    except GLUnavailable as exc:
        return list(effect.params), f"no GL, active flags unknown: {exc}"
    except ShaderBuildError as exc:
        return list(effect.params), f"shaders do not build, active flags unknown:\n{exc}"
    return mark_active(effect.params, active), ""
