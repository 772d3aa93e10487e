"""The workbench session on a peer-format file: it opens, and an edit to the file reloads it."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from fxlab.app.session import Session

pytestmark = [pytest.mark.ui, pytest.mark.gl]

SHADER = """/*{ "ISFVSN": "2", "INPUTS": [ {"NAME": "red", "TYPE": "float", "DEFAULT": 1.0, "MIN": 0, "MAX": 1} ] }*/
void main() { gl_FragColor = vec4(red, 0.0, 0.0, 1.0); }
"""


def test_an_edit_to_an_isf_file_reloads_it(gl_ctx: Any, tmp_path: Path) -> None:
    path = tmp_path / "solid.fs"
    path.write_text(SHADER)
    s = Session(gl_ctx, path, size=(16, 16))
    try:
        assert s.render(), [str(e) for e in s.log.entries]
        assert s.renderer is not None and s.renderer.output_image()[8, 8, 0] == 255
        assert s.save_dir() == tmp_path / "presets" / "solid"  # shaders sharing a folder keep their own presets
        path.write_text(SHADER.replace("vec4(red, 0.0, 0.0, 1.0)", "vec4(0.0, red, 0.0, 1.0)"))
        deadline = time.monotonic() + 5.0
        while time.monotonic() < deadline:
            plan = s.poll()
            if plan is not None and plan.effect:
                break
            time.sleep(0.02)
        s.render()
        assert not s.broken, [str(e) for e in s.errors]
        np.testing.assert_array_equal(s.renderer.output_image()[8, 8, :3], [0, 255, 0])
    finally:
        s.close()
