"""Watching effect folders for saves, robust to how real editors write files.

Directories are watched, not files, because editors save by rename (the watched inode
would vanish). Every event is reduced to the real file it concerns (a move's destination
as well as its source), editor scratch names are dropped (fxlab.live.patterns), bursts are
debounced per path, and a path is reported only when its content hash differs from the
last one seen — which also drops fxlab's own writes once `note_own_write` has recorded
them. Results go into a queue that the GL thread drains; nothing here touches GL.

If the kernel refuses more inotify watches or instances (ENOSPC / EMFILE), the watcher
falls back to polling and says so in `notes`.
"""

from __future__ import annotations

import errno
import hashlib
import os
import queue
import threading
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path

from watchdog.events import FileSystemEvent, FileSystemEventHandler
from watchdog.observers import Observer
from watchdog.observers.api import BaseObserver
from watchdog.observers.polling import PollingObserver

from fxlab.live.debounce import Debouncer
from fxlab.live.patterns import is_temp_name

WATCH_LIMIT_ERRORS = (errno.ENOSPC, errno.EMFILE)
# Events that mean the file's content may differ; "opened" and "closed_no_write" are reads
# (including the watcher's own hashing) and must not count.
_WRITE_EVENTS = frozenset({"created", "modified", "moved", "deleted", "closed"})


@dataclass(frozen=True)
class FileChange:
    """A file whose content changed: its new hash, or None once it is gone."""

    path: Path
    digest: str | None
    first_event: float  # time.monotonic() of the first event of the burst (for latency figures)

    @property
    def deleted(self) -> bool:
        return self.digest is None


def digest_bytes(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def file_digest(path: Path) -> str | None:
    try:
        return digest_bytes(path.read_bytes())
    except (FileNotFoundError, IsADirectoryError, NotADirectoryError):
        return None
    except OSError:
        return None


class _Handler(FileSystemEventHandler):
    """Reduces events to real file paths; `done` says the event completes a save."""

    def __init__(self, sink: Callable[[str, bool], None]) -> None:
        self._sink = sink

    def on_any_event(self, event: FileSystemEvent) -> None:
        if event.is_directory or event.event_type not in _WRITE_EVENTS:
            return
        src = os.fsdecode(event.src_path)
        dest = os.fsdecode(event.dest_path) if event.dest_path else ""
        if src and not is_temp_name(src):
            self._sink(src, event.event_type == "closed")
        if dest and not is_temp_name(dest):
            self._sink(dest, True)  # a file moved into place is a finished save (gedit, JetBrains)


class FileWatcher:
    """Reports content changes of files in the watched folders through `changes`.

    quiet / ceiling: debounce (seconds); settled: the shorter quiet after an event that ends a
    save (closed after writing, moved into place); missing_grace: how long a vanished file may
    stay away (an editor mid-rename) before its deletion is reported. on_change is called from
    the watcher's thread after each change is queued (the workbench wakes its frame loop).
    """

    def __init__(
        self,
        directories: Iterable[Path] = (),
        *,
        quiet: float = 0.1,
        settled: float = 0.02,
        ceiling: float = 1.0,
        missing_grace: float = 0.5,
        force_polling: bool = False,
        poll_interval: float = 0.2,
        on_change: Callable[[FileChange], None] | None = None,
    ) -> None:
        self.quiet = quiet
        self.settled = min(settled, quiet)
        self.on_change = on_change
        self.missing_grace = missing_grace
        self.poll_interval = poll_interval
        self.changes: queue.Queue[FileChange] = queue.Queue()
        self.notes: list[str] = []
        self.mode = "polling" if force_polling or os.environ.get("FXLAB_WATCH") == "poll" else "native"
        self._dirs: list[Path] = []
        self._known: dict[Path, str | None] = {}
        self._missing_since: dict[Path, float] = {}
        self._debounce: Debouncer[Path] = Debouncer(quiet, ceiling)
        self._cond = threading.Condition()
        self._observer: BaseObserver | None = None
        self._worker: threading.Thread | None = None
        self._running = False
        for d in directories:
            self._add_dir(d)

    # -- set-up -----------------------------------------------------------------------------

    def _add_dir(self, directory: Path) -> Path | None:
        d = Path(directory).resolve()
        if d in self._dirs or not d.is_dir():
            return None
        self._dirs.append(d)
        return d

    @property
    def directories(self) -> tuple[Path, ...]:
        return tuple(self._dirs)

    def watch(self, directory: Path) -> None:
        """Add a folder (non-recursive); safe while running, e.g. after a new #include."""
        with self._cond:
            d = self._add_dir(directory)
            if d is None or self._observer is None:
                return
            try:
                self._schedule(self._observer, d)
            except OSError as exc:
                if exc.errno not in WATCH_LIMIT_ERRORS or self.mode == "polling":
                    raise
                self._switch_to_polling(exc)

    def track(self, paths: Iterable[Path]) -> None:
        """Remember the current content of files, so a save that changes nothing is not reported."""
        for p in paths:
            rp = Path(p).resolve()
            self._known[rp] = file_digest(rp)

    def tracked(self) -> frozenset[Path]:
        """Files whose content the watcher knows (tracked, or seen changing)."""
        with self._cond:
            return frozenset(self._known)

    def note_own_write(self, path: Path, data: bytes | str) -> None:
        """Record what fxlab itself just wrote (preset saves): the resulting events are dropped."""
        raw = data.encode("utf-8") if isinstance(data, str) else data
        with self._cond:
            self._known[Path(path).resolve()] = digest_bytes(raw)

    def _schedule(self, observer: BaseObserver, directory: Path) -> None:
        observer.schedule(_Handler(self._touch), str(directory), recursive=False)

    def _make_observer(self) -> BaseObserver:
        if self.mode == "polling":
            return PollingObserver(timeout=self.poll_interval)
        return Observer()

    def _start_observer(self) -> None:
        observer = self._make_observer()
        try:
            for d in self._dirs:
                self._schedule(observer, d)
            observer.start()
        except OSError as exc:
            _stop_quietly(observer)
            if exc.errno not in WATCH_LIMIT_ERRORS or self.mode == "polling":
                raise
            self._switch_to_polling(exc)
            return
        self._observer = observer

    def _switch_to_polling(self, exc: OSError) -> None:
        if self._observer is not None:
            _stop_quietly(self._observer)
            self._observer = None
        self.mode = "polling"
        self.notes.append(
            f"file watching: {exc.strerror or exc} (errno {errno.errorcode.get(exc.errno or 0, exc.errno)}); "
            f"falling back to polling every {self.poll_interval:g} s. Raise fs.inotify.max_user_watches / "
            "max_user_instances for instant reloads."
        )
        self._start_observer()

    # -- running ----------------------------------------------------------------------------

    def start(self) -> FileWatcher:
        if self._running:
            return self
        self._running = True
        with self._cond:
            self._start_observer()
        self._worker = threading.Thread(target=self._run, name="fxlab-watcher", daemon=True)
        self._worker.start()
        return self

    def stop(self) -> None:
        with self._cond:
            self._running = False
            self._cond.notify_all()
            observer, self._observer = self._observer, None
        if observer is not None:
            _stop_quietly(observer)
        if self._worker is not None:
            self._worker.join(timeout=2.0)
            self._worker = None

    def __enter__(self) -> FileWatcher:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.stop()

    def _touch(self, path_text: str, done: bool) -> None:
        path = Path(path_text)
        if path.parent not in self._dirs:
            path = path.parent.resolve() / path.name
        with self._cond:
            self._debounce.touch(path, time.monotonic(), self.settled if done else None)
            self._cond.notify_all()

    def _run(self) -> None:
        while True:
            with self._cond:
                if not self._running:
                    return
                deadline = self._debounce.next_deadline()
                timeout = None if deadline is None else max(0.0, deadline - time.monotonic())
                if timeout is None or timeout > 0:
                    self._cond.wait(timeout)
                    continue
                due = self._debounce.pop_due(time.monotonic())
            for path, first in due:
                self._settle(path, first)

    def _settle(self, path: Path, first: float) -> None:
        """A burst on `path` is over: report it if its content really changed."""
        digest = file_digest(path)
        now = time.monotonic()
        with self._cond:
            if digest is None and path.exists() is False:
                since = self._missing_since.setdefault(path, first)
                if now - since < self.missing_grace:
                    # an editor mid-save (renamed away, not yet back): look again shortly
                    self._debounce.touch(path, now)
                    self._cond.notify_all()
                    return
            self._missing_since.pop(path, None)
            if path in self._known and self._known[path] == digest:
                return
            if path not in self._known and digest is None:
                return  # a file we never saw came and went
            self._known[path] = digest
        change = FileChange(path, digest, first)
        self.changes.put(change)
        if self.on_change is not None:
            self.on_change(change)

    # -- reading results --------------------------------------------------------------------

    def get(self, timeout: float | None = None) -> FileChange | None:
        try:
            return self.changes.get(timeout=timeout)
        except queue.Empty:
            return None

    def drain(self) -> list[FileChange]:
        out: list[FileChange] = []
        while True:
            try:
                out.append(self.changes.get_nowait())
            except queue.Empty:
                return out


def _stop_quietly(observer: BaseObserver) -> None:
    try:
        observer.stop()
        if observer.is_alive():
            observer.join(timeout=2.0)
    except (RuntimeError, OSError):
        pass
