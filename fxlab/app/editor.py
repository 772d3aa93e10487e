"""Jump to editor: open the file and line an error names in the designer's editor.

The command is the project's `editor` setting (fxlab.toml: `editor = "code -g {file}:{line}"`;
`{file}` and `{line}` are replaced, a command without `{file}` gets the file appended), else
$VISUAL, else $EDITOR, with the line given the way that editor takes it: `-g file:line` for VS
Code and its forks, `file:line` for Sublime Text, Zed and Helix, `+line file` for everything else
(vi, vim, nvim, emacs, nano, micro, kak, gedit). The editor is started and left running; the
workbench does not wait for it.
"""

from __future__ import annotations

import os
import shlex
import subprocess
from collections.abc import Mapping
from pathlib import Path

GOTO_FLAG = frozenset({"code", "code-insiders", "codium", "vscodium", "cursor"})
COLON_LINE = frozenset({"subl", "sublime_text", "zed", "hx", "helix"})


class EditorError(Exception):
    """No editor is configured, or its command cannot be started."""


def editor_command(file: str | Path, line: int | None, configured: str | None = None,
                   env: Mapping[str, str] | None = None) -> list[str]:
    """The argv that opens `file` at `line` (1-based; None: the start)."""
    env = os.environ if env is None else env
    n = max(int(line or 1), 1)
    path = str(file)
    if configured:
        words = shlex.split(configured)
        if not words:
            raise EditorError("the editor setting is empty")
        has_file = any("{file}" in w for w in words)
        argv = [w.replace("{file}", path).replace("{line}", str(n)) for w in words]
        return argv if has_file else [*argv, path]
    command = env.get("VISUAL") or env.get("EDITOR")
    if not command:
        raise EditorError("no editor: set $VISUAL or $EDITOR, or `editor = \"...\"` in fxlab.toml")
    words = shlex.split(command)
    name = Path(words[0]).name
    if name in GOTO_FLAG:
        return [*words, "-g", f"{path}:{n}"]
    if name in COLON_LINE:
        return [*words, f"{path}:{n}"]
    return [*words, f"+{n}", path]


def open_in_editor(file: str | Path, line: int | None, configured: str | None = None,
                   cwd: Path | None = None) -> list[str]:
    """Start the editor on file:line and return the command; EditorError when that is impossible."""
    argv = editor_command(file, line, configured)
    try:
        subprocess.Popen(argv, cwd=cwd, stdin=subprocess.DEVNULL, start_new_session=True)  # noqa: S603
    except OSError as exc:
        raise EditorError(f"cannot start {argv[0]}: {exc.strerror or exc}") from None
    return argv
