"""Debouncing and editor scratch names, without a file system."""

from __future__ import annotations

import pytest

from fxlab.live.debounce import Debouncer
from fxlab.live.patterns import is_temp_name


def test_a_burst_becomes_one_after_the_quiet_spell() -> None:
    d: Debouncer[str] = Debouncer(quiet=0.1, ceiling=1.0)
    for t in (0.0, 0.03, 0.06, 0.09):
        d.touch("a.frag", t)
    assert d.pop_due(0.15) == []
    assert d.next_deadline() == pytest.approx(0.19)
    assert d.pop_due(0.19) == [("a.frag", 0.0)]
    assert len(d) == 0 and d.pop_due(5.0) == []


def test_the_ceiling_reports_a_file_that_never_goes_quiet() -> None:
    d: Debouncer[str] = Debouncer(quiet=0.1, ceiling=0.3)
    due = []
    for step in range(21):  # a touch every 50 ms for a second
        t = step * 0.05
        d.touch("log", t)
        due += [(round(t, 2), first) for _, first in d.pop_due(t)]
    # reported at 0.3, 0.65 and 1.0 (each burst restarts at the next touch): never starved
    assert [(t, round(f, 2)) for t, f in due] == [(0.3, 0.0), (0.65, 0.35), (1.0, 0.7)]


def test_paths_are_independent_and_come_out_oldest_first() -> None:
    d: Debouncer[str] = Debouncer(quiet=0.1)
    d.touch("b", 0.02)
    d.touch("a", 0.0)
    d.touch("c", 0.05)
    d.touch("c", 0.2)
    assert d.pop_due(0.2) == [("a", 0.0), ("b", 0.02)]
    assert "c" in d and d.first_touch("c") == 0.05


def test_a_completed_save_may_shorten_the_wait_and_a_later_event_restores_it() -> None:
    d: Debouncer[str] = Debouncer(quiet=0.1, ceiling=1.0)
    d.touch("a", 0.0)
    d.touch("a", 0.01, quiet=0.02)  # closed after writing
    assert d.deadline("a") == pytest.approx(0.03)
    d.touch("a", 0.02)  # but the editor is not done after all
    assert d.deadline("a") == pytest.approx(0.12)
    assert d.pop_due(0.05) == [] and d.pop_due(0.125) == [("a", 0.0)]


def test_bad_settings_are_refused() -> None:
    with pytest.raises(ValueError):
        Debouncer(quiet=0.5, ceiling=0.1)


@pytest.mark.parametrize("name", [
    ".lookdev.frag.swp", ".lookdev.frag.swo", "lookdev.frag~", "4913", "5036", ".goutputstream-Q2X9ZA",
    "lookdev.frag___jb_tmp___", "lookdev.frag___jb_old___", ".#lookdev.frag", "#lookdev.frag#",
    ".look.yaml.3fa2b1c0d9e8.tmp", "x.kate-swp",
])
def test_scratch_names(name: str) -> None:
    assert is_temp_name(name)
    assert is_temp_name(f"/some/folder/{name}")


@pytest.mark.parametrize("name", ["lookdev.frag", "common.glsl", "4912", "4914", "look.yaml", "checker.png", ""])
def test_real_names(name: str) -> None:
    assert not is_temp_name(name)
