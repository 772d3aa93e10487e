"""NaN and Inf hunting: every float target an effect renders, read back before anything quantises it.

A NaN written to an 8-bit target silently becomes some colour (0 on Mesa), so a golden can
bless it. Here every pass that runs is captured right after it runs (before pooling reuses its
texture), every float or depth texel is checked with `numpy.isfinite`, and the effect's output
is promoted to a 32-bit float target for the check, so even a single-pass effect that writes
straight to an rgba8 output is covered.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from types import MappingProxyType
from typing import Any

import numpy as np

from fxlab.effects import Effect
from fxlab.params.spec import Value
from fxlab.runtime.frame import FrameInputs

_FLOAT_OF = {1: "r32f", 2: "rg32f", 4: "rgba32f"}
_COMPONENTS = {"r8": 1, "rg8": 2, "rgba8": 4}


def with_float_output(effect: Effect) -> Effect:
    """A copy of the effect whose output resource is a 32-bit float target of the same shape."""
    spec = effect.spec
    res = spec.resources.get(spec.output)
    if res is None or res.is_input or res.format not in _COMPONENTS:
        return effect
    promoted = dataclasses.replace(res, format=_FLOAT_OF[_COMPONENTS[res.format]])
    resources = dict(spec.resources)
    resources[spec.output] = promoted
    return dataclasses.replace(effect, spec=dataclasses.replace(spec, resources=MappingProxyType(resources)))


def _describe(data: np.ndarray) -> str:
    bad = ~np.isfinite(data)
    nan = int(np.count_nonzero(np.isnan(data)))
    inf = int(np.count_nonzero(bad)) - nan
    where = np.argwhere(bad)[0].tolist()
    layout = "[face/slice, row, column, channel]" if data.ndim == 4 else "[row from bottom, column, channel]"
    return f"{int(np.count_nonzero(bad))} non-finite values ({nan} NaN, {inf} Inf), first at {where} {layout}"


def non_finite_targets(
    effect: Effect,
    values: Mapping[str, Value] | None,
    size: tuple[int, int],
    inputs: FrameInputs | None = None,
    frames: int = 1,
    ctx: Any = None,
) -> tuple[list[str], list[str]]:
    """Render like `render_effect` with every pass captured; returns (problems, float targets checked).

    Each problem names the frame, the pass and the resource holding NaN or Inf.
    """
    from fxlab.runtime.executor import Renderer
    from fxlab.runtime.render import shared_context

    ctx = ctx or shared_context()
    promoted = with_float_output(effect)
    renderer = Renderer(ctx, promoted, size)
    problems: list[str] = []
    checked: set[str] = set()
    try:
        base = inputs or FrameInputs()
        names = [p.spec.name for p in renderer.plan.passes]
        for n in range(max(1, frames)):
            frame = FrameInputs(time=base.time + n * base.time_delta, time_delta=base.time_delta,
                                frame=base.frame + n, mouse=base.mouse, camera=base.camera)
            result = renderer.render(values, frame, capture=names)
            for key, data in result.captures.items():
                if ":" not in key or data.dtype.kind != "f":  # "pass" duplicates "pass:first resource"
                    continue
                checked.add(key)
                if not np.isfinite(data).all():
                    pass_name, resource = key.split(":", 1)
                    problems.append(f"frame {n}: pass '{pass_name}' wrote {_describe(data)} to '{resource}'")
    finally:
        renderer.release()
    return problems, sorted(checked)
