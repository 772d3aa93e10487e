"""`fxlab snapshot --ss N`: antialiased goldens, recorded per golden in the manifest and rendered so again."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from PIL import Image

from fxlab.runtime.render import render_effect

pytestmark = pytest.mark.gl

EFFECT = """\
name: disc
meshes:
  ball: {generator: sphere}
passes:
  - name: draw
    vertex: ball.vert
    fragment: ball.frag
    draw: {mesh: ball}
snapshot: {size: [40, 40]}
"""
VERT = """
in vec3 a_position;
uniform mat4 u_modelViewProjection;
void main() { gl_Position = u_modelViewProjection * vec4(a_position, 1.0); }
"""
FRAG = "out vec4 fragColor;\nvoid main() { fragColor = vec4(1.0, 0.8, 0.2, 1.0); }\n"


def _home(tmp_path: Path) -> Path:
    effect = tmp_path / "effects" / "disc"
    effect.mkdir(parents=True)
    (effect / "effect.yaml").write_text(EFFECT)
    (effect / "ball.vert").write_text(VERT)
    (effect / "ball.frag").write_text(FRAG)
    (tmp_path / "tests" / "golden").mkdir(parents=True)
    return tmp_path


def snapshot(home: Path, *args: str) -> subprocess.CompletedProcess[str]:
    env = dict(os.environ, EGL_PLATFORM="surfaceless")
    env.pop("FXLAB_EFFECTS_PATH", None)
    env.pop("FXLAB_PROJECT", None)
    return subprocess.run([sys.executable, "-m", "fxlab.cli", "snapshot", "--jobs", "1", "disc", *args], cwd=home,
                          env=env, capture_output=True, text=True, timeout=120)  # fmt: skip


def test_snapshot_ss_blesses_antialiased_goldens_and_records_it(tmp_path: Path, gl_ctx: Any) -> None:
    home = _home(tmp_path)
    run = snapshot(home, "--update", "--ss", "4")
    assert run.returncode == 0, run.stdout + run.stderr
    record = json.loads((home / "tests" / "golden" / "manifest.json").read_text())["goldens"]["disc/defaults"]
    assert record["ss"] == 4 and record["size"] == [40, 40]
    png = np.asarray(Image.open(home / "tests" / "golden" / "disc" / "defaults.png").convert("RGBA"))[::-1]
    want = render_effect(home / "effects" / "disc", size=(40, 40), ctx=gl_ctx, ss=4).image
    plain = render_effect(home / "effects" / "disc", size=(40, 40), ctx=gl_ctx).image
    assert np.abs(png.astype(int) - want.astype(int)).max() <= 1  # the golden is the supersampled render
    assert len(np.unique(png[..., 1])) > len(np.unique(plain[..., 1]))  # with soft edges the plain one lacks
    again = snapshot(home)  # no --ss: the golden's own supersampling from the manifest
    assert again.returncode == 0, again.stdout + again.stderr
    assert "1 passed" in again.stdout
    other = snapshot(home, "--ss", "1")
    assert other.returncode == 1, other.stdout + other.stderr
    assert "blessed at --ss 4" in other.stdout + other.stderr


def test_a_bad_ss_is_a_usage_error(tmp_path: Path) -> None:
    run = snapshot(_home(tmp_path), "--ss", "3")
    assert run.returncode == 2 and "--ss: must be one of 1, 2, 4, not '3'" in run.stderr
    assert "Traceback" not in run.stderr
