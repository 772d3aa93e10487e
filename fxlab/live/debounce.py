"""Per-key debouncing: wait for a quiet spell after the last event, but never forever.

One editor save is a burst of events (VS Code writes twice, Vim renames, writes and
deletes), so a path is due only once no event has touched it for `quiet` seconds. An event
that ends a save (a file closed after writing, a temp file moved into place) may ask for a
shorter wait, which keeps reloads snappy without splitting a burst. A file
that keeps changing (a tool appending to it) is still reported every `ceiling` seconds.
Pure and clock-agnostic: callers pass `now` (time.monotonic in the watcher).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Generic, TypeVar

K = TypeVar("K")


@dataclass
class _Pending:
    first: float
    last: float
    quiet: float


class Debouncer(Generic[K]):
    """Collects touches per key and hands out each key once its burst is over."""

    def __init__(self, quiet: float = 0.1, ceiling: float = 1.0) -> None:
        if quiet < 0 or ceiling < quiet:
            raise ValueError(f"need 0 <= quiet <= ceiling, got quiet={quiet}, ceiling={ceiling}")
        self.quiet = quiet
        self.ceiling = ceiling
        self._pending: dict[K, _Pending] = {}

    def touch(self, key: K, now: float, quiet: float | None = None) -> None:
        """Record an event; `quiet` overrides the wait after this one (shorter once a save completed)."""
        wait = self.quiet if quiet is None else quiet
        entry = self._pending.get(key)
        if entry is None:
            self._pending[key] = _Pending(now, now, wait)
        else:
            entry.last = now
            entry.quiet = wait

    @staticmethod
    def _due_at(e: _Pending, ceiling: float) -> float:
        return min(e.last + e.quiet, e.first + ceiling)

    def deadline(self, key: K) -> float | None:
        entry = self._pending.get(key)
        return None if entry is None else self._due_at(entry, self.ceiling)

    def next_deadline(self) -> float | None:
        """When the earliest pending key becomes due (None when nothing is pending)."""
        times = [self._due_at(e, self.ceiling) for e in self._pending.values()]
        return min(times) if times else None

    def first_touch(self, key: K) -> float | None:
        entry = self._pending.get(key)
        return entry.first if entry else None

    def pop_due(self, now: float) -> list[tuple[K, float]]:
        """Keys whose burst is over, with the time of their first touch, oldest first."""
        due = [(k, e.first) for k, e in self._pending.items() if now >= self._due_at(e, self.ceiling)]
        for k, _ in due:
            del self._pending[k]
        due.sort(key=lambda item: item[1])
        return due

    def __len__(self) -> int:
        return len(self._pending)

    def __contains__(self, key: object) -> bool:
        return key in self._pending
