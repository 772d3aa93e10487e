"""Sweep and snapshot throughput: one process, local jobs and a local Dask cluster, with the overhead per task.

    .venv/bin/python tools/bench_sweep.py [--cells 64] [--size 64] [--workers 2] [--snapshot EFFECT ...]

Renders an 8x8 sweep of lookdev (specExponent x rimPower, 64 images at 64x64 by default) and,
optionally, the snapshot cases of the named effects, with `--jobs 1`, `--jobs N` and a Dask
LocalCluster of N single-thread workers; checks every engine gives the bytes of the first,
and prints the wall time and the scheduling overhead per task: (wall x workers - summed render
time) / tasks, the time a worker spends on anything but rendering (start-up amortised, pickling,
transport, waiting). Cluster start-up is timed apart from the run.
"""

from __future__ import annotations

import argparse
import math
import time
from collections.abc import Callable, Sequence

import numpy as np

from fxlab.app.opening import open_effect
from fxlab.sweep.axes import parse_vary
from fxlab.sweep.run import plan_sweep
from fxlab.testing.cluster import render_on_cluster
from fxlab.testing.runner import Rendered, render_cases
from fxlab.testing.settings import Case
from fxlab.testing.suite import collect_cases


def _time(label: str, workers: int, run: Callable[[], list[Rendered]], reference: list[Rendered] | None
          ) -> list[Rendered]:
    start = time.perf_counter()
    out = run()
    wall = time.perf_counter() - start
    busy = sum(r.seconds for r in out)
    overhead = (wall * workers - busy) / len(out)
    errors = [r.error for r in out if r.error]
    same = "" if reference is None else (" identical" if all(
        a.image is not None and b.image is not None and np.array_equal(a.image, b.image)
        for a, b in zip(reference, out, strict=True)) else " DIFFERENT")
    print(f"  {label:<22} {wall:7.2f} s wall  {1000 * busy / len(out):7.1f} ms render/task  "
          f"{1000 * overhead:7.1f} ms overhead/task{same}{'  errors: ' + str(len(errors)) if errors else ''}")
    return out


def _engines(name: str, cases: Sequence[Case], workers: int) -> None:
    print(f"{name}: {len(cases)} tasks")
    ref = _time("--jobs 1", 1, lambda: render_cases(cases, 1), None)
    _time(f"--jobs {workers}", workers, lambda: render_cases(cases, workers), ref)
    from distributed import Client, LocalCluster

    start = time.perf_counter()
    with LocalCluster(n_workers=workers, threads_per_worker=1, host="127.0.0.1", dashboard_address=None) as c, \
            Client(c):
        print(f"  (cluster start {time.perf_counter() - start:.2f} s)")
        _time(f"dask {workers} workers", workers, lambda: render_on_cluster(cases, c.scheduler_address), ref)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cells", type=int, default=64)
    ap.add_argument("--size", type=int, default=64)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--snapshot", nargs="*", default=[])
    args = ap.parse_args()
    side = max(1, math.isqrt(args.cells))
    opened = open_effect("lookdev")
    axes = [parse_vary(f"specExponent=4..1024:{side}", opened.effect.params),
            parse_vary(f"rimPower=1..8:{side}", opened.effect.params)]
    plan = plan_sweep(opened, axes, size=(args.size, args.size))
    _engines(f"sweep {side}x{side} at {args.size}^2", plan.cases, args.workers)
    if args.snapshot:
        _engines("snapshot " + " ".join(args.snapshot), collect_cases(args.snapshot)[0], args.workers)


if __name__ == "__main__":
    main()
