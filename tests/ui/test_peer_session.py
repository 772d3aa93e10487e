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


EVENT_SHADER = """/*{ "ISFVSN": "2",
  "INPUTS": [ {"NAME": "bump", "TYPE": "event"} ],
  "PASSES": [ {"TARGET": "count", "PERSISTENT": true, "FLOAT": true}, {} ] }*/
void main() {
    if (PASSINDEX == 0) gl_FragColor = IMG_THIS_PIXEL(count) + vec4(bump ? 0.125 : 0.0);
    else gl_FragColor = vec4(IMG_THIS_PIXEL(count).r, bump ? 1.0 : 0.0, 0.0, 1.0);
}
"""


def test_an_isf_event_is_true_for_the_one_frame_after_a_click(gl_ctx: Any, tmp_path: Path) -> None:
    from fxlab.params.spec import Widget

    path = tmp_path / "event.fs"
    path.write_text(EVENT_SHADER)
    s = Session(gl_ctx, path, size=(8, 8))
    try:
        assert s.model.spec("bump") is not None and s.model.spec("bump").widget == Widget.BUTTON
        assert s.render(), [str(e) for e in s.log.entries]

        def shown() -> tuple[float, float]:
            assert s.renderer is not None
            px = s.renderer.output_image()[4, 4].astype(float) / 255.0
            return round(px[0] * 8) / 8, px[1]

        assert shown() == (0.0, 0.0)
        assert s.model.trigger("bump") and not s.model.trigger("nope")
        assert s.render() and shown() == (0.125, 1.0)  # the click's frame: true, the counter bumped once
        assert s.render() and shown() == (0.125, 0.0)  # the next frame renders again, with it false
        assert not s.render()  # and then nothing is pending
        assert not s.model.can_undo and s.model.values["bump"] is False and "bump" not in s.model.values_to_save()
    finally:
        s.close()
