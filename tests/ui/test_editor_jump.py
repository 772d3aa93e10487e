"""Jump to editor from the real window: a compile error's *edit* button starts $EDITOR on file:line.
The editor is a real program (a script that records its arguments), started by the real code path."""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from pathlib import Path

import pytest

from tests.ui.test_compare import click, opened
from tests.ui.test_wipe import EFFECT

pytestmark = pytest.mark.ui

BROKEN = """out vec4 fragColor;
uniform vec3 level = vec3(1.0, 0.0, 0.0);  // @color
void main() { fragColor = vec4(no_such_value, 1.0); }
"""


def test_the_edit_button_of_a_compile_error_opens_the_editor_at_its_line(
        xvfb: str, tmp_path: Path, xdo: Callable[..., None], monkeypatch: pytest.MonkeyPatch) -> None:
    effect = tmp_path / "broken"
    effect.mkdir()
    (effect / "effect.yaml").write_text(EFFECT)
    (effect / "fill.frag").write_text(BROKEN)
    record = tmp_path / "editor-args.json"
    editor = tmp_path / "fake-editor"
    script = f'import json, sys; json.dump(sys.argv[1:], open("{record}", "w"))'
    editor.write_text(f"#!/bin/sh\nexec python3 -c '{script}' \"$@\"\n")
    editor.chmod(0o755)
    monkeypatch.setenv("EDITOR", str(editor))
    monkeypatch.delenv("VISUAL", raising=False)
    run = tmp_path / "run"
    run.mkdir()
    with opened(xvfb, run, str(effect), "--size", "64x64") as client:
        st = client.wait_for(lambda s: s["broken"] and s["log_rects"], timeout=60)
        click(xdo, st, next(iter(st["log_rects"].values())))
        deadline = time.monotonic() + 10
        while not record.exists() and time.monotonic() < deadline:
            time.sleep(0.05)
        assert json.loads(record.read_text()) == ["+3", str(effect / "fill.frag")]
        client.wait_for(lambda s: any(e["text"] == f"opened fill.frag:3 in {editor}" for e in s["log"]))
