"""The whole shipped snapshot suite on a Dask LocalCluster equals `--jobs 1`, byte for byte.

    .venv/bin/python tools/check_cluster_suite.py [--workers 2] [EFFECT ...]

Renders every case of the suite (every shipped effect x preset, or the effects named) once
with one job in this process, then runs the suite through `run_suite` on a LocalCluster of N
single-thread worker processes against tests/golden (so the goldens are checked there too),
and compares every image with the one-job render. Prints the case count, the wall times and
how many images are identical; exits 1 on any difference, error or failed golden.

Too slow for CI on two cores (the one-job pass alone is ~11 s on a quiet machine, the cluster
run as much again plus its start); tests/gl/test_sweep_cluster.py runs the same check on
lookdev's cases.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from fxlab.effects import list_effects
from fxlab.testing.cluster import dask_engine
from fxlab.testing.runner import render_cases
from fxlab.testing.suite import collect_cases, run_suite

REPO = Path(__file__).resolve().parents[1]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("effects", nargs="*", help="effects to check (default: every shipped effect)")
    args = ap.parse_args()
    effects = args.effects or sorted(list_effects())
    cases = collect_cases(effects)[0]
    print(f"snapshot suite: {len(cases)} cases of {len(effects)} effects ({', '.join(effects)})")

    start = time.perf_counter()
    serial = render_cases(cases, jobs=1)
    one_job = time.perf_counter() - start
    print(f"  --jobs 1                     {one_job:7.2f} s")

    from distributed import LocalCluster

    start = time.perf_counter()
    with LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None) as cluster, tempfile.TemporaryDirectory() as report:  # fmt: skip
        up = time.perf_counter() - start
        start = time.perf_counter()
        result = run_suite(effects, golden_dir=REPO / "tests" / "golden", report_dir=Path(report),
                           engine=dask_engine(cluster.scheduler_address))  # fmt: skip
        on_cluster = time.perf_counter() - start
    print(f"  LocalCluster, {args.workers} workers     {on_cluster:7.2f} s  (cluster start {up:.2f} s, not counted)")

    by_key = {r.key: r for r in serial}
    same = differ = 0
    for outcome in result.outcomes:
        a, b = by_key.get(outcome.rendered.key), outcome.rendered
        if a is not None and a.image is not None and b.image is not None and a.error is None and b.error is None \
                and np.array_equal(a.image, b.image):
            same += 1
        else:
            differ += 1
            print(f"  DIFFERENT or failed: {b.key} {b.error or ''}")
    statuses: dict[str, int] = {}
    for o in result.outcomes:
        statuses[o.status] = statuses.get(o.status, 0) + 1
    print(f"  identical to --jobs 1: {same} of {len(result.outcomes)}; goldens: "
          + ", ".join(f"{n} {s}" for s, n in sorted(statuses.items())))
    ok = differ == 0 and len(result.outcomes) == len(serial) and result.ok
    print("OK" if ok else "FAILED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
