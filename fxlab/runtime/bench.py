"""Benchmarking an effect (`fxlab bench`): per-pass GPU and CPU milliseconds and frames per second.

Two loops run the same frames. The profiled loop times every pass with the renderer's
PassTimer: GPU timer queries on real GPUs, or, on software renderers whose timer queries
miss rasterisation (llvmpipe, TECHNIQUES §0.1), the wall time between finishing the context
before and after the pass. Profiling serialises the frame, so frames per second come from a
second, unprofiled loop that only finishes the context at the end of each frame. Every figure
says which method produced it.
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Mapping
from dataclasses import asdict, dataclass, field
from typing import Any

from fxlab.effects import Effect
from fxlab.gl.context import finish, renderer_info
from fxlab.params.spec import Value
from fxlab.runtime.executor import Renderer, default_timing
from fxlab.runtime.frame import FrameInputs

METHOD_NOTES = {
    "finish": "wall time between glFinish before and after each pass (software GL: its timer queries "
              "do not measure rasterisation); serialises the frame",
    "timer-query": "GL_TIME_ELAPSED timer query around each pass",
}  # fmt: skip


@dataclass
class PassFigures:
    name: str
    gpu_ms: float  # median over the profiled frames
    gpu_ms_mean: float
    cpu_ms: float  # median: Python + driver submission, before the GPU finishes
    cpu_ms_mean: float
    method: str
    process_ms: float = 0.0  # median process CPU time between the fences ("finish" only, else 0)


@dataclass
class BenchReport:
    effect: str
    size: tuple[int, int]
    frames: int
    warmup: int
    method: str
    method_note: str
    renderer: dict[str, str | None]
    passes: list[PassFigures] = field(default_factory=list)
    skipped: list[str] = field(default_factory=list)
    frame_ms: float = 0.0  # median wall time of an unprofiled frame, finished
    frame_ms_mean: float = 0.0
    fps: float = 0.0  # 1000 / frame_ms
    frame_method: str = "wall time per frame, glFinish at the end of each frame, no per-pass profiling"

    def as_dict(self) -> dict[str, Any]:
        return asdict(self)


def bench_effect(ctx: Any, effect: Effect, values: Mapping[str, Value] | None, size: tuple[int, int],
                 frames: int = 20, warmup: int = 2, method: str = "auto") -> BenchReport:  # fmt: skip
    """Profile `frames` frames after `warmup` untimed ones (shader JIT and first uploads)."""
    method = default_timing(ctx) if method == "auto" else method
    report = BenchReport(effect.name, size, frames, warmup, method, METHOD_NOTES[method],
                         renderer_info(ctx).as_dict())  # fmt: skip
    timings: dict[str, list[tuple[float, float, float]]] = {}
    profiled = Renderer(ctx, effect, size, timing=method)
    try:
        for n in range(warmup + frames):
            result = profiled.render(values, FrameInputs(frame=n, time=n / 60.0))
            if n >= warmup:
                for t in result.timings:
                    timings.setdefault(t.name, []).append((t.gpu_ms, t.cpu_ms, t.process_ms))
        report.skipped = list(result.skipped)
    finally:
        profiled.release()
    for name, rows in timings.items():
        gpu, cpu = [r[0] for r in rows], [r[1] for r in rows]
        report.passes.append(PassFigures(name, statistics.median(gpu), statistics.fmean(gpu),
                                         statistics.median(cpu), statistics.fmean(cpu), method,
                                         statistics.median(r[2] for r in rows)))  # fmt: skip
    plain = Renderer(ctx, effect, size)
    try:
        walls: list[float] = []
        for n in range(warmup + frames):
            t0 = time.perf_counter()
            plain.render(values, FrameInputs(frame=n, time=n / 60.0))
            finish(ctx)
            if n >= warmup:
                walls.append((time.perf_counter() - t0) * 1000.0)
    finally:
        plain.release()
    report.frame_ms = statistics.median(walls)
    report.frame_ms_mean = statistics.fmean(walls)
    report.fps = 1000.0 / report.frame_ms if report.frame_ms > 0 else float("inf")
    return report


def format_report(r: BenchReport) -> str:
    info = r.renderer
    lines = [f"bench '{r.effect}' at {r.size[0]}x{r.size[1]}: {r.frames} frames after {r.warmup} warm-up",
             f"renderer: {info.get('renderer')} / {info.get('version')}",
             f"per-pass method: {r.method} ({r.method_note})", ""]  # fmt: skip
    rows = [("pass", "gpu ms", "(mean)", "cpu ms", "(mean)")]
    for p in r.passes:
        rows.append((p.name, f"{p.gpu_ms:.3f}", f"{p.gpu_ms_mean:.3f}", f"{p.cpu_ms:.3f}", f"{p.cpu_ms_mean:.3f}"))
    rows.append(("all passes", f"{sum(p.gpu_ms for p in r.passes):.3f}", "", f"{sum(p.cpu_ms for p in r.passes):.3f}",
                 ""))  # fmt: skip
    widths = [max(len(row[i]) for row in rows) for i in range(5)]
    for row in rows:
        cells = [c.rjust(w) for c, w in zip(row[1:], widths[1:], strict=True)]
        lines.append("  " + "  ".join([row[0].ljust(widths[0]), *cells]).rstrip())
    if r.skipped:
        lines.append(f"  skipped (enabled_by off): {', '.join(r.skipped)}")
    lines += ["", f"frame: {r.frame_ms:.3f} ms median ({r.frame_ms_mean:.3f} mean) = {r.fps:.1f} fps "
                  f"[{r.frame_method}]"]  # fmt: skip
    return "\n".join(lines) + "\n"
