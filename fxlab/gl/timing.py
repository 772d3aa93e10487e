"""Per-pass timing: GPU timer queries on real GPUs, finish-fenced wall time on software GL.

llvmpipe's timer queries do not measure rasterisation (TECHNIQUES 0.1: a 47 ms pass read
1.7 ms), so on software renderers fxlab times a pass by finishing the context before and
after it. That serialises the frame, which is why it is a profiling mode and every figure
says which method produced it.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import moderngl


@dataclass(frozen=True)
class PassTiming:
    name: str
    gpu_ms: float
    cpu_ms: float
    method: str  # "timer-query" or "finish"
    process_ms: float = 0.0  # "finish": CPU time of the whole process between the fences (a software
    # renderer's threads do the pass's work there, so this counts it whatever else runs); else 0


class PassTimer:
    """Times one pass at a time: `begin()`, run the pass, `end(name)`."""

    def __init__(self, ctx: moderngl.Context, method: str) -> None:
        if method not in ("timer-query", "finish"):
            raise ValueError(f"unknown timing method '{method}'")
        self.ctx = ctx
        self.method = method
        self._query: Any = ctx.query(time=True) if method == "timer-query" else None
        self._open = False
        self._cpu0 = 0.0
        self._process0 = 0.0

    def begin(self) -> None:
        if self.method == "finish":
            self.ctx.finish()
        self._cpu0 = time.perf_counter()
        self._process0 = time.process_time()
        if self._query is not None:
            self._query.__enter__()
            self._open = True

    def end(self, name: str) -> PassTiming:
        """CPU ms: Python and driver submission time; GPU ms: the query, or the time until finish() returns."""
        cpu_ms = (time.perf_counter() - self._cpu0) * 1000.0
        if self._query is not None:
            self._query.__exit__(None, None, None)
            self._open = False
            gpu_ms = self._query.elapsed / 1e6
        else:
            self.ctx.finish()
            gpu_ms = (time.perf_counter() - self._cpu0) * 1000.0
            return PassTiming(name, gpu_ms, cpu_ms, self.method, (time.process_time() - self._process0) * 1000.0)
        return PassTiming(name, gpu_ms, cpu_ms, self.method)

    def cancel(self) -> None:
        """Close a query left open by a pass that failed, so the next begin() is valid."""
        if self._open:
            self._query.__exit__(None, None, None)
            self._open = False

    def release(self) -> None:
        self.cancel()
        self._query = None  # moderngl 5.13 queries have no release(): dropping the object frees it
