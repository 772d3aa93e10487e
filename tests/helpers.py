"""Small helpers shared by tests: writing throwaway effects and running the real console script."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path
from textwrap import dedent

REPO = Path(__file__).resolve().parent.parent
FXLAB = Path(sys.executable).parent / "fxlab"


def write_effect(folder: Path, files: dict[str, str]) -> Path:
    """Create an effect folder from {relative path: text}; returns the folder."""
    for rel, text in files.items():
        path = folder / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(dedent(text).lstrip("\n"))
    return folder


def run_fxlab(*args: str, cwd: Path | None = None, env: dict[str, str] | None = None,
              timeout: float = 120) -> subprocess.CompletedProcess[str]:
    """Run the installed `fxlab` console script exactly as a user would."""
    full_env = dict(os.environ)
    full_env.setdefault("EGL_PLATFORM", "surfaceless")
    if env:
        full_env.update(env)
    return subprocess.run([str(FXLAB), *args], capture_output=True, text=True, cwd=cwd or REPO,
                          env=full_env, timeout=timeout)
