"""Writing files so that a crash, a full disk or a kill never leaves a half-written one.

Every file fxlab writes for a user (presets, exports, reports, goldens, renders) goes through
here: a temp file in the same folder, flushed and fsynced, renamed over the target, and the
folder fsynced. On any failure the temp file is removed and the previous file is untouched.

A rename would replace whatever the path names, so an output that is not a regular file
(`-`, a device such as /dev/null or /dev/stdout, a FIFO) is written through instead, and a
folder, a socket or a read-only file is refused. Every failure is a WriteError that names the
path and the reason, never a bare OSError traceback.
"""

from __future__ import annotations

import contextlib
import os
import secrets
import stat
import sys
from pathlib import Path

STREAM_NAMES = ("-",)
"""Output names meaning standard output."""


class WriteError(OSError):
    """A file fxlab was asked to write and could not: the message says which and why."""

    def __init__(self, path: str | Path, reason: str) -> None:
        self.path = str(path)
        self.reason = reason
        super().__init__(f"cannot write {path}: {reason}")

    def __str__(self) -> str:
        return f"cannot write {self.path}: {self.reason}"


def _reason(exc: OSError) -> str:
    return exc.strerror or str(exc)


def _fsync_dir(directory: Path) -> None:
    """Make the rename itself durable; some file systems cannot fsync a folder, which is fine."""
    try:
        fd = os.open(directory, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0))
    except OSError:
        return
    try:
        with contextlib.suppress(OSError):
            os.fsync(fd)
    finally:
        os.close(fd)


def _open_temp(target: Path) -> tuple[int, Path]:
    """A new, exclusive temp file beside `target`; created 0o666 so the umask applies as usual.

    The name is short and fixed in length (not derived from the target's), so a target whose
    own name is near the 255-byte limit still gets a temp file.
    """
    flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_BINARY", 0)
    while True:
        tmp = target.with_name(f".fx-{secrets.token_hex(6)}.tmp")
        try:
            return os.open(tmp, flags, 0o666), tmp
        except FileExistsError:
            continue


def is_stream(path: str | Path) -> bool:
    """True when writing `path` means writing through to an existing non-regular file (or stdout)."""
    name = str(path)
    if name in STREAM_NAMES:
        return True
    try:
        st = os.stat(name)
    except OSError:
        return False
    return stat.S_ISCHR(st.st_mode) or stat.S_ISFIFO(st.st_mode) or stat.S_ISBLK(st.st_mode) or (
        _is_process_fd(name) and not stat.S_ISDIR(st.st_mode)
    )


def _is_process_fd(name: str) -> bool:
    """/dev/stdout, /dev/fd/N, /proc/self/fd/N: an open descriptor, even when it is a file."""
    absolute = os.path.abspath(name)
    return absolute in ("/dev/stdout", "/dev/stderr") or absolute.startswith(
        ("/dev/fd/", "/proc/self/fd/", f"/proc/{os.getpid()}/fd/")
    )


def _write_through(path: str | Path, data: bytes) -> None:
    if str(path) in STREAM_NAMES:
        try:
            sys.stdout.flush()
            sys.stdout.buffer.write(data)
            sys.stdout.buffer.flush()
        except OSError as exc:
            raise WriteError("standard output", _reason(exc)) from None
        return
    try:
        with open(path, "wb") as f:
            f.write(data)
    except OSError as exc:
        raise WriteError(path, _reason(exc)) from None


def atomic_write_text(path: Path, text: str, *, make_parents: bool = False, force: bool = False) -> None:
    """Replace `path` with `text` (UTF-8) atomically (see atomic_write_bytes)."""
    atomic_write_bytes(path, text.encode("utf-8"), make_parents=make_parents, force=force)


def _check_target(path: Path, target: Path, force: bool) -> int | None:
    """The existing file's mode (None when there is none); refuse what must not be renamed over."""
    try:
        st = os.stat(target)
    except FileNotFoundError:
        return None
    except NotADirectoryError:
        raise WriteError(path, f"{_file_in_the_way(target)} is a file, not a folder") from None
    except OSError as exc:
        raise WriteError(path, _reason(exc)) from None
    if stat.S_ISDIR(st.st_mode):
        raise WriteError(path, "it is a folder; give a file name")
    if stat.S_ISSOCK(st.st_mode):
        raise WriteError(path, "it is a socket; fxlab writes only files, devices and pipes")
    if not stat.S_ISREG(st.st_mode):
        raise WriteError(path, "it is not a regular file")
    if not force and not st.st_mode & 0o222:
        raise WriteError(path, "the file is read-only (make it writable, or use --force where offered)")
    return st.st_mode & 0o7777


def _file_in_the_way(target: Path) -> Path:
    """The nearest ancestor of `target` that exists but is not a folder."""
    for parent in reversed(target.parents):
        if parent.exists() and not parent.is_dir():
            return parent
    return target.parent


def atomic_write_bytes(path: Path, data: bytes, *, make_parents: bool = False, force: bool = False) -> None:
    """Replace `path` with `data` atomically, keeping an existing file's mode.

    Writes a temp file in the same folder (same file system, so the rename is atomic),
    flushes and fsyncs it, renames it over the target and fsyncs the folder. On any failure
    the temp file is removed and the previous file is untouched. A symlink is followed, so
    the link stays and its target is replaced. `-`, devices and FIFOs are written through;
    a read-only file is replaced only with `force`. Raises WriteError.
    """
    path = Path(path)
    if is_stream(path):
        _write_through(path, data)
        return
    target = Path(os.path.realpath(path)) if os.path.islink(path) else path
    mode = _check_target(path, target, force)
    if make_parents and not os.path.islink(path):  # a dangling link's target folder is not ours to create
        try:
            target.parent.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise WriteError(path, f"cannot create its folder {target.parent}: {_reason(exc)}") from None
    elif not target.parent.is_dir():
        parent = target.parent
        why = "is not a folder" if parent.exists() else "does not exist"
        raise WriteError(path, f"folder {parent} {why}")
    try:
        fd, tmp = _open_temp(target)
    except OSError as exc:
        raise WriteError(path, _reason(exc)) from None
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        if mode is not None:
            os.chmod(tmp, mode)
        os.replace(tmp, target)
    except BaseException as exc:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        if isinstance(exc, OSError) and not isinstance(exc, WriteError):
            raise WriteError(path, _reason(exc)) from None
        raise
    _fsync_dir(target.parent)
