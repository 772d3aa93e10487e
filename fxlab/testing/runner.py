"""Rendering snapshot cases deterministically, serially or in worker processes.

Every case goes through `fxlab.runtime.render.render_effect`, the path `fxlab render` uses, with
a fixed clock and frame index and no multisampling, so a render depends only on the effect, the
preset and the rasterizer. With `jobs > 1`, or a per-case timeout, cases are spread over spawned
processes, each with its own EGL context (a GL context cannot cross a fork); results come back in
case order and are identical to a serial run. A case past its timeout, or whose worker crashes,
fails alone: its worker is killed and replaced.
"""

from __future__ import annotations

import contextlib
import dataclasses
import math
import multiprocessing
import time
import traceback
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from multiprocessing.connection import Connection
from multiprocessing.connection import wait as connection_wait
from multiprocessing.process import BaseProcess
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


def render_case(case: Case, ctx: Any = None, cache: dict[Path, Any] | None = None, pool: Any = None,
                textures: Any = None) -> Rendered:  # fmt: skip
    """Render one case; every failure (bad effect, preset, shader, driver crash text) becomes `error`.

    `cache` keeps loaded effects by folder, `pool` (a fxlab.runtime.programs.ProgramPool on
    `ctx`) linked programs and `textures` (a fxlab.runtime.texture_pool.TexturePool on `ctx`)
    input textures, for the next cases of the same effect.
    """
    from fxlab.app.opening import open_effect, preset_camera, preset_environments, preset_meshes, read_preset
    from fxlab.gl.context import renderer_info
    from fxlab.runtime.frame import FrameInputs
    from fxlab.runtime.render import render_effect, shared_context
    from fxlab.scene.camera import OrbitCamera

    start = time.perf_counter()
    out = Rendered(case.key)
    if case.problem:
        out.error = case.problem
        return out
    try:
        ctx = ctx or shared_context()
        if pool is not None and pool.ctx is not ctx:
            pool = None  # programs belong to the context that linked them
        if textures is not None and textures.ctx is not ctx:
            textures = None  # and textures to the one that made them
        out.renderer = renderer_info(ctx).as_dict()
        effect = cache.get(case.effect_root) if cache is not None else None
        if effect is None:
            effect = open_effect(case.effect_root).effect
            if cache is not None:
                cache[case.effect_root] = effect
        values: dict[str, Any] = {}
        warnings: list[str] = []
        camera = None
        if case.preset_path:
            preset, _, issues = read_preset(effect, str(case.preset_path))
            values, warnings, camera = dict(preset.values), [str(i) for i in issues], preset_camera(effect, preset)
            effect = preset_environments(preset_meshes(effect, preset), preset)
        values.update(case.values)
        if case.camera:
            base = camera or OrbitCamera.from_spec(effect.spec.camera)
            camera = dataclasses.replace(base, **dict(case.camera))  # type: ignore[arg-type]
        inputs = FrameInputs(time=case.time, frame=0, camera=camera)
        outcome = render_effect(effect, values, case.size, inputs, frames=case.frames, ctx=ctx, ss=case.ss, pool=pool,
                                textures=textures)
        out.image = as_rgba8(outcome.image)
        out.warnings = list(dict.fromkeys(warnings + outcome.warnings))
    except _known_errors() as exc:
        out.error = str(exc)
    except Exception as exc:  # a bug or a driver failure must fail this case, not the whole suite
        out.error = f"{type(exc).__name__}: {exc}\n{traceback.format_exc(limit=6)}"
    out.seconds = time.perf_counter() - start
    return out


def _pools() -> tuple[Any, Any]:
    """A program pool and a texture pool on this process's shared context, or Nones without GL (each
    case then says why)."""
    from fxlab.runtime.programs import ProgramPool
    from fxlab.runtime.render import shared_context
    from fxlab.runtime.texture_pool import TexturePool

    try:
        ctx = shared_context()
    except _known_errors():
        return None, None
    return ProgramPool(ctx), TexturePool(ctx)


def _release(pools: tuple[Any, Any]) -> None:
    for p in pools:
        if p is not None:
            p.release()


Progress = Callable[[int, Case, Rendered], None]

DEFAULT_TIMEOUT = 120.0  # seconds per case for `fxlab snapshot`: llvmpipe has no watchdog


def render_cases(cases: Sequence[Case], jobs: int = 1, on_done: Progress | None = None,
                 on_start: Callable[[int, Case], None] | None = None,
                 timeout: float | None = None, effects: Mapping[Path, Any] | None = None,
                 workers: Workers | None = None) -> list[Rendered]:  # fmt: skip
    """Render every case; results are in the order of `cases`.

    With `jobs > 1` or a `timeout` (seconds per case) cases render in `jobs` spawned worker
    processes; a case that runs past the timeout (an endless loop in a shader hangs a software
    rasterizer for good) or whose worker dies fails alone, and its worker is replaced. Without
    either, cases render in this process, which starts from `effects` (the effects already
    loaded, by folder, as `fxlab.app.opening.open_effect` gave them) instead of loading each
    again. `on_start` is called as each case begins, `on_done` as each ends. `workers` are
    processes started earlier (`start_workers`, so that they start while the cases are
    collected); this call stops them.
    """
    if (jobs <= 1 or len(cases) <= 1) and not timeout:
        if workers is not None:
            workers.stop()
        cache: dict[Path, Any] = dict(effects or {})
        pools = _pools()
        results = []
        try:
            for i, case in enumerate(cases):
                if on_start:
                    on_start(i, case)
                r = render_case(case, cache=cache, pool=pools[0], textures=pools[1])
                results.append(r)
                if on_done:
                    on_done(i, case, r)
        finally:
            _release(pools)
        return results
    return _render_in_workers(cases, max(1, jobs), timeout or None, on_done, on_start, workers)


def uses_workers(jobs: int, timeout: float | None) -> bool:
    """Whether `render_cases` renders in worker processes (given more than one case)."""
    return jobs > 1 or bool(timeout)


class Workers:
    """Worker processes started ahead of `render_cases`: their interpreter start, imports and GL
    context (about a second each) overlap with whatever the caller does meanwhile."""

    def __init__(self, jobs: int) -> None:
        self.context = multiprocessing.get_context("spawn")  # a GL context cannot cross a fork
        self.started = [_Worker.start(self.context) for _ in range(max(1, jobs))]

    def collect(self, refs: Sequence[str], size: tuple[int, int]) -> tuple[list[Case], set[str]] | None:
        """The cases of `refs` (as `fxlab.testing.suite.collect_cases` gives them), collected by the
        workers, which keep the effects they loaded for the cases they render: each effect is
        loaded once instead of once here and once there. With several workers the effect folders
        are dealt out among them (`deal`), so the collection runs in parallel instead of keeping
        all but the first worker idle. None when a worker could not (the caller collects them
        itself, and meets any error itself)."""
        if not self.started:
            return None
        folders = _folders(refs) if len(self.started) > 1 else None
        if folders is None or len(folders) < 2:
            answer = self._ask(0, ("collect", list(refs), size))
            if isinstance(answer, tuple) and len(answer) == 3 and answer[0] == "collected":
                return answer[1], answer[2]
            return None
        shares = deal(len(folders), len(self.started))
        for n, share in enumerate(shares):  # every worker starts collecting before any answer is read
            if share and not self._send(n, ("collect-each", [str(folders[i]) for i in share], size)):
                return None
        groups: list[list[Case]] = [[] for _ in folders]
        loaded: set[str] = set()
        failed = False
        for n, share in enumerate(shares):
            if not share:
                continue
            answer = self._answer(n)
            if isinstance(answer, tuple) and len(answer) == 3 and answer[0] == "collected-each" \
                    and len(answer[1]) == len(share):  # fmt: skip
                for i, found in zip(share, answer[1], strict=True):
                    groups[i] = found
                loaded |= answer[2]
            else:
                failed = True  # read the others' answers all the same, so their pipes stay in step
        if failed:
            return None
        return [c for group in groups for c in group], loaded

    def _send(self, n: int, message: Any) -> bool:
        try:
            self.started[n].conn.send(message)
        except (OSError, ValueError):
            self._replace(n)
            return False
        return True

    def _answer(self, n: int) -> Any:
        """Worker `n`'s next answer past its _READY, or None (and a fresh worker) when it dies or stalls."""
        w = self.started[n]
        try:
            deadline = time.monotonic() + STARTUP_LIMIT
            while True:
                left = deadline - time.monotonic()
                if left <= 0 or not connection_wait([w.conn], left):
                    raise TimeoutError
                answer = w.conn.recv()
                if answer != _READY:
                    return answer
                w.started = True
                deadline = time.monotonic() + STARTUP_LIMIT
        except (OSError, EOFError, TimeoutError):
            self._replace(n)
            return None

    def _ask(self, n: int, message: Any) -> Any:
        return self._answer(n) if self._send(n, message) else None

    def _replace(self, n: int) -> None:
        self.started[n].stop(kill=True)
        self.started[n] = _Worker.start(self.context)

    def stop(self) -> None:
        for w in self.started:  # one still starting has only imported: nothing to finish
            w.stop(kill=not w.started or not w.process.is_alive())
        self.started = []


def start_workers(jobs: int) -> Workers:
    """`jobs` worker processes for a later `render_cases(..., workers=...)`."""
    return Workers(jobs)


def deal(count: int, hands: int) -> list[list[int]]:
    """Indices 0..count-1 dealt round-robin into `hands` lists (effect folders to collecting workers):
    neighbours in the suite's order land on different workers, and no worker gets more than one
    folder more than another."""
    return [list(range(h, count, hands)) for h in range(max(1, hands))]


def _folders(refs: Sequence[str]) -> list[Path] | None:
    """The distinct effect folders `collect_cases` would open for `refs`, in its order; None when
    one does not resolve (the one collecting worker then fails and the caller reports it)."""
    from fxlab.effects import EffectError, resolve_effect
    from fxlab.project import current_project

    try:
        found = [resolve_effect(r) for r in refs] if refs else list(current_project().own_effects().values())
    except (EffectError, OSError, ValueError):
        return None
    return list(dict.fromkeys(found))


_READY = "ready"  # a worker's first message: imports done and GL context made
STARTUP_LIMIT = 120.0  # seconds a spawned worker may take to say it is ready


def _worker_main(conn: Connection) -> None:
    """A worker process: render each case it is sent (None ends it) with its own GL context.

    It says `_READY` once its imports and GL context are done, so a case's timeout counts the
    render, not the start of a process on a loaded machine."""
    from fxlab.runtime.render import shared_context

    with contextlib.suppress(Exception):  # no context: each case reports why when it renders
        shared_context()
    with contextlib.suppress(OSError):
        conn.send(_READY)
    cache: dict[Path, Any] = {}
    pool, textures = _pools()
    while True:
        try:
            case = conn.recv()
        except (EOFError, OSError):
            return
        if case is None:
            return
        if isinstance(case, tuple):  # ("collect" or "collect-each", refs, size): the parent's cases, collected here
            with contextlib.suppress(OSError):
                conn.send(_collected(case[1], case[2], cache, each=case[0] == "collect-each"))
            continue
        r = render_case(case, cache=cache, pool=pool, textures=textures)
        try:
            conn.send(r)
        except Exception as exc:  # an unpicklable result: this case fails, the worker goes on
            conn.send(Rendered(case.key, error=f"{type(exc).__name__}: {exc}", seconds=r.seconds))


def _collected(refs: Sequence[str], size: tuple[int, int], cache: dict[Path, Any],
               each: bool = False) -> tuple[Any, ...]:  # fmt: skip
    """("collected", cases, loaded effect names) for `Workers.collect`, keeping the loaded effects in
    `cache` for the renders; with `each`, ("collected-each", the cases of each ref, names), so the
    parent can put the shares of several workers back in the suite's order; ("failed",) on any
    error, which the parent then meets itself."""
    from fxlab.testing.suite import collect_cases

    try:
        effects: dict[Path, Any] = {}
        if each:
            groups, loaded = [], set()
            for ref in refs:
                cases, names = collect_cases([ref], size, effects)
                groups.append(cases)
                loaded |= names
        else:
            cases, loaded = collect_cases(refs, size, effects)
    except Exception:  # noqa: BLE001 - the parent collects again and reports it as usual
        return ("failed",)
    cache.update(effects)
    return ("collected-each", groups, loaded) if each else ("collected", cases, loaded)


@dataclass
class _Worker:
    process: BaseProcess
    conn: Connection
    index: int = -1  # the case it renders, -1 when idle
    deadline: float = math.inf
    effects: set[Path] = field(default_factory=set)  # effects it has rendered: their generated data is warm
    started: bool = False  # it has said _READY

    @classmethod
    def start(cls, context: Any) -> _Worker:
        parent, child = context.Pipe()
        process = context.Process(target=_worker_main, args=(child,), daemon=True, name="fxlab-snapshot")
        process.start()
        child.close()  # so that the worker's death reads as end-of-file here
        return cls(process, parent)

    def stop(self, kill: bool = False) -> None:
        if not kill:
            with contextlib.suppress(OSError, ValueError):
                self.conn.send(None)
            self.process.join(2.0)
        if self.process.is_alive():
            self.process.kill()
            self.process.join(2.0)
        self.conn.close()


def _next_case(queue: list[int], cases: Sequence[Case], warm: set[Path], elsewhere: set[Path]) -> int:
    """The next case (queue is reversed) of an effect this worker has rendered, else of an effect
    no other worker has, else simply the next one.

    A worker keeps each effect's generated textures and meshes (fxlab.runtime.generated), so
    keeping an effect's presets on one worker builds them once instead of once per worker.
    """
    for at in range(len(queue) - 1, -1, -1):
        if cases[queue[at]].effect_root in warm:
            return queue.pop(at)
    for at in range(len(queue) - 1, -1, -1):
        if cases[queue[at]].effect_root not in elsewhere:
            return queue.pop(at)
    return queue.pop()


def _render_in_workers(cases: Sequence[Case], jobs: int, timeout: float | None, on_done: Progress | None,
                       on_start: Callable[[int, Case], None] | None, early: Workers | None) -> list[Rendered]:
    context = early.context if early is not None else multiprocessing.get_context("spawn")  # no fork: GL
    found: list[Rendered | None] = [None] * len(cases)
    queue = list(range(len(cases)))[::-1]
    count = min(jobs, len(cases))
    workers = early.started[:count] if early is not None else []
    if early is not None:
        for spare in early.started[count:]:
            spare.stop()
        early.started = []
    workers += [_Worker.start(context) for _ in range(count - len(workers))]

    def finish(i: int, r: Rendered) -> None:
        found[i] = r
        if on_done:
            on_done(i, cases[i], r)

    try:
        while queue or any(w.index >= 0 for w in workers):
            for n, w in enumerate(workers):
                if w.index < 0 and queue:
                    if not w.process.is_alive():
                        w.stop(kill=True)
                        w = workers[n] = _Worker.start(context)
                    if len(workers) > 1:  # one worker takes the cases in order; it has every effect warm anyway
                        elsewhere = set().union(*(o.effects for o in workers if o is not w))
                        w.index = _next_case(queue, cases, w.effects, elsewhere)
                    else:
                        w.index = queue.pop()
                    w.effects.add(cases[w.index].effect_root)
                    if not timeout:
                        w.deadline = math.inf
                    else:  # the case's clock starts when the worker is ready (see _worker_main)
                        w.deadline = time.monotonic() + (timeout if w.started else STARTUP_LIMIT)
                    if on_start:
                        on_start(w.index, cases[w.index])
                    with contextlib.suppress(OSError):  # a worker that just died reads as EOF below
                        w.conn.send(cases[w.index])
            busy = [w for w in workers if w.index >= 0]
            wait_for = min(w.deadline for w in busy) - time.monotonic()
            ready = connection_wait([w.conn for w in busy], None if math.isinf(wait_for) else max(0.0, wait_for))
            for n, w in enumerate(workers):
                if w.index < 0:
                    continue
                i, case = w.index, cases[w.index]
                if w.conn in ready:
                    try:
                        r = w.conn.recv()
                        if r == _READY:
                            w.started = True
                            w.deadline = time.monotonic() + timeout if timeout else math.inf
                            continue
                    except (EOFError, OSError):
                        r = Rendered(case.key, error="the worker process died while rendering (a crash in the GL "
                                     "driver?); run without --jobs and with --timeout 0 to see it")
                        w.stop(kill=True)
                        workers[n] = _Worker.start(context) if queue else w
                elif time.monotonic() >= w.deadline and not w.started:
                    r = Rendered(case.key, error=f"the worker process did not start within {STARTUP_LIMIT:g} s "
                                 "(no GL context?); run without --jobs and with --timeout 0 to see why")
                    w.stop(kill=True)
                    workers[n] = _Worker.start(context) if queue else w
                elif time.monotonic() >= w.deadline:
                    r = Rendered(case.key, error=f"timed out after {timeout:g} s (an endless loop in a shader? "
                                 "a software rasterizer never stops one); raise --timeout if the render is "
                                 "just slow", seconds=timeout or 0.0)
                    w.stop(kill=True)
                    workers[n] = _Worker.start(context) if queue else w
                else:
                    continue
                w.index = -1
                workers[n].index = -1
                finish(i, r)
    finally:
        for w in workers:
            w.stop(kill=not w.process.is_alive() or w.index >= 0)
    return [r if r is not None else Rendered(c.key, error="not rendered") for r, c in zip(found, cases, strict=True)]
