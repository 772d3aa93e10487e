"""Workers started ahead of the render collect the cases themselves and render them from the effects they
loaded: the same cases and images as collecting and rendering in this process; any failure falls back."""

from __future__ import annotations

import numpy as np
import pytest

from fxlab.effects import EffectError
from fxlab.testing.runner import render_cases, start_workers
from fxlab.testing.suite import collect_cases

pytestmark = pytest.mark.gl


def test_a_worker_collects_the_cases_and_renders_them_as_this_process_does() -> None:
    expected, loaded = collect_cases(["lookdev"], (32, 32))
    workers = start_workers(1)
    try:
        found = workers.collect(["lookdev"], (32, 32))
        assert found is not None
        assert found == (expected, loaded)
        rendered = render_cases(found[0], jobs=1, timeout=120, workers=workers)  # renders in that worker
    finally:
        workers.stop()
    here = render_cases(expected, jobs=1)
    for a, b in zip(rendered, here, strict=True):
        assert a.error is None and b.error is None
        assert a.image is not None and b.image is not None and np.array_equal(a.image, b.image)


def test_an_unknown_effect_is_left_to_this_process() -> None:
    workers = start_workers(1)
    try:
        assert workers.collect(["no-such-effect"], (32, 32)) is None  # the worker says it failed
        assert workers.collect(["lookdev"], (32, 32)) == collect_cases(["lookdev"], (32, 32))  # and goes on
    finally:
        workers.stop()
    with pytest.raises(EffectError, match="no-such-effect"):
        collect_cases(["no-such-effect"])  # what run_suite then does: the usage error, exit 2
