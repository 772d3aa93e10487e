"""Which parameters survive compilation: the GL half of the parameter list.

The source text decides which parameters exist (sliders must not vanish when a branch is
dead); the linked programs decide which are active, so the workbench can grey the rest.
"""

from __future__ import annotations

from collections.abc import Collection, Mapping
from dataclasses import replace
from typing import Any

from fxlab.effects import Effect, PassSources
from fxlab.gl.context import GLUnavailable
from fxlab.gl.program import Program, ShaderBuildError, build_program
from fxlab.params.build import mark_active
from fxlab.params.spec import ParamSpec
from fxlab.shaders.initializers import strip_uniform_initializers
from fxlab.shaders.source import ExpandedSource


def _strip(src: ExpandedSource, names: Collection[str] | None) -> ExpandedSource:
    return replace(src, text=strip_uniform_initializers(src.text, names))


def without_initializers(ps: PassSources, names: Collection[str] | None = None) -> PassSources:
    """A pass's sources with the uniform initializers removed (all, or those of `names`)."""
    return PassSources(_strip(ps.vertex, names), _strip(ps.fragment, names),
                       _strip(ps.geometry, names) if ps.geometry else None)


def active_uniform_names(effect: Effect, ctx: Any, built: Mapping[str, Program] | None = None) -> set[str]:
    """Uniforms some linked program reads (linked without initializers: Mesa keeps initialized ones).

    `built` are programs a Renderer already linked that way (by pass name); only the other
    passes are compiled here.
    """
    names: set[str] = set()
    for pass_name, ps in effect.sources.items():
        if built is not None and pass_name in built:
            names |= set(built[pass_name].active_uniforms())
            continue
        src = without_initializers(ps)
        prog = build_program(ctx, src.vertex, src.fragment, src.geometry)
        names |= set(prog.active_uniforms())
        prog.release()
    return names


def mark_effect_active(effect: Effect, ctx: Any = None,
                       built: Mapping[str, Program] | None = None) -> tuple[list[ParamSpec], str]:
    """Params with `active` set from the drivers' introspection; a note says when that was impossible."""
    from fxlab.runtime.render import shared_context

    try:
        ctx = ctx or shared_context()
        active = active_uniform_names(effect, ctx, built)
    except GLUnavailable as exc:
        return list(effect.params), f"no GL, active flags unknown: {exc}"
    except ShaderBuildError as exc:
        return list(effect.params), f"shaders do not build, active flags unknown:\n{exc}"
    return mark_active(effect.params, active), ""
