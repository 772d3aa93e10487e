"""Pass state read from parameters every frame: `polygon_offset_params` and `seamless_param`.

Shadow maps want their polygon offset on sliders and the seamless-filtering pitfall behind a
toggle; both keys are checked by loading (names, parameter types) and by what they change on GL.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from fxlab.effects import EffectError, load_effect
from fxlab.graph.compile import compile_plan
from fxlab.runtime.executor import Renderer
from fxlab.runtime.introspect import mark_effect_active
from tests.gl.executor_kit import write_effect

pytestmark = pytest.mark.gl

OFFSET_YAML = """
camera: {type: orthographic, extent: [-1, 1, -1, 1], distance: 3, yaw: 0, pitch: 0, near: 1, far: 5}
meshes:
  card: {generator: plane, size: [4, 4], rotate: [90, 0, 0]}
resources:
  d: {kind: depth, format: depth24, size: [16, 16]}
passes:
  - {name: a, vertex: fxlab/mesh.vert, fragment: none.frag, draw: {mesh: card}, writes: {depth: d},
     polygon_offset_params: [factor, units]}
  - {name: show, fragment: none.frag}
"""
NONE = "uniform float factor = 0.0;\nuniform float units = 0.0;\nuniform bool flag = false;\nvoid main() {}\n"


def _depth(ctx: Any, root: Path, values: dict[str, Any]) -> np.ndarray:
    renderer = Renderer(ctx, load_effect(root), (16, 16), keep=("a",))
    try:
        return renderer.render(values, capture=["a"]).captures["a"][..., 0].astype(np.float64)
    finally:
        renderer.release()


def test_polygon_offset_follows_its_parameters_every_frame(gl_ctx: Any, tmp_path: Path) -> None:
    root = write_effect(tmp_path / "offset", OFFSET_YAML, {"none.frag": NONE})
    renderer = Renderer(gl_ctx, load_effect(root), (16, 16), keep=("a",))
    try:
        frames = [renderer.render(v, capture=["a"]).captures["a"][..., 0].astype(np.float64)
                  for v in ({"units": 0.0}, {"units": 1000.0}, {"units": 0.0})]  # fmt: skip
    finally:
        renderer.release()
    assert np.allclose(frames[0], 0.5, atol=1e-6)
    step = (frames[1] - frames[0]) / 1000.0  # units * r, r the depth buffer's resolvable step
    assert np.all(step >= 0.9 * 2.0**-24) and np.all(step <= 1.1 * 2.0**-22)
    assert np.array_equal(frames[2], frames[0])  # and back: the state is not stuck at the last value


def test_state_params_count_as_active_for_the_workbench(gl_ctx: Any, tmp_path: Path) -> None:
    """No shader reads `factor` or `units`, but the graph does: their sliders must not be greyed."""
    root = write_effect(tmp_path / "offset", OFFSET_YAML, {"none.frag": NONE})
    params, note = mark_effect_active(load_effect(root), gl_ctx)
    assert note == ""
    active = {p.name: p.active for p in params}
    assert active == {"factor": True, "units": True, "flag": False}


def test_state_params_must_name_parameters_of_the_right_type(tmp_path: Path) -> None:
    bad = OFFSET_YAML.replace("[factor, units]", "[factor, flag]")
    root = write_effect(tmp_path / "bad", bad, {"none.frag": NONE})
    with pytest.raises(EffectError, match=r"effect.yaml:9: error: pass 'a': polygon_offset_params 'flag' is "
                                          r"not a float parameter"):  # fmt: skip
        load_effect(root)
    seam = OFFSET_YAML.replace("polygon_offset_params: [factor, units]", "seamless_param: factor")
    root = write_effect(tmp_path / "seam", seam, {"none.frag": NONE})
    with pytest.raises(EffectError, match=r"seamless_param 'factor' is not a bool parameter"):
        load_effect(root)
    both = OFFSET_YAML.replace("polygon_offset_params: [factor, units]",
                               "polygon_offset_params: [factor], polygon_offset: [1, 1]")  # fmt: skip
    root = write_effect(tmp_path / "both", both, {"none.frag": NONE})
    with pytest.raises(EffectError) as info:
        load_effect(root)
    text = str(info.value)
    assert "'polygon_offset_params' must be a list of 2 parameter names" in text
    assert "give 'polygon_offset' or 'polygon_offset_params', not both" in text


SEAMLESS_YAML = """
resources:
  env: {kind: cube, format: rgba16f, size: 16}
  probe: {format: rgba16f, size: [4, 4]}
passes:
  - {name: faces, fragment: faces.frag, writes: [env]}
  - {name: probe, fragment: probe.frag, reads: {u_env: env}, writes: [probe], seamless_param: seams}
  - {name: show, fragment: show.frag, reads: {u_src: probe}}
"""
FACES = """
out vec4 fragColor;
uniform int u_face;
void main() { fragColor = vec4(u_face == 0 ? 1.0 : 0.0, u_face == 2 ? 1.0 : 0.0, 0.0, 1.0); }
"""
PROBE = """
out vec4 fragColor;
uniform samplerCube u_env;
uniform bool seams = true;
void main() { fragColor = vec4(texture(u_env, normalize(vec3(1.0, 0.999, 0.3))).rgb, 1.0); }
"""
SHOW = """
in vec2 v_uv;
out vec4 fragColor;
uniform sampler2D u_src;
void main() { fragColor = texture(u_src, v_uv); }
"""


def test_seamless_param_switches_cube_filtering_per_frame(gl_ctx: Any, tmp_path: Path) -> None:
    root = write_effect(tmp_path / "seams", SEAMLESS_YAML, {"faces.frag": FACES, "probe.frag": PROBE,
                                                            "show.frag": SHOW})  # fmt: skip
    effect = load_effect(root)
    assert "seamless cube filtering from seams" in compile_plan(effect.spec).describe((4, 4))
    renderer = Renderer(gl_ctx, effect, (4, 4))
    try:
        reds = []
        for on in (True, False, True):
            renderer.render({"seams": on})
            reds.append(renderer.output_image()[..., 0].astype(float).mean() / 255.0)
    finally:
        renderer.release()
    assert 0.3 < reds[0] < 0.7 and 0.3 < reds[2] < 0.7  # on: half +X, half +Y across the edge
    assert reds[1] == 1.0  # off: +X alone
