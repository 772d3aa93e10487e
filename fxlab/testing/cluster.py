"""Rendering cases on a Dask distributed cluster: the same `render_case` as a local run, on other processes.

Each worker thread opens its own headless EGL context (a GL context belongs to the thread that
made it current) and renders the cases it is given; images come back to the caller as
RGBA uint8 arrays. A task is a `Case` (effect folder, preset file, values, size, time), so a
worker needs fxlab installed and the effect and preset files at the same paths (a shared
folder). Dask re-runs the tasks of a worker that is lost mid-run on the others; results are
collected as the scheduler reports them done, and come back in case order.
Dask is optional (`pip install 'fxlab[dask]'`).
"""

from __future__ import annotations

import contextlib
import logging
import threading
import uuid
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from fxlab.testing.runner import Progress, Rendered, render_case
from fxlab.testing.settings import Case

_LOCAL = threading.local()


class ClusterError(Exception):
    """Dask is missing, or the scheduler cannot be reached."""


def render_on_worker(case: Case, run: str = "") -> Rendered:
    """The task: render one case with this worker thread's own context.

    Loaded effects are kept for the tasks of one run (`run`, an id per call of
    render_on_cluster) and dropped when the next run starts: a worker outlives runs, and the
    effect's files may have changed in between.
    """
    from fxlab.gl.context import create_headless_context

    ctx = getattr(_LOCAL, "ctx", None)
    if ctx is None:
        ctx = _LOCAL.ctx = create_headless_context()
    if getattr(_LOCAL, "run", None) != run or not run:
        _LOCAL.run, _LOCAL.cache = run, {}
    cache: dict[Path, Any] = _LOCAL.cache
    return render_case(case, ctx=ctx, cache=cache)


def _client(address: str | None, local_workers: int, stack: contextlib.ExitStack) -> Any:
    try:
        from distributed import Client, LocalCluster  # untyped: called through Any below
    except ImportError:
        raise ClusterError("running on a cluster needs Dask: pip install 'fxlab[dask]'") from None
    client_type: Any = Client
    cluster_type: Any = LocalCluster
    if address:
        try:
            return stack.enter_context(client_type(address, timeout="10s"))
        except (OSError, TimeoutError) as exc:
            raise ClusterError(f"cannot reach the Dask scheduler at {address}: {exc}") from None
    cluster = stack.enter_context(cluster_type(n_workers=max(1, local_workers), threads_per_worker=1,
                                               processes=True, host="127.0.0.1", dashboard_address=None,
                                               silence_logs=logging.ERROR))
    return stack.enter_context(client_type(cluster))


def render_on_cluster(cases: Sequence[Case], address: str | None = None, local_workers: int = 0,
                      on_done: Progress | None = None,
                      on_client: Callable[[Any], None] | None = None) -> list[Rendered]:
    """Render every case on the scheduler at `address`, or on a LocalCluster of `local_workers` processes.

    `on_done` is called as the scheduler reports each case finished; `on_client` gets the
    client once tasks are submitted (tests use it to take a worker away mid-run).
    """
    from distributed import as_completed as completed

    as_completed: Any = completed

    found: list[Rendered | None] = [None] * len(cases)
    with contextlib.ExitStack() as stack:
        client = _client(address, local_workers, stack)
        run = uuid.uuid4().hex
        futures = [client.submit(render_on_worker, c, run, pure=False, key=f"fxlab-render-{run[:8]}-{i}-{c.key}")
                   for i, c in enumerate(cases)]
        index = {f.key: i for i, f in enumerate(futures)}
        if on_client:
            on_client(client)
        for future in as_completed(futures):
            i = index[future.key]
            try:
                r = future.result()
            except Exception as exc:  # a task that killed every worker it ran on (KilledWorker), and the like
                r = Rendered(cases[i].key, error=f"the cluster could not render this case: {type(exc).__name__}: {exc}")
            found[i] = r
            if on_done:
                on_done(i, cases[i], r)
    return [r if r is not None else Rendered(c.key, error="not rendered") for r, c in zip(found, cases, strict=True)]


def dask_engine(address: str | None, local_workers: int = 0) -> Callable[[Sequence[Case], Progress | None],
                                                                         list[Rendered]]:
    """A renderer of cases for the snapshot suite and sweeps: the scheduler at `address`, or a LocalCluster."""
    def run(cases: Sequence[Case], on_done: Progress | None) -> list[Rendered]:
        return render_on_cluster(cases, address, local_workers, on_done)
    return run
