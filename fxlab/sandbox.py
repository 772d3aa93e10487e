"""Which files an effect may read: its own folder, its include_paths and fxlab's library.

An effect folder is something people download and open. Without a rule, `#include
"/etc/passwd"`, a `../../..` chain or a texture path in a preset would read any file the
user can read, and a compile error or a thumbnail would show part of it. Every path an
effect names is therefore resolved (symlinks followed) and must land inside one of these
folders; `allow_outside: true` in effect.yaml lifts the rule for those who need it.
"""

from __future__ import annotations

import contextlib
import contextvars
from collections.abc import Iterator, Sequence
from pathlib import Path

LIBRARY = Path(__file__).resolve().parent / "shaders"
"""fxlab's own shader library (``fxlab/...`` includes and built-in vertex shaders)."""


_RESOLVED: contextvars.ContextVar[dict[Path, Path] | None] = contextvars.ContextVar("fxlab_resolved", default=None)


@contextlib.contextmanager
def paths_resolved_once() -> Iterator[None]:
    """Inside the block each path is resolved once: loading an effect checks the same folders and
    files for every pass (a 10-pass effect resolved about 50 paths per load, each a chain of
    lstat calls). The block sees a symlink as it was at its first look; the next load looks again."""
    token = _RESOLVED.set({} if _RESOLVED.get() is None else _RESOLVED.get())
    try:
        yield
    finally:
        _RESOLVED.reset(token)


def resolved(path: Path | str) -> Path:
    """`Path(path).resolve()`, kept for the rest of a `paths_resolved_once` block."""
    memo = _RESOLVED.get()
    p = Path(path)
    if memo is None:
        return p.resolve()
    found = memo.get(p)
    if found is None:
        found = memo[p] = p.resolve()
    return found


def effect_folders(root: Path, include_paths: Sequence[Path], allow_outside: bool) -> list[Path] | None:
    """The folders an effect may read from, or None when it may read anywhere."""
    if allow_outside:
        return None
    return [resolved(root), *(resolved(p) for p in include_paths), LIBRARY]


def outside_message(path: Path, folders: Sequence[Path] | None, what: str, shown: str | None = None) -> str | None:
    """None when `path` may be read; else a message saying where it points and where it may.

    `shown` is the path as the user wrote it (default: `path`).
    """
    if folders is None:
        return None
    where = resolved(path)
    if any(where.is_relative_to(folder) for folder in folders):
        return None
    allowed = ", ".join(str(f) for f in folders)
    return (f"{what} '{shown or path}' resolves to {where}, outside the folders an effect may read "
            f"({allowed}); set allow_outside: true in effect.yaml to permit it")  # fmt: skip
