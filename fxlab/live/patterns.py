"""Names editors write while saving, which must never trigger a reload.

Editors rarely write a file in place: Vim renames the original to a backup and probes the
folder with a file named 4913, gedit writes `.goutputstream-XXXXXX` and moves it over the
target, JetBrains IDEs go through `x___jb_tmp___` and `x___jb_old___`, Emacs leaves `.#x`
lock links and `#x#` autosaves, and fxlab's own atomic saves use `.x.<hex>.tmp`. The watcher
reports only the real file (a move's destination), so these names are dropped outright.
"""

from __future__ import annotations

from fnmatch import fnmatchcase
from pathlib import PurePath

TEMP_PATTERNS: tuple[str, ...] = (
    "*.swp",  # Vim swap files (.x.swp, .x.swo, .x.swx, ...)
    "*.swo",
    "*.swx",
    "*.swpx",
    "*~",  # Vim, Emacs and gedit backups
    ".goutputstream-*",  # gedit / GIO safe save
    "*___jb_tmp___",  # JetBrains safe write
    "*___jb_old___",
    ".#*",  # Emacs lock links
    "#*#",  # Emacs autosave
    "*.tmp",  # fxlab's atomic_write_text and many other tools
    "*.kate-swp",  # Kate
    "*.crswap",  # browsers' file system access API
    ".~lock.*#",  # LibreOffice
    ".DS_Store",
)

# Vim checks that it may create files in the folder with "4913", then 4913 + 123, ... if taken.
_VIM_PROBE_FIRST, _VIM_PROBE_STEP = 4913, 123


def _is_vim_probe(name: str) -> bool:
    if not name.isdigit():
        return False
    n = int(name)
    return n >= _VIM_PROBE_FIRST and (n - _VIM_PROBE_FIRST) % _VIM_PROBE_STEP == 0


def is_temp_name(path: str | PurePath) -> bool:
    """True for editor scratch files and fxlab's own temp files (by file name only)."""
    name = PurePath(path).name
    if not name:
        return False
    if _is_vim_probe(name):
        return True
    return any(fnmatchcase(name, pattern) for pattern in TEMP_PATTERNS)
