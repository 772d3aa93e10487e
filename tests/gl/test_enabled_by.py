"""`enabled_by` at run time: `!NAME` passes and meshes switched by a bool parameter, on real GL."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from fxlab.effects import load_effect
from fxlab.runtime.executor import Renderer
from tests.helpers import write_effect

pytestmark = pytest.mark.gl

SWITCH = {
    "effect.yaml": """
        description: two quads, one per value of a bool; a pass only while it is off
        meshes:
          left:  {generator: plane, size: [1.0, 2.0], rotate: [90, 0, 0], translate: [-0.5, 0, 0], enabled_by: "!right"}
          right: {generator: plane, size: [1.0, 2.0], rotate: [90, 0, 0], translate: [0.5, 0, 0], enabled_by: right}
        resources:
          output: {format: rgba32f}
        passes:
          - name: quads
            vertex: flat.vert
            fragment: flat.frag
            draw: {meshes: [left, right]}
          - name: tint
            fragment: tint.frag
            blend: add
            enabled_by: "!right"
    """,
    "flat.vert": """
        in vec3 a_position;
        uniform mat4 u_model;
        void main() { gl_Position = vec4((u_model * vec4(a_position, 1.0)).xy, 0.0, 1.0); }
    """,
    "flat.frag": """
        out vec4 fragColor;
        uniform bool right = false;
        void main() { fragColor = vec4(1.0, 0.0, 0.0, 1.0); }
    """,
    "tint.frag": """
        out vec4 fragColor;
        void main() { fragColor = vec4(0.0, 0.25, 0.0, 0.0); }
    """,
}


def test_bool_switches_meshes_and_passes(tmp_path: Path, gl_ctx: Any) -> None:
    effect = load_effect(write_effect(tmp_path / "switch", SWITCH))
    renderer = Renderer(gl_ctx, effect, (8, 8))
    try:
        off = renderer.render({"right": False})
        img_off = renderer.output_image().copy()
        on = renderer.render({"right": True})
        img_on = renderer.output_image()
    finally:
        renderer.release()
    assert off.skipped == [] and on.skipped == ["tint"]
    # off: the left quad (x < 0) is drawn and tinted everywhere; on: only the right quad, no tint
    np.testing.assert_array_equal(img_off[:, :4, 0], 1.0)
    np.testing.assert_array_equal(img_off[:, 4:, 0], 0.0)
    np.testing.assert_array_equal(img_off[..., 1], 0.25)
    np.testing.assert_array_equal(img_on[:, :4, 0], 0.0)
    np.testing.assert_array_equal(img_on[:, 4:, 0], 1.0)
    np.testing.assert_array_equal(img_on[..., 1], 0.0)
