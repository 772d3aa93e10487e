"""Writing files so that a crash, a full disk or a kill never leaves a half-written one.

Every file fxlab writes for a user (presets, exports, reports, goldens, renders) goes through
here: a temp file in the same folder, flushed and fsynced, renamed over the target, and the
folder fsynced. On any failure the temp file is removed and the previous file is untouched.
"""

from __future__ import annotations

import contextlib
import os
import secrets
from pathlib import Path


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
    """A new, exclusive temp file beside `target`; created 0o666 so the umask applies as usual."""
    flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_BINARY", 0)
    while True:
        tmp = target.with_name(f".{target.name}.{secrets.token_hex(6)}.tmp")
        try:
            return os.open(tmp, flags, 0o666), tmp
        except FileExistsError:
            continue


def atomic_write_text(path: Path, text: str) -> None:
    """Replace `path` with `text` (UTF-8) atomically (see atomic_write_bytes)."""
    atomic_write_bytes(path, text.encode("utf-8"))


def atomic_write_bytes(path: Path, data: bytes) -> None:
    """Replace `path` with `data` atomically, keeping an existing file's mode.

    Writes a temp file in the same folder (same file system, so the rename is atomic),
    flushes and fsyncs it, renames it over the target and fsyncs the folder. On any failure
    the temp file is removed and the previous file is untouched. A symlink is followed, so
    the link stays and its target is replaced.
    """
    target = Path(os.path.realpath(path)) if os.path.islink(path) else Path(path)
    try:
        mode: int | None = os.stat(target).st_mode & 0o7777
    except FileNotFoundError:
        mode = None
    fd, tmp = _open_temp(target)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        if mode is not None:
            os.chmod(tmp, mode)
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
    _fsync_dir(target.parent)
