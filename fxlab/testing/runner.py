"""Rendering snapshot cases deterministically, serially or in worker processes.

Every case goes through `fxlab.runtime.render.render_effect`, the path `fxlab render` uses, with
a fixed clock and frame index and no multisampling, so a render depends only on the effect, the
preset and the rasterizer. With `jobs > 1` cases are spread over spawned processes, each with its
own EGL context (a GL context cannot cross a fork); results come back in case order and are
identical to a serial run.
"""

from __future__ import annotations

import multiprocessing
import time
import traceback
from collections.abc import Callable, Sequence
from concurrent.futures import Future, ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from fxlab.testing.compare import SnapshotSettingsError, as_rgba8
from fxlab.testing.settings import Case


@dataclass
class Rendered:
    """What rendering one case produced: an RGBA uint8 image (GL order) or the error that stopped it."""

    key: str
    image: np.ndarray | None = None
    error: str | None = None
    warnings: list[str] = field(default_factory=list)
    renderer: dict[str, str | None] = field(default_factory=dict)
    seconds: float = 0.0


def _known_errors() -> tuple[type[BaseException], ...]:
    from fxlab.effects import EffectError
    from fxlab.gl.context import GLUnavailable
    from fxlab.graph.errors import GraphError
    from fxlab.presets.model import PresetError
    from fxlab.runtime.executor import RenderError
    from fxlab.yamlio import YamlError

    return (EffectError, GLUnavailable, GraphError, PresetError, RenderError, YamlError, SnapshotSettingsError)


def render_case(case: Case, ctx: Any = None, cache: dict[Path, Any] | None = None) -> Rendered:
    """Render one case; every failure (bad effect, preset, shader, driver crash text) becomes `error`."""
    from fxlab.effects import load_effect
    from fxlab.gl.context import renderer_info
    from fxlab.runtime.frame import FrameInputs
    from fxlab.runtime.render import load_values, render_effect, shared_context

    start = time.perf_counter()
    out = Rendered(case.key)
    if case.problem:
        out.error = case.problem
        return out
    try:
        ctx = ctx or shared_context()
        out.renderer = renderer_info(ctx).as_dict()
        effect = cache.get(case.effect_root) if cache is not None else None
        if effect is None:
            effect = load_effect(case.effect_root)
            if cache is not None:
                cache[case.effect_root] = effect
        values, warnings = load_values(effect, str(case.preset_path)) if case.preset_path else ({}, [])
        inputs = FrameInputs(time=case.time, frame=0)
        outcome = render_effect(effect, values, case.size, inputs, frames=case.frames, ctx=ctx)
        out.image = as_rgba8(outcome.image)
        out.warnings = list(dict.fromkeys(warnings + outcome.warnings))
    except _known_errors() as exc:
        out.error = str(exc)
    except Exception as exc:  # a bug or a driver failure must fail this case, not the whole suite
        out.error = f"{type(exc).__name__}: {exc}\n{traceback.format_exc(limit=6)}"
    out.seconds = time.perf_counter() - start
    return out


_WORKER_CACHE: dict[Path, Any] = {}


def _worker_render(case: Case) -> Rendered:
    return render_case(case, cache=_WORKER_CACHE)


Progress = Callable[[int, Case, Rendered], None]


def render_cases(cases: Sequence[Case], jobs: int = 1, on_done: Progress | None = None,
                 on_start: Callable[[int, Case], None] | None = None) -> list[Rendered]:
    """Render every case (in `jobs` processes when > 1); results are in the order of `cases`.

    `on_start` is called before each case of a serial run; `on_done` after each case either way.
    """
    if jobs <= 1 or len(cases) <= 1:
        cache: dict[Path, Any] = {}
        results = []
        for i, case in enumerate(cases):
            if on_start:
                on_start(i, case)
            r = render_case(case, cache=cache)
            results.append(r)
            if on_done:
                on_done(i, case, r)
        return results
    return _render_parallel(cases, jobs, on_done)


def _render_parallel(cases: Sequence[Case], jobs: int, on_done: Progress | None) -> list[Rendered]:
    found: list[Rendered | None] = [None] * len(cases)
    context = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=min(jobs, len(cases)), mp_context=context) as pool:
        futures: dict[Future[Rendered], int] = {pool.submit(_worker_render, c): i for i, c in enumerate(cases)}
        for fut in as_completed(futures):
            i = futures[fut]
            try:
                r = fut.result()
            except BrokenProcessPool:
                r = Rendered(cases[i].key, error="the worker process died while rendering "
                             "(a crash in the GL driver?); run without --jobs to see it")
            except Exception as exc:  # an unpicklable result or similar: this case fails, the rest go on
                r = Rendered(cases[i].key, error=f"{type(exc).__name__}: {exc}")
            found[i] = r
            if on_done:
                on_done(i, cases[i], r)
    return [r if r is not None else Rendered(c.key, error="not rendered") for r, c in zip(found, cases, strict=True)]
