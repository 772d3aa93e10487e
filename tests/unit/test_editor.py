"""The jump-to-editor command line for each kind of editor, and the project's own setting."""

from __future__ import annotations

from pathlib import Path

import pytest

from fxlab.app.editor import EditorError, editor_command
from fxlab.project import ProjectError, read_project


@pytest.mark.parametrize("editor, argv", [
    ("vim", ["vim", "+12", "a.frag"]),
    ("/usr/bin/nvim -p", ["/usr/bin/nvim", "-p", "+12", "a.frag"]),
    ("emacsclient -n", ["emacsclient", "-n", "+12", "a.frag"]),
    ("code --wait", ["code", "--wait", "-g", "a.frag:12"]),
    ("subl", ["subl", "a.frag:12"]),
])
def test_each_editor_gets_the_line_its_own_way(editor: str, argv: list[str]) -> None:
    assert editor_command("a.frag", 12, env={"EDITOR": editor}) == argv


def test_visual_wins_over_editor_and_the_project_setting_over_both(tmp_path: Path) -> None:
    env = {"VISUAL": "hx", "EDITOR": "vim"}
    assert editor_command("x.glsl", 3, env=env) == ["hx", "x.glsl:3"]
    assert editor_command("x.glsl", 3, "idea --line {line} {file}", env) == ["idea", "--line", "3", "x.glsl"]
    assert editor_command("my file.glsl", None, "kate -l 1", env) == ["kate", "-l", "1", "my file.glsl"]
    with pytest.raises(EditorError, match="set \\$VISUAL or \\$EDITOR"):
        editor_command("x.glsl", 3, env={})
    (tmp_path / "fxlab.toml").write_text('editor = "code -g {file}:{line}"\n')
    assert read_project(tmp_path / "fxlab.toml").editor == "code -g {file}:{line}"  # type: ignore[union-attr]
    (tmp_path / "fxlab.toml").write_text("editor = 3\n")
    with pytest.raises(ProjectError, match="'editor' must be a command"):
        read_project(tmp_path / "fxlab.toml")
