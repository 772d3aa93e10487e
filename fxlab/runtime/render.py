"""One-shot headless renders of a loaded effect: the path shared by `fxlab render`, snapshots and tests."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from fxlab.effects import Effect, load_effect
from fxlab.gl.context import create_headless_context, renderer_info
from fxlab.params.spec import Value
from fxlab.runtime.executor import FrameResult, Renderer
from fxlab.runtime.frame import FrameInputs
from fxlab.runtime.programs import ProgramPool
from fxlab.runtime.supersample import downsample, supersampled_size
from fxlab.runtime.texture_pool import TexturePool

_CONTEXT: Any = None


def shared_context() -> Any:
    """One headless context per process: creating EGL contexts is slow and they are not freed promptly."""
    global _CONTEXT
    if _CONTEXT is None:
        _CONTEXT = create_headless_context()
    return _CONTEXT


@dataclass
class RenderOutcome:
    image: np.ndarray  # the output (or captured pass) in GL order
    result: FrameResult
    warnings: list[str] = field(default_factory=list)
    renderer: dict[str, str | None] = field(default_factory=dict)


def render_effect(
    effect: Effect | str | Path,
    values: Mapping[str, Value] | None = None,
    size: tuple[int, int] = (512, 512),
    inputs: FrameInputs | None = None,
    capture_pass: str | None = None,
    frames: int = 1,
    ctx: Any = None,
    ss: int = 1,
    pool: ProgramPool | None = None,
    textures: TexturePool | None = None,
) -> RenderOutcome:
    """Render `frames` frames (persistent resources need more than one) and return the last image.

    `ss` 2 or 4 renders at that many times the size and averages the blocks (supersampling).
    `pool` lends programs kept from earlier renders on the same context (fxlab.runtime.programs),
    `textures` input textures (fxlab.runtime.texture_pool).
    """
    eff = effect if isinstance(effect, Effect) else load_effect(effect)
    ctx = ctx or shared_context()
    keep = (capture_pass.partition(":")[0],) if capture_pass else ()  # "pass", "pass:resource" or "resource"
    renderer = Renderer(ctx, eff, supersampled_size(size, ss), keep=keep, pool=pool, textures=textures)
    try:
        inputs = inputs or FrameInputs()
        result = FrameResult()
        for n in range(max(1, frames)):
            frame_inputs = FrameInputs(
                time=inputs.time + n * inputs.time_delta,
                time_delta=inputs.time_delta,
                frame=inputs.frame + n,
                mouse=inputs.mouse,
                camera=inputs.camera,
            )
            result = renderer.render(values, frame_inputs, capture=keep)
        image = renderer.captured(result, capture_pass) if capture_pass else renderer.output_image()
        if ss > 1 and image.shape[-3:-1] == (size[1] * ss, size[0] * ss):  # a fixed-size target stays as it is
            image = downsample(image, ss)
        return RenderOutcome(
            image, result, list(eff.warnings) + renderer.warnings, renderer_info(ctx).as_dict()
        )
    finally:
        renderer.release()
