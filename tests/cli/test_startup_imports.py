"""`fxlab --help` and `fxlab list` stay light: no numpy, moderngl or executor at start-up.

Every invocation imports each command module to build the parser, so one eager import of a
heavy package there costs every command a few hundred milliseconds (issue 18, docs/performance.md).
The check runs in a fresh interpreter because this test process has long since loaded them.
"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

HEAVY = ("numpy", "moderngl", "fxlab.runtime.executor", "fxlab.gl.context", "PIL", "glfw", "imgui_bundle")

_PROBE = """
import contextlib, io, json, sys
from fxlab.cli import build_parser, main
argv = json.loads(sys.argv[1])
out = io.StringIO()
with contextlib.redirect_stdout(out):
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse's --help exits
        code = exc.code
heavy = json.loads(sys.argv[2])
print(json.dumps({"code": code, "out": out.getvalue(), "loaded": [m for m in heavy if m in sys.modules]}))
"""


def _run(argv: list[str]) -> dict[str, object]:
    proc = subprocess.run([sys.executable, "-c", _PROBE, json.dumps(argv), json.dumps(HEAVY)],
                          capture_output=True, text=True, timeout=120, check=True)  # fmt: skip
    result: dict[str, object] = json.loads(proc.stdout.strip().splitlines()[-1])
    return result


@pytest.mark.parametrize("argv", [["--help"], ["list"], ["export", "--help"], ["bench", "--help"]])
def test_parser_and_list_do_not_load_heavy_modules(argv: list[str]) -> None:
    result = _run(argv)
    assert result["code"] == 0, result
    assert result["out"], "the command printed nothing"
    assert result["loaded"] == [], f"fxlab {' '.join(argv)} loaded {result['loaded']}"


def test_probe_sees_heavy_modules_when_a_command_needs_them() -> None:
    """The probe itself works: a command that opens an effect does show numpy loaded."""
    result = _run(["params", "lookdev", "--no-gl"])
    assert result["code"] == 0, result
    assert "numpy" in result["loaded"]  # type: ignore[operator]
