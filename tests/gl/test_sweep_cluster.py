"""Sweeps on a real Dask LocalCluster (2 single-thread worker processes on 127.0.0.1): same bytes, lost workers."""

from __future__ import annotations

import os
import signal
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from fxlab.app.opening import open_effect
from fxlab.sweep.axes import parse_vary
from fxlab.sweep.run import SweepPlan, dask_engine, local_engine, plan_sweep, run_sweep
from fxlab.testing.cluster import render_on_cluster
from fxlab.testing.runner import Rendered

distributed = pytest.importorskip("distributed")
pytestmark = pytest.mark.gl


@pytest.fixture(scope="module")
def cluster() -> Iterator[Any]:
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                  dashboard_address=None) as c:
        yield c


@pytest.fixture(scope="module")
def plan() -> SweepPlan:
    opened = open_effect("lookdev")
    axes = [parse_vary(v, opened.effect.params) for v in ("specExponent=8..512:3", "keyIntensity=0.5,2")]
    return plan_sweep(opened, axes, size=(40, 32))


@pytest.fixture(scope="module")
def local(plan: SweepPlan) -> list[Rendered]:
    return local_engine(1)(plan.cases, None)


def _same(a: list[Rendered], b: list[Rendered]) -> None:
    assert [r.key for r in a] == [r.key for r in b]
    for x, y in zip(a, b, strict=True):
        assert x.error is None and y.error is None, (x.error, y.error)
        assert x.image is not None and y.image is not None and np.array_equal(x.image, y.image), x.key
        assert x.renderer == y.renderer


def test_a_cluster_renders_the_bytes_a_local_run_renders(cluster: Any, plan: SweepPlan, local: list[Rendered],
                                                         tmp_path: Path) -> None:
    done: list[int] = []
    result = run_sweep(plan, tmp_path, dask_engine(cluster.scheduler_address), on_done=lambda i, c, r: done.append(i))
    _same(local, result.rendered)
    assert sorted(done) == list(range(len(plan.cases)))  # progress: one report per task, as each finished
    assert (tmp_path / "sheet.png").is_file() and (tmp_path / "index.html").is_file()


def test_a_worker_killed_mid_run_still_yields_every_result(cluster: Any, plan: SweepPlan,
                                                          local: list[Rendered]) -> None:
    killed: list[str] = []

    def kill_a_busy_worker(client: Any) -> None:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            busy = [w for w, tasks in client.processing().items() if tasks]
            if busy:
                pids = client.run(os.getpid, workers=[busy[0]])
                os.kill(pids[busy[0]], signal.SIGKILL)  # the nanny starts a fresh worker; its tasks run again
                killed.append(busy[0])
                return
            time.sleep(0.02)

    rendered = render_on_cluster(plan.cases, cluster.scheduler_address, on_client=kill_a_busy_worker)
    assert killed, "no worker was busy to be killed"
    _same(local, rendered)


def test_the_snapshot_suite_on_the_cluster_passes_with_the_images_of_one_job(cluster: Any, tmp_path: Path) -> None:
    from fxlab.testing.cluster import dask_engine as snapshot_engine
    from fxlab.testing.runner import render_cases
    from fxlab.testing.suite import collect_cases, run_suite
    from tests.helpers import REPO

    result = run_suite(["lookdev"], golden_dir=REPO / "tests" / "golden", report_dir=tmp_path,
                       engine=snapshot_engine(cluster.scheduler_address))
    assert result.ok and {o.status for o in result.outcomes} == {"passed"}
    serial = render_cases(collect_cases(["lookdev"])[0], jobs=1)
    _same(serial, [o.rendered for o in result.outcomes])
