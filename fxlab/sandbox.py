"""Which files an effect may read: its own folder, its include_paths and fxlab's library.

An effect folder is something people download and open. Without a rule, `#include
"/etc/passwd"`, a `../../..` chain or a texture path in a preset would read any file the
user can read, and a compile error or a thumbnail would show part of it. Every path an
effect names is therefore resolved (symlinks followed) and must land inside one of these
folders; `allow_outside: true` in effect.yaml lifts the rule for those who need it.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

LIBRARY = Path(__file__).resolve().parent / "shaders"
"""fxlab's own shader library (``fxlab/...`` includes and built-in vertex shaders)."""


def effect_folders(root: Path, include_paths: Sequence[Path], allow_outside: bool) -> list[Path] | None:
    """The folders an effect may read from, or None when it may read anywhere."""
    if allow_outside:
        return None
    return [Path(root).resolve(), *(Path(p).resolve() for p in include_paths), LIBRARY]


def outside_message(path: Path, folders: Sequence[Path] | None, what: str, shown: str | None = None) -> str | None:
    """None when `path` may be read; else a message saying where it points and where it may.

    `shown` is the path as the user wrote it (default: `path`).
    """
    if folders is None:
        return None
    resolved = Path(path).resolve()
    if any(resolved.is_relative_to(folder) for folder in folders):
        return None
    allowed = ", ".join(str(f) for f in folders)
    return (f"{what} '{shown or path}' resolves to {resolved}, outside the folders an effect may read "
            f"({allowed}); set allow_outside: true in effect.yaml to permit it")  # fmt: skip
