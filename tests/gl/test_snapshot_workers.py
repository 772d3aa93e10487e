"""Workers started ahead of the render collect the cases themselves and render them from the effects they
loaded: the same cases and images as collecting and rendering in this process; any failure falls back."""

from __future__ import annotations

import numpy as np
import pytest

from fxlab.effects import EffectError
from fxlab.testing.runner import deal, render_cases, start_workers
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


def test_two_workers_collect_halves_and_give_the_cases_in_the_suite_order() -> None:
    refs = ["lookdev", "focus", "translucency"]
    expected = collect_cases(refs, (32, 32))
    workers = start_workers(2)
    try:
        assert workers.collect(refs, (32, 32)) == expected  # lookdev + translucency on one, focus on the other
        assert workers.collect(["lookdev", "no-such-effect"], (32, 32)) is None  # left to this process
        assert workers.collect(["focus", "lookdev"], (32, 32)) == collect_cases(["focus", "lookdev"], (32, 32))
    finally:
        workers.stop()


def test_deal_spreads_neighbours_round_robin() -> None:
    assert deal(5, 2) == [[0, 2, 4], [1, 3]]
    assert deal(1, 3) == [[0], [], []]
    assert deal(4, 1) == [[0, 1, 2, 3]]
    assert sorted(i for hand in deal(9, 4) for i in hand) == list(range(9))
